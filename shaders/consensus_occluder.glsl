// Unseen through an occluder (fxtex/stages/occluder.py steps 7-8), after the vote: a usable sample is
// foreign where the mean of its colour's occluder share over the 3 x 3 texels around (where the
// same sample is usable) exceeds the piece's limit; foreign samples are rejected, and so are the
// vote's rejections, except at a texel where every sample the vote kept is foreign (the occluder
// won the vote: the others are given back).
// Tiles and pieces as in consensus_median.glsl, but pieces[2 p + 1] = (n_samples, word offset,
// floatBitsToInt(limit), -).
// In:  score : per piece n_samples x (h x w) float, the sample's colour's occluder share (0..1),
//              -1 = not usable.
//      vote  : per piece ceil(n_samples / 32) x (h x w) uint, bit k % 32 of word k / 32 = sample k
//              rejected by the vote.
// Out: vote  : overwritten in place with the final rejections (an invocation reads its texel's
//              words before it writes them and touches no other texel's), so a tile the dispatch
//              leaves out (occluder.py: no share near the limit within its reach) keeps the vote.
#ifdef COMPUTE_SHADER
layout(local_size_x = 8, local_size_y = 8) in;

layout(std430, binding = 0) readonly buffer Score { float score[]; };
layout(std430, binding = 1) buffer Vote { uint vote[]; };
layout(std430, binding = 3) readonly buffer Pieces { ivec4 pieces[]; };
layout(std430, binding = 4) readonly buffer Tiles { ivec4 tiles[]; };
uniform int n_tiles;
uniform int radius;        // 1: 3 x 3

#include "include/consensus_tiles.glsl"

// the mean share of sample k over the texels lo..hi where it is usable
bool foreign(int base, ivec2 lo, ivec2 hi, int width, float limit) {
    float sum = 0.0;
    int cnt = 0;
    for (int y = lo.y; y <= hi.y; ++y)
        for (int x = lo.x; x <= hi.x; ++x) {
            float s = score[base + y * width + x];
            if (s >= 0.0) { sum += s; ++cnt; }
        }
    return cnt > 0 && sum / float(cnt) > limit;
}

void main() {
    ivec4 pa, pb;
    ivec2 q;
    if (!consensus_texel(pa, pb, q)) return;
    int n_samples = pb.x;
    ivec2 size = pa.zw;
    int texels = size.x * size.y;
    int t = q.y * size.x + q.x;
    float limit = intBitsToFloat(pb.z);
    ivec2 lo = max(q - radius, ivec2(0));
    ivec2 hi = min(q + radius, size - 1);
    // one pass over the samples: the foreign ones as bits (MAX_WORDS words: the batch's sample
    // count rounded up), then the vote's outcome, then the words
    uint fbits[MAX_WORDS];
    bool any_kept = false, clean_kept = false;
    for (int j = 0; j < MAX_WORDS; ++j) fbits[j] = 0u;
    for (int k = 0; k < n_samples; ++k) {
        int base = pa.x + k * texels;
        if (score[base + t] < 0.0) continue;
        bool f = foreign(base, lo, hi, size.x, limit);
        if (f) fbits[k >> 5] |= 1u << uint(k & 31);
        if (((vote[pb.y + (k >> 5) * texels + t] >> uint(k & 31)) & 1u) == 0u) {
            any_kept = true;
            clean_kept = clean_kept || !f;
        }
    }
    bool elected = any_kept && !clean_kept;
    for (int j = 0; j < (n_samples + 31) / 32; ++j) {
        uint voted = vote[pb.y + j * texels + t];
        vote[pb.y + j * texels + t] = fbits[j] | (elected ? 0u : voted);
    }
}
#endif
