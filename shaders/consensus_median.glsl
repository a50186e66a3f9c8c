// Consensus of the photos (fxtex/consensus.py), pass 1 of 2: per texel, the median in CIELAB over the
// photos' usable samples, and every sample's CIE76 distance to it.
// In:  rgba  : n_samples x (h x w) RGBA8 packed one per uint (r in the low byte), sample-major;
//              alpha 255 = usable (texels outside the facade polygon arrive with alpha 0).
// Out: median: h x w vec4 (L*, a*, b*, number of usable samples); the Lab part is 0 where none.
//      delta_e: n_samples x (h x w) CIE76 distance of each usable sample to the median, or -1 where
//               the sample is not usable or fewer than min_photos samples are (no consensus there).
// The median of each channel separately (marginal median); an even count takes the mean of the
// two middle values, like numpy.median. Selection by rank (for each value, how many are smaller
// and how many not larger), O(n^2) comparisons with no writes to the per-texel arrays, which
// suits both GPUs and llvmpipe for the n <= MAX_SAMPLES (~32) photos of a facade.
#ifdef COMPUTE_SHADER
layout(local_size_x = 8, local_size_y = 8) in;

#include "consensus_lab.glsl"

#ifndef MAX_SAMPLES
#define MAX_SAMPLES 32
#endif

layout(std430, binding = 0) readonly buffer Rgba { uint rgba[]; };
layout(std430, binding = 1) writeonly buffer Median { vec4 median[]; };
layout(std430, binding = 2) writeonly buffer DeltaE { float delta_e[]; };
uniform ivec2 size;        // (w, h) texels
uniform int n_samples;     // <= MAX_SAMPLES
uniform int min_photos;

const uint USABLE = 255u;

bvec3 both(bvec3 a, bvec3 b) { return bvec3(a.x && b.x, a.y && b.y, a.z && b.z); }

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (q.x >= size.x || q.y >= size.y) return;
    int texels = size.x * size.y;
    int t = q.y * size.x + q.x;

    vec3 lab[MAX_SAMPLES];   // the usable samples' colours, in sample order
    int n = 0;
    for (int k = 0; k < n_samples; ++k) {
        uint p = rgba[k * texels + t];
        if ((p >> 24u) == USABLE) lab[n++] = srgb8_to_lab(uvec3(p, p >> 8u, p >> 16u) & 0xFFu);
    }
    // the values of rank lo = (n - 1) / 2 and hi = n / 2 (equal for odd n), per channel
    int lo = (n - 1) / 2, hi = n / 2;
    vec3 at_lo = vec3(0.0), at_hi = vec3(0.0);
    for (int i = 0; i < n; ++i) {
        vec3 v = lab[i];
        ivec3 below = ivec3(0), not_above = ivec3(0);
        for (int j = 0; j < n; ++j) {
            below += ivec3(lessThan(lab[j], v));
            not_above += ivec3(lessThanEqual(lab[j], v));
        }
        // v holds ranks below .. not_above - 1 (ties share theirs)
        bvec3 has_lo = both(lessThanEqual(below, ivec3(lo)), greaterThan(not_above, ivec3(lo)));
        bvec3 has_hi = both(lessThanEqual(below, ivec3(hi)), greaterThan(not_above, ivec3(hi)));
        at_lo = mix(at_lo, v, has_lo);
        at_hi = mix(at_hi, v, has_hi);
    }
    vec3 med = 0.5 * (at_lo + at_hi);
    median[t] = vec4(med, float(n));
    bool decided = n >= min_photos;
    int u = 0;
    for (int k = 0; k < n_samples; ++k) {
        uint p = rgba[k * texels + t];
        float d = -1.0;
        if ((p >> 24u) == USABLE) {
            if (decided) d = distance(lab[u], med);
            ++u;
        }
        delta_e[k * texels + t] = d;
    }
}
#endif
