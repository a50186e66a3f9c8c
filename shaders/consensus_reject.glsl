// Consensus of the photos (fxtex/consensus.py), pass 2 of 2: the decision. A sample whose CIE76
// distance (pass 1) at a texel exceeds max_delta_e is rejected there if the mean of its distances
// over the 3 x 3 texels around, where that sample was decided (>= 0), exceeds it too: no
// flicker from single noisy texels, no growth past an occluder's outline. Where every decided
// sample of a texel would be rejected there is no consensus, and none is (the paper's rule,
// master + fill, decides there).
// In:  delta_e : n_samples x (h x w) float, -1 = not decided (pass 1).
// Out: smoothed: n_samples x (h x w) float, the 3 x 3 mean where the distance exceeds max_delta_e
//                (the only place it decides anything), -1 elsewhere.
//      reject  : n_samples x (h x w) uint, 1 = rejected.
#ifdef COMPUTE_SHADER
layout(local_size_x = 8, local_size_y = 8) in;

layout(std430, binding = 0) readonly buffer DeltaE { float delta_e[]; };
layout(std430, binding = 1) writeonly buffer Smoothed { float smoothed[]; };
layout(std430, binding = 2) buffer Reject { uint reject[]; };
uniform ivec2 size;        // (w, h) texels
uniform int n_samples;
uniform float max_delta_e;
uniform int radius;        // 1: 3 x 3

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (q.x >= size.x || q.y >= size.y) return;
    int texels = size.x * size.y;
    int t = q.y * size.x + q.x;
    ivec2 lo = max(q - radius, ivec2(0));
    ivec2 hi = min(q + radius, size - 1);
    int decided = 0, rejected = 0;
    for (int k = 0; k < n_samples; ++k) {
        int base = k * texels;
        float sm = -1.0;
        uint r = 0u;
        float own = delta_e[base + t];
        if (own >= 0.0) ++decided;
        if (own > max_delta_e) {
            float sum = 0.0;
            int cnt = 0;
            for (int y = lo.y; y <= hi.y; ++y)
                for (int x = lo.x; x <= hi.x; ++x) {
                    float d = delta_e[base + y * size.x + x];
                    if (d >= 0.0) { sum += d; ++cnt; }
                }
            sm = sum / float(cnt);
            if (sm > max_delta_e) { r = 1u; ++rejected; }
        }
        smoothed[base + t] = sm;
        reject[base + t] = r;
    }
    if (decided > 0 && rejected == decided)
        for (int k = 0; k < n_samples; ++k) reject[k * texels + t] = 0u;
}
#endif
