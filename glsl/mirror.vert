#version 460
// @axis clip: plane none
// Mirror polygons (world-space positions) through a view of the frame: to mark where a
// mirror shows (stencil), to push depth to the far plane inside it before its reflection is
// drawn (`at_far`), and to lay its tint over the reflection and restore its own depth.
// `clip: plane` clips against the view's plane too, so a mirror behind the mirror a
// reflected view looks through is not marked.
#include "frame.glsl"
#include "mirror_draw.glsl"

layout(location = 0) in vec3 in_position;

#ifdef CLIP_PLANE
out gl_PerVertex {
    vec4 gl_Position;
    float gl_ClipDistance[1];
};
#endif

void main() {
    View view = views[mirror.view];
    vec4 clip = view.view_proj * vec4(in_position, 1.0);
    if (mirror.at_far != 0u) {
        // Depth 1 (z = w): everything behind the mirror's outline is cleared to the far plane.
        clip.z = clip.w;
    }
    gl_Position = clip;
#ifdef CLIP_PLANE
    gl_ClipDistance[0] = view.clip_enabled != 0u ? dot(view.clip_plane.xyz, in_position) + view.clip_plane.w : 1.0;
#endif
}
