// Exact capped distance (distance.py, caps up to EXACT_MAX_CAP) on tiles packed side by side in one
// canvas, in two separable passes over the offsets |dy|, |dx| <= reach (= ceil(cap) - 1: every
// offset shorter than cap). A seed (area texel) counts only when it has the texel's own label, so
// packed masks never see each other's areas.
//   PASS 0 (columns): col = (label + 1) << 8 | v, v = the smallest |dy| <= reach to a seed of the
//          same label in the same column (NONE if there is none); -1 where the label is -1.
//   PASS 1 (rows):    distance = min(sqrt(min over |dx| <= reach of dx^2 + v(x + dx)^2), cap) over
//          the texels of the same label in the row; cap where there is none. The scan stops once
//          dx^2 alone reaches the best found, so texels near the area (most of the work) are cheap.
// Both passes run over the 8 x 8 blocks listed in `blocks` only (each pass its own list): the
// others are all seeds (most of a trim crop is occluded), where distance.py set dist to 0 and col
// to 0, which PASS 1 reads as "v = 0, label from labels", or have no seed within reach, where
// distance.py set dist to cap (PASS 1 skips them; PASS 0 also runs on those whose col PASS 1 reads).

#ifdef COMPUTE_SHADER
layout(local_size_x = 8, local_size_y = 8) in;

const int NONE = 255;      // no seed within reach in the column (reach <= 254)

uniform ivec2 size;        // canvas width, height in texels
uniform int reach;         // ceil(cap) - 1, texels
uniform int n_blocks;      // entries of blocks[]

layout(std430, binding = 1) readonly buffer Labels { int labels[]; }; // tile per texel, -1 = gap
layout(std430, binding = 4) readonly buffer Blocks { int blocks[]; }; // by * blocks a row + bx
#if PASS == 0
// the seeds column-wise: bit b of word g * width + x is texel (x, 32 g + b), so one load tests 32
// texels of a column and findLSB / findMSB find the nearest seed among them
layout(std430, binding = 0) readonly buffer Seeds { uint seeds[]; };
layout(std430, binding = 2) writeonly buffer Col { int col[]; };

// the first seed row in [lo, hi] of column x, from lo downwards (-1 if none)
int first_down(int x, int lo, int hi) {
    for (int g = lo >> 5; g <= hi >> 5; ++g) {
        uint w = seeds[g * size.x + x];
        if (g == lo >> 5) w &= ~0u << uint(lo & 31);
        if (g == hi >> 5) w &= ~0u >> uint(31 - (hi & 31));
        if (w != 0u) return 32 * g + findLSB(w);
    }
    return -1;
}

// the first seed row in [lo, hi] of column x, from hi upwards (-1 if none)
int first_up(int x, int lo, int hi) {
    for (int g = hi >> 5; g >= lo >> 5; --g) {
        uint w = seeds[g * size.x + x];
        if (g == lo >> 5) w &= ~0u << uint(lo & 31);
        if (g == hi >> 5) w &= ~0u >> uint(31 - (hi & 31));
        if (w != 0u) return 32 * g + findMSB(w);
    }
    return -1;
}
#else
layout(std430, binding = 2) readonly buffer Col { int col[]; };
layout(std430, binding = 3) writeonly buffer Dist { float dist[]; };
uniform float cap;         // texels

// v of texel j if it has this label, else -1
int column_distance(int j, int label) {
    int c = col[j];
    if (c == 0) return labels[j] == label ? 0 : -1;   // in a block of seeds
    return (c >> 8) - 1 == label && (c & 255) != NONE ? c & 255 : -1;
}
#endif

void main() {
    int b = int(gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x);
    if (b >= n_blocks) return;
    int blocks_x = (size.x + 7) / 8;
    ivec2 p = ivec2(blocks[b] % blocks_x, blocks[b] / blocks_x) * 8 + ivec2(gl_LocalInvocationID.xy);
    if (p.x >= size.x || p.y >= size.y) return;
    int i = p.y * size.x + p.x;
#if PASS == 0
    int label = labels[i];
    if (label < 0) { col[i] = -1; return; }
    int v = NONE;
    if (((seeds[(p.y >> 5) * size.x + p.x] >> uint(p.y & 31)) & 1u) != 0u) {
        v = 0;
    } else {
        // nearest below, then nearest above within the nearer of reach and that; a seed of
        // another label is passed over (the search goes on past it)
        int hi = min(p.y + reach, size.y - 1);
        for (int r = first_down(p.x, p.y + 1, hi); r >= 0; r = first_down(p.x, r + 1, hi)) {
            if (labels[r * size.x + p.x] == label) { v = r - p.y; break; }
        }
        int lo = max(p.y - min(reach, v - 1), 0);
        for (int r = first_up(p.x, lo, p.y - 1); r >= 0; r = first_up(p.x, lo, r - 1)) {
            if (labels[r * size.x + p.x] == label) { v = p.y - r; break; }
        }
    }
    col[i] = ((label + 1) << 8) | v;
#else
    int c = col[i];   // not 0: this block is listed, so PASS 0 wrote it
    if (c < 0) { dist[i] = cap; return; }
    int label = (c >> 8) - 1, v = c & 255;
    int best = v == NONE ? 0x7fffffff : v * v;   // squared distance of the nearest seed so far
    for (int dx = 1; dx <= reach && dx * dx < best; ++dx) {
        int l = p.x - dx >= 0 ? column_distance(i - dx, label) : -1;
        int r = p.x + dx < size.x ? column_distance(i + dx, label) : -1;
        if (l >= 0) best = min(best, dx * dx + l * l);
        if (r >= 0) best = min(best, dx * dx + r * r);
    }
    // sqrt of the same integer-valued float as the jump flooding's, so equal seeds give equal bits
    dist[i] = best == 0x7fffffff ? cap : min(sqrt(float(best)), cap);
#endif
}
#endif
