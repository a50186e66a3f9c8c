// Seamless mosaicking (fxtex/blend.py): every step of every facade of a group, at the texels of
// the buffer zones only (blend.py copies master + fill everywhere else), in one dispatch. An
// invocation is one zone texel: entries[e] = (facade, texel in the facade, entry in the facade, -);
// facades[f] = (first step, steps, width, -). Steps (photos in score order) come as descriptors:
// steps[3 k] = (photo, slave offset, d_fill offset or -1, d_keep offset), steps[3 k + 1],
// steps[3 k + 2] = (x0, y0, w, h) of the windows d_fill and d_keep cover; a step's slave colours
// are those at its facade's zone texels, in entry order (slave[offset + entry in the facade]).
// Outside its window d_fill is the cap B + 1 > band: no blending there; d_keep's window holds
// every texel where d_fill <= band. Every zone texel lies in the polygon.
// Per texel, for each step whose slave is usable there (alpha 255, inside the polygon):
//   - nothing supplied yet: take the slave's colour, weight 1                    (direct fill)
//   - supplied, the step blends (distance offset >= 0) and d_fill <= band:
//       a = d_keep / (d_fill + d_keep)      (inverse-distance weight of the slave)
//       lin = lin (1 - a) + linear(slave) a   (lin: the colour in linear RGB; linear() of an
//       8-bit colour from the table srgb_linear, the twin's; encoded to sRGB once, at the end)
//       w = w * (1 - a); the slave becomes the source if a > w + tie
// The texels of a facade do not depend on each other here (the distances were computed
// beforehand from the usability masks alone), so the steps run in a loop per texel, and a texel's
// result depends on its own facade and photos only. Out, per entry: the finished texel as RGBA8 (floor(colour + 0.5),
// alpha 255 where a photo supplied it, all 0 where none did) and its source photo (-1 = none).
// Twin of blend.py blend_reference.
#ifdef COMPUTE_SHADER
layout(local_size_x = 256) in;

#include "balance_srgb.glsl"

layout(std430, binding = 0) writeonly buffer Texels { uint texels[]; };   // RGBA8 packed, r in the low byte
layout(std430, binding = 1) writeonly buffer Source { int source[]; };    // photo per entry, -1 = none
layout(std430, binding = 2) readonly buffer Slave { uint slave[]; };      // RGBA8 packed, a = 255 usable
layout(std430, binding = 3) readonly buffer DFill { float d_fill[]; };    // texels to the area the step fills
layout(std430, binding = 4) readonly buffer DKeep { float d_keep[]; };    // texels to the kept area
layout(std430, binding = 5) readonly buffer Steps { ivec4 steps[]; };     // 3 per step, see above
layout(std430, binding = 6) readonly buffer Facades { ivec4 facades[]; };
layout(std430, binding = 7) readonly buffer Entries { ivec4 entries[]; };
uniform int n_entries;
uniform float srgb_linear[256];   // blend.py srgb8_linear_table
uniform float band;      // buffer zone width, texels
uniform float tie;       // margin by which the slave's weight must exceed the source's

vec3 linear8(uint p) {
    return vec3(srgb_linear[p & 0xFFu], srgb_linear[(p >> 8u) & 0xFFu], srgb_linear[(p >> 16u) & 0xFFu]);
}

void main() {
    int e = int(gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 256 + int(gl_LocalInvocationID.x);
    if (e >= n_entries) return;
    ivec4 en = entries[e];
    ivec4 fa = facades[en.x];
    int i = en.y;                                 // texel in the facade
    ivec2 xy = ivec2(i % fa.z, i / fa.z);
    uint c8 = 0u;            // the colour while not blended: a photo's RGBA8
    vec3 lin = vec3(0.0);    // the colour once blended, linear RGB
    bool blended = false;
    float w = 0.0;
    int src = -1;
    for (int k = 0; k < fa.y; ++k) {
        ivec4 st = steps[3 * (fa.x + k)];
        uint p = slave[uint(st.y) + uint(en.z)];
        if ((p >> 24u) != 255u) continue;
        if (src < 0) {
            c8 = p; w = 1.0; src = st.x;
            continue;
        }
        if (st.z < 0) continue;
        ivec4 win = steps[3 * (fa.x + k) + 1];
        ivec2 r = xy - win.xy;
        if (any(lessThan(r, ivec2(0))) || any(greaterThanEqual(r, win.zw))) continue;   // d_fill = cap
        float df = d_fill[st.z + r.y * win.z + r.x];
        if (df > band) continue;
        win = steps[3 * (fa.x + k) + 2];
        r = xy - win.xy;
        float dk = d_keep[st.w + r.y * win.z + r.x];
        float a = dk / (df + dk);
        lin = (blended ? lin : linear8(c8)) * (1.0 - a) + linear8(p) * a;
        blended = true;
        w = w * (1.0 - a);
        if (a > w + tie) { w = a; src = st.x; }
    }
    vec3 col = blended ? 255.0 * linear_to_srgb(lin) : vec3(uvec3(c8, c8 >> 8u, c8 >> 16u) & 0xFFu);
    uint rgba = 0u;
    if (src >= 0) {
        uvec3 c = uvec3(clamp(floor(col + 0.5), 0.0, 255.0));
        rgba = c.r | (c.g << 8u) | (c.b << 16u) | (255u << 24u);
    }
    texels[e] = rgba;
    source[e] = src;
}
#endif
