// Consensus of the photos (fxtex/consensus.py), pass 1 of 2: per texel, the median in CIELAB over the
// photos' usable samples, and every sample's CIE76 distance to it.
// Many facades (or row bands of one, "pieces") per dispatch: each work group does one 8 x 8 tile,
// tiles[tile] = (piece, x0, y0, -), pieces[2 p] = (sample offset, texel offset, w, h),
// pieces[2 p + 1] = (n_samples, reject offset, -, -); offsets index the buffers below. A texel's result depends
// on its piece's data only (not on the other pieces, their order or the dispatch).
// In:  data   : per piece n_samples x (h x w) RGBA8 packed one per uint (r in the low byte),
//               sample-major; alpha 255 = usable.
//      inside : one byte per texel (per piece h x w, at its texel offset), 1 = in the facade polygon
//               (only there is a sample usable).
// Out: data   : the same slots, overwritten with the float bits of each sample's CIE76 distance to
//               the median, or -1 where the sample is not usable or fewer than min_photos samples are
//               (no consensus there). An invocation reads all its texel's samples before it writes,
//               and touches no other texel's slots, so in and out can share one buffer.
//      reject : word 0 of each texel (pass 2's output buffer, at the piece's reject offset): 1 where
//               a sample's distance exceeds max_delta_e (the only texels where pass 2 has anything
//               to decide), else 0.
//      tile_flags : per tile of the dispatch, set to 1 where a texel of the tile has a distance
//               over max_delta_e (the buffer comes cleared): pass 2 runs on those tiles only.
//      median : (DIAGNOSTICS only) per piece h x w vec4 (L*, a*, b*, number of usable samples); the
//               Lab part is 0 where none. Without DIAGNOSTICS a texel with fewer than min_photos
//               usable samples stops after counting them (no colour work; nothing reads its median).
// The median of each channel separately (marginal median); an even count takes the mean of the two
// middle values, like numpy.median. The samples are sorted by a fixed sorting network on vec3
// (componentwise min / max sorts the three channels at once), SORT_NETWORK from consensus.py, over
// MAX_SAMPLES slots: unusable samples and the slots past n_samples hold BIG, so they sort last and
// the middle ranks of the n usable ones are at (n - 1) / 2 and n / 2. Every array index is a
// constant after unrolling, so the per-texel arrays stay in registers on llvmpipe.
// sRGB decoding: the 8-bit table srgb_linear (float64 IEC 61966-2-1 decoding, rounded to float32).
#ifdef COMPUTE_SHADER
layout(local_size_x = 8, local_size_y = 8) in;

#include "consensus_lab.glsl"

#ifndef MAX_SAMPLES
#define MAX_SAMPLES 8
#endif

layout(std430, binding = 0) buffer Data { uint data[]; };
layout(std430, binding = 1) readonly buffer Inside { uint inside[]; };
layout(std430, binding = 2) writeonly buffer Reject { uint reject[]; };
layout(std430, binding = 3) readonly buffer Pieces { ivec4 pieces[]; };
layout(std430, binding = 4) readonly buffer Tiles { ivec4 tiles[]; };
layout(std430, binding = 7) writeonly buffer TileFlags { uint tile_flags[]; };
#ifdef DIAGNOSTICS
layout(std430, binding = 5) writeonly buffer Median { vec4 median[]; };
#endif
uniform int n_tiles;
uniform int min_photos;
uniform float max_delta_e;
uniform float srgb_linear[256];

const uint USABLE = 255u;
const float BIG = 1.0e30;   // above any L*a*b* value

// compare-exchange of slots i < j: the smaller in i (per channel)
#define CE(i, j) { vec3 a_ = s[i]; s[i] = min(a_, s[j]); s[j] = max(a_, s[j]); }

vec3 srgb8_to_lab_table(uint p) {
    vec3 lin = vec3(srgb_linear[p & 0xFFu], srgb_linear[(p >> 8u) & 0xFFu], srgb_linear[(p >> 16u) & 0xFFu]);
    vec3 f = lab_f(SRGB_TO_XYZ * lin / LAB_WHITE_D65);
    return vec3(116.0 * f.y - 16.0, 500.0 * (f.x - f.y), 200.0 * (f.y - f.z));
}

#include "include/consensus_tiles.glsl"

void main() {
    ivec4 pa, pb;
    ivec2 q;
    if (!consensus_texel(pa, pb, q)) return;
    int n_samples = pb.x;
    ivec2 size = pa.zw;
    int texels = size.x * size.y;
    int local = q.y * size.x + q.x;
    int t = pa.x + local;   // sample 0's slot; sample k at t + k * texels
    int ti = pa.y + local;  // the texel's byte in inside
    bool in_polygon = ((inside[ti >> 2] >> (8 * (ti & 3))) & 0xFFu) != 0u;

    uint p[MAX_SAMPLES];
    int n = 0;
    for (int k = 0; k < MAX_SAMPLES; ++k) {
        p[k] = k < n_samples && in_polygon ? data[t + k * texels] : 0u;   // alpha 0: not usable
        n += int((p[k] >> 24u) == USABLE);
    }
    bool decided = n >= min_photos;
#ifndef DIAGNOSTICS
    if (!decided) {
        for (int k = 0; k < n_samples; ++k) data[t + k * texels] = floatBitsToUint(-1.0);
        reject[pb.y + local] = 0u;
        return;
    }
#endif
    vec3 lab[MAX_SAMPLES];
    for (int k = 0; k < MAX_SAMPLES; ++k)
        lab[k] = (p[k] >> 24u) == USABLE ? srgb8_to_lab_table(p[k]) : vec3(BIG);
    vec3 s[MAX_SAMPLES] = lab;
    SORT_NETWORK
    int lo = (n - 1) / 2, hi = n / 2;
    vec3 at_lo = vec3(0.0), at_hi = vec3(0.0);
    for (int k = 0; k < MAX_SAMPLES; ++k) {
        if (k == lo) at_lo = s[k];
        if (k == hi) at_hi = s[k];
    }
    vec3 med = n > 0 ? 0.5 * (at_lo + at_hi) : vec3(0.0);
#ifdef DIAGNOSTICS
    median[pa.y + local] = vec4(med, float(n));
#endif
    bool any_over = false;
    for (int k = 0; k < MAX_SAMPLES; ++k)
        if (k < n_samples) {
            float d = decided && (p[k] >> 24u) == USABLE ? distance(lab[k], med) : -1.0;
            any_over = any_over || d > max_delta_e;
            data[t + k * texels] = floatBitsToUint(d);
        }
    reject[pb.y + local] = uint(any_over);
    // every writer writes the same value: no atomics needed
    if (any_over) tile_flags[gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x] = 1u;
}
#endif
