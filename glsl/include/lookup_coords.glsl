// Cube lookup directions: the target is a 3x2 grid of tiles, tile k looking along
// major[k] and spanning 0.95 of the face along u[k] and v[k].
// Twin: conform::shape_cases::cube_tile_direction.
#ifndef LIGHTSHOW_LOOKUP_COORDS_GLSL
#define LIGHTSHOW_LOOKUP_COORDS_GLSL

const vec3 CUBE_MAJOR[6] = vec3[6](vec3(1, 0, 0), vec3(-1, 0, 0), vec3(0, 1, 0), vec3(0, -1, 0), vec3(0, 0, 1), vec3(0, 0, -1));
const vec3 CUBE_U[6] = vec3[6](vec3(0, 0, -1), vec3(0, 0, 1), vec3(1, 0, 0), vec3(1, 0, 0), vec3(1, 0, 0), vec3(-1, 0, 0));
const vec3 CUBE_V[6] = vec3[6](vec3(0, -1, 0), vec3(0, -1, 0), vec3(0, 0, 1), vec3(0, 0, -1), vec3(0, -1, 0), vec3(0, -1, 0));

vec3 cube_tile_direction(vec2 f) {
    vec2 cell = f * vec2(3.0, 2.0);
    int k = int(floor(cell.x)) + 3 * int(floor(cell.y));
    vec2 local = (fract(cell) * 2.0 - 1.0) * 0.95;
    return CUBE_MAJOR[k] + local.x * CUBE_U[k] + local.y * CUBE_V[k];
}

#endif
