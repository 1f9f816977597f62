// Environment mapping and refraction: directions, Schlick's Fresnel, and the classic sphere
// map's coordinates. Twins in src/reference/environment.rs.
#ifndef LIGHTSHOW_ENVIRONMENT_GLSL
#define LIGHTSHOW_ENVIRONMENT_GLSL

const uint ENVIRONMENT_NONE = 0u;
const uint ENVIRONMENT_CUBE = 1u;
const uint ENVIRONMENT_SPHERE = 2u;

// Schlick's Fresnel reflectance between indices n1 and n2 at cos(theta).
// Twin: reference::environment::schlick.
float schlick(float cos_theta, float n1, float n2) {
    float r0 = (n1 - n2) / (n1 + n2);
    r0 *= r0;
    return r0 + (1.0 - r0) * pow(1.0 - clamp(cos_theta, 0.0, 1.0), 5.0);
}

// The classic sphere map's coordinates of view-space direction r (t down the image).
// Twin: reference::environment::sphere_map_uv.
vec2 sphere_map_uv(vec3 r) {
    float m = 2.0 * sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0));
    return vec2(r.x / m + 0.5, 0.5 - r.y / m);
}

// The direction a sphere map stores at uv, or vec3(0) outside its disc.
// Twin: reference::environment::sphere_map_direction.
vec3 sphere_map_direction(vec2 uv) {
    float x = 2.0 * uv.x - 1.0;
    float y = 1.0 - 2.0 * uv.y;
    float r2 = x * x + y * y;
    if (r2 > 1.0) {
        return vec3(0.0);
    }
    vec3 n = vec3(x, y, sqrt(1.0 - r2));
    return reflect(vec3(0.0, 0.0, -1.0), n);
}

// Equirectangular coordinates of direction d. Twin: reference::environment::equirect_uv.
vec2 equirect_uv(vec3 d) {
    d = normalize(d);
    float longitude = atan(d.x, -d.z);
    float latitude = asin(clamp(d.y, -1.0, 1.0));
    return vec2(0.5 + longitude / 6.28318530718, 0.5 - latitude / 3.14159265359);
}

// The direction of cube face `face` at (s, t). Twin: reference::environment::cube_direction.
vec3 cube_direction(uint face, float s, float t) {
    float sc = 2.0 * s - 1.0;
    float tc = 2.0 * t - 1.0;
    vec3 d;
    if (face == 0u) d = vec3(1.0, -tc, -sc);
    else if (face == 1u) d = vec3(-1.0, -tc, sc);
    else if (face == 2u) d = vec3(sc, 1.0, tc);
    else if (face == 3u) d = vec3(sc, -1.0, -tc);
    else if (face == 4u) d = vec3(sc, -tc, 1.0);
    else d = vec3(-sc, -tc, -1.0);
    return normalize(d);
}

#endif
