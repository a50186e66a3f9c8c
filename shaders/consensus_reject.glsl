// Consensus of the photos (fxtex/consensus.py), pass 2 of 2: the decision. A sample whose CIE76
// distance (pass 1) at a texel exceeds max_delta_e is rejected there if the mean of its distances
// over the 3 x 3 texels around, where that sample was decided (>= 0), exceeds it too: no
// flicker from single noisy texels, no growth past an occluder's outline. Where every decided
// sample of a texel would be rejected there is no consensus, and none is (the paper's rule,
// master + fill, decides there).
// Tiles and pieces as in consensus_median.glsl; pieces[2 p + 1] = (n_samples, reject offset, -, -).
// In:  delta_e : per piece n_samples x (h x w) float, -1 = not decided (pass 1, in the buffer that
//                brought the samples).
//      reject  : word 0 of each texel, pass 1's flag: 0 where no distance exceeds max_delta_e;
//                nothing is rejected there, and the texel is done without reading its distances.
// Out: reject  : per piece ceil(n_samples / 32) x (h x w) uint, bit k % 32 of word k / 32 set =
//                sample k rejected (one word per texel for up to 32 photos, not a flag per sample).
//      smoothed: (DIAGNOSTICS only) per piece n_samples x (h x w) float, the 3 x 3 mean where the
//                distance exceeds max_delta_e (the only place it decides anything), -1 elsewhere.
#ifdef COMPUTE_SHADER
layout(local_size_x = 8, local_size_y = 8) in;

layout(std430, binding = 0) readonly buffer DeltaE { float delta_e[]; };
layout(std430, binding = 2) buffer Reject { uint reject[]; };
layout(std430, binding = 3) readonly buffer Pieces { ivec4 pieces[]; };
layout(std430, binding = 4) readonly buffer Tiles { ivec4 tiles[]; };
#ifdef DIAGNOSTICS
layout(std430, binding = 6) writeonly buffer Smoothed { float smoothed[]; };
#endif
uniform int n_tiles;
uniform float max_delta_e;
uniform int radius;        // 1: 3 x 3

#include "include/consensus_tiles.glsl"

void main() {
    ivec4 pa, pb;
    ivec2 q;
    if (!consensus_texel(pa, pb, q)) return;
    int n_samples = pb.x;
    ivec2 size = pa.zw;
    int texels = size.x * size.y;
    int t = q.y * size.x + q.x;
    if (reject[pb.y + t] == 0u) {
        for (int j = 0; j < (n_samples + 31) / 32; ++j) reject[pb.y + j * texels + t] = 0u;
#ifdef DIAGNOSTICS
        for (int k = 0; k < n_samples; ++k) smoothed[pa.x + k * texels + t] = -1.0;
#endif
        return;
    }
    ivec2 lo = max(q - radius, ivec2(0));
    ivec2 hi = min(q + radius, size - 1);
    int decided = 0, rejected = 0;
    uint word = 0u;
    for (int k = 0; k < n_samples; ++k) {
        int base = pa.x + k * texels;
        float own = delta_e[base + t];
        if (own >= 0.0) ++decided;
        float sm = -1.0;
        if (own > max_delta_e) {
            float sum = 0.0;
            int cnt = 0;
            for (int y = lo.y; y <= hi.y; ++y)
                for (int x = lo.x; x <= hi.x; ++x) {
                    float d = delta_e[base + y * size.x + x];
                    if (d >= 0.0) { sum += d; ++cnt; }
                }
            sm = sum / float(cnt);
            if (sm > max_delta_e) { word |= 1u << uint(k & 31); ++rejected; }
        }
#ifdef DIAGNOSTICS
        smoothed[base + t] = sm;
#endif
        if ((k & 31) == 31 || k == n_samples - 1) {
            reject[pb.y + (k >> 5) * texels + t] = word;
            word = 0u;
        }
    }
    if (decided > 0 && rejected == decided)
        for (int j = 0; j < (n_samples + 31) / 32; ++j) reject[pb.y + j * texels + t] = 0u;
}
#endif
