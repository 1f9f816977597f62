// Image-based lighting's sampling: the Hammersley sequence and GGX importance sampling of
// half vectors, shared by the prefiltering and BRDF-table passes. Twins in
// src/reference/pbr.rs.
#ifndef LIGHTSHOW_IBL_GLSL
#define LIGHTSHOW_IBL_GLSL

// The i-th of n Hammersley points: (i/n, radical inverse of i in base 2).
// Twin: reference::pbr::hammersley.
vec2 hammersley(uint i, uint n) {
    uint bits = bitfieldReverse(i);
    return vec2(float(i) / float(n), float(bits) * 2.3283064365386963e-10);
}

// A GGX-distributed half vector around n for alpha = roughness^2 at Hammersley point xi.
// Twin: reference::pbr::importance_sample_ggx.
vec3 importance_sample_ggx(vec2 xi, vec3 n, float alpha) {
    float phi = 2.0 * 3.14159265358979 * xi.x;
    float cos_theta = sqrt((1.0 - xi.y) / (1.0 + (alpha * alpha - 1.0) * xi.y));
    float sin_theta = sqrt(1.0 - cos_theta * cos_theta);
    vec3 h = vec3(sin_theta * cos(phi), sin_theta * sin(phi), cos_theta);
    vec3 up = abs(n.z) < 0.999 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
    vec3 t = normalize(cross(up, n));
    vec3 b = cross(n, t);
    return normalize(t * h.x + b * h.y + n * h.z);
}

#endif
