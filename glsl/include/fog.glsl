// Fog, per fragment, from the frame's fog buffer (descriptor set 0, binding 4): the classic
// factor over distance, times the transmittance of the ground layer and the fog volumes
// along the ray from the view's eye. Twins in src/reference/fog.rs; layout twin:
// render::fog::GpuFog.
#ifndef LIGHTSHOW_FOG_GLSL
#define LIGHTSHOW_FOG_GLSL

const uint FOG_NONE = 0u;
const uint FOG_LINEAR = 1u;
const uint FOG_EXP = 2u;
const uint FOG_EXP2 = 3u;

const uint FOG_RADIAL = 0u;
const uint FOG_VIEW_DEPTH = 1u;

const uint FOG_BOX = 0u;
const uint FOG_ELLIPSOID = 1u;

struct FogVolume {
    vec3 centre;
    uint shape;         // FOG_BOX, FOG_ELLIPSOID
    vec3 size;          // half extent, or radii
    float density;
};

layout(set = 0, binding = 4, std430) readonly buffer FogData {
    vec3 colour;
    uint mode;          // FOG_NONE .. FOG_EXP2
    float start;        // linear
    float end;          // linear
    float density;      // exp, exp2
    uint distance;      // FOG_RADIAL, FOG_VIEW_DEPTH
    uint height_enabled;
    float height_density;
    float height_falloff;
    float height_base;
    uint height_topped;
    float height_top;
    uint volume_count;
    uint any;           // 1 when any of the above fogs: a uniform early out
    FogVolume volumes[];
} fog;

// Twin: reference::fog::classic_factor.
float fog_classic(float z) {
    float f = 1.0;
    if (fog.mode == FOG_LINEAR) {
        f = (fog.end - z) / (fog.end - fog.start);
    } else if (fog.mode == FOG_EXP) {
        f = exp(-fog.density * z);
    } else if (fog.mode == FOG_EXP2) {
        float dz = fog.density * z;
        f = exp(-dz * dz);
    }
    return clamp(f, 0.0, 1.0);
}

// (1 - e^-x) / x, with the series where the quotient cancels.
float fog_one_minus_exp_over(float x) {
    return abs(x) < 1e-3 ? 1.0 - x * 0.5 + x * x / 6.0 : (1.0 - exp(-x)) / x;
}

// Twin: reference::fog::height_optical_depth.
float fog_height_depth(vec3 e, vec3 p) {
    float len = length(p - e);
    if (len == 0.0 || fog.height_density <= 0.0) {
        return 0.0;
    }
    float dy = (p.y - e.y) / len;
    float s0 = 0.0;
    float s1 = len;
    if (fog.height_topped != 0u) {
        if (abs(dy) < 1e-12) {
            if (e.y > fog.height_top) {
                return 0.0;
            }
        } else {
            float crossing = (fog.height_top - e.y) / dy;
            if (dy > 0.0) {
                s1 = min(s1, crossing);
            } else {
                s0 = max(s0, crossing);
            }
        }
        if (s1 <= s0) {
            return 0.0;
        }
    }
    float k = fog.height_falloff;
    float piece = s1 - s0;
    float start_height = e.y + s0 * dy;
    return fog.height_density * exp(-k * (start_height - fog.height_base)) * piece
        * fog_one_minus_exp_over(k * dy * piece);
}

// The part of e + t (p - e), t in [0, 1], inside the volume, as a fraction of the segment.
// Twin: reference::fog::segment_inside.
float fog_inside(FogVolume v, vec3 e, vec3 p) {
    vec3 d = p - e;
    float t0;
    float t1;
    if (v.shape == FOG_BOX) {
        vec3 lo = v.centre - v.size;
        vec3 hi = v.centre + v.size;
        t0 = -3.0e38;
        t1 = 3.0e38;
        for (int axis = 0; axis < 3; ++axis) {
            if (abs(d[axis]) < 1e-12) {
                if (e[axis] < lo[axis] || e[axis] > hi[axis]) {
                    return 0.0;
                }
            } else {
                float a = (lo[axis] - e[axis]) / d[axis];
                float b = (hi[axis] - e[axis]) / d[axis];
                t0 = max(t0, min(a, b));
                t1 = min(t1, max(a, b));
            }
        }
    } else {
        vec3 o = (e - v.centre) / v.size;
        vec3 w = d / v.size;
        float a = dot(w, w);
        float b = dot(o, w);
        float c = dot(o, o) - 1.0;
        float disc = b * b - a * c;
        if (a == 0.0 || disc <= 0.0) {
            return a == 0.0 && c <= 0.0 ? 1.0 : 0.0;
        }
        float root = sqrt(disc);
        t0 = (-b - root) / a;
        t1 = (-b + root) / a;
    }
    t0 = max(t0, 0.0);
    t1 = min(t1, 1.0);
    return max(t1 - t0, 0.0);
}

// The fog factor of a fragment at world position p seen from the view's eye, with
// view_depth its depth along the view axis. Twin: reference::fog::fog_factor.
float fog_factor(vec3 eye, vec3 p, float view_depth) {
    float z = fog.distance == FOG_VIEW_DEPTH ? view_depth : length(p - eye);
    float tau = fog.height_enabled != 0u ? fog_height_depth(eye, p) : 0.0;
    float len = length(p - eye);
    for (uint i = 0u; i < fog.volume_count; ++i) {
        tau += fog.volumes[i].density * fog_inside(fog.volumes[i], eye, p) * len;
    }
    return clamp(fog_classic(z) * exp(-tau), 0.0, 1.0);
}

// f·colour + (1 − f)·fog colour. Twin: reference::fog::apply_fog.
vec3 fog_apply(vec3 colour, float f) {
    return colour * f + fog.colour * (1.0 - f);
}

#endif
