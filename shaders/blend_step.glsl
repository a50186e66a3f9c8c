// Seamless mosaicking (fxtex/blend.py): every step of one facade, per texel, in one dispatch.
// Steps (photos in score order) come as descriptors (photo, slave offset, distance offset or -1).
// Per texel, for each step whose slave is usable there (alpha 255):
//   - nothing supplied yet: take the slave's colour, weight 1                    (direct fill)
//   - supplied, the step blends (distance offset >= 0) and d_fill <= band:
//       a = d_keep / (d_fill + d_keep)      (inverse-distance weight of the slave)
//       colour = srgb(mix(linear(colour), linear(slave), a))
//       w = w * (1 - a); the slave becomes the source if a > w + tie
// The texels of a facade do not depend on each other here (the distances were computed
// beforehand from the usability masks alone), so the steps run in a loop per texel.
// Twin of blend.py _blend_reference; buffers hold one value per texel, row-major per facade.
#ifdef COMPUTE_SHADER
layout(local_size_x = 256) in;

#include "balance_srgb.glsl"

layout(std430, binding = 0) writeonly buffer Mosaic { vec4 mosaic[]; };   // rgb sRGB 0..255, a = source weight
layout(std430, binding = 1) writeonly buffer Source { int source[]; };    // photo per texel, -1 = none
layout(std430, binding = 2) readonly buffer Slave { uint slave[]; };      // RGBA8 packed, a = 255 usable
layout(std430, binding = 3) readonly buffer DFill { float d_fill[]; };    // texels to the area the step fills
layout(std430, binding = 4) readonly buffer DKeep { float d_keep[]; };    // texels to the kept area
layout(std430, binding = 5) readonly buffer Steps { ivec4 steps[]; };     // photo, slave offset, distance offset, -
uniform uint count;      // texels of the facade
uniform uint base;       // its first texel in mosaic / source
uniform int first_step;  // its first step in steps
uniform int n_steps;
uniform float band;      // buffer zone width, texels
uniform float tie;       // margin by which the slave's weight must exceed the source's

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    vec3 col = vec3(0.0);
    float w = 0.0;
    int src = -1;
    for (int k = 0; k < n_steps; ++k) {
        ivec4 st = steps[first_step + k];
        uint p = slave[uint(st.y) + i];
        if ((p >> 24u) != 255u) continue;
        vec3 s = vec3(uvec3(p, p >> 8u, p >> 16u) & 0xFFu);
        if (src < 0) {
            col = s; w = 1.0; src = st.x;
            continue;
        }
        if (st.z < 0) continue;
        float df = d_fill[uint(st.z) + i];
        if (df > band) continue;
        float dk = d_keep[uint(st.z) + i];
        float a = dk / (df + dk);
        col = 255.0 * linear_to_srgb(mix(srgb_to_linear(col / 255.0), srgb_to_linear(s / 255.0), a));
        w = w * (1.0 - a);
        if (a > w + tie) { w = a; src = st.x; }
    }
    mosaic[base + i] = vec4(col, w);
    source[base + i] = src;
}
#endif
