// Exact capped distance (distance.py, caps up to EXACT_MAX_CAP) on tiles packed side by side in one
// canvas, in two separable passes over the offsets |dy|, |dx| <= reach (= ceil(cap) - 1: every
// offset shorter than cap). A seed counts only when it has the texel's own label, so packed masks
// never see each other's areas.
//   PASS 0 (columns): col = label << 8 | v, v = the smallest |dy| <= reach to an area texel of the
//          same label in the same column (NONE if there is none); -1 where the label is -1.
//   PASS 1 (rows):    distance = min(sqrt(min over |dx| <= reach of dx^2 + v(x + dx)^2), cap) over
//          the texels of the same label in the row; cap where there is none. The scan stops once
//          dx^2 alone reaches the best found, so texels near the area (most of the work) are cheap.

#ifdef COMPUTE_SHADER
layout(local_size_x = 8, local_size_y = 8) in;

const int NONE = 255;      // no area texel within reach in the column (reach <= 254)

uniform ivec2 size;        // canvas width, height in texels
uniform int reach;         // ceil(cap) - 1, texels

#if PASS == 0
layout(std430, binding = 0) readonly buffer Area { uint area[]; };    // bit i & 31 of word i >> 5: texel i
layout(std430, binding = 1) readonly buffer Labels { int labels[]; }; // tile per texel, -1 = gap
layout(std430, binding = 2) writeonly buffer Col { int col[]; };

bool in_area(int i) { return ((area[i >> 5] >> uint(i & 31)) & 1u) != 0u; }
#else
layout(std430, binding = 2) readonly buffer Col { int col[]; };
layout(std430, binding = 3) writeonly buffer Dist { float dist[]; };
uniform float cap;         // texels
#endif

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= size.x || p.y >= size.y) return;
    int i = p.y * size.x + p.x;
#if PASS == 0
    int label = labels[i];
    if (label < 0) { col[i] = -1; return; }
    int v = NONE;
    if (in_area(i)) {
        v = 0;
    } else {
        for (int dy = 1; dy <= reach; ++dy) {   // nearest first: the first hit is the answer
            int up = i - dy * size.x, down = i + dy * size.x;
            if ((p.y - dy >= 0 && in_area(up) && labels[up] == label)
                || (p.y + dy < size.y && in_area(down) && labels[down] == label)) { v = dy; break; }
        }
    }
    col[i] = (label << 8) | v;
#else
    int c = col[i];
    if (c < 0) { dist[i] = cap; return; }
    int label = c >> 8, v = c & 255;
    int best = v == NONE ? 0x7fffffff : v * v;   // squared distance of the nearest seed so far
    for (int dx = 1; dx <= reach && dx * dx < best; ++dx) {
        if (p.x - dx >= 0) {
            int q = col[i - dx];
            if ((q >> 8) == label && (q & 255) != NONE) best = min(best, dx * dx + (q & 255) * (q & 255));
        }
        if (p.x + dx < size.x) {
            int q = col[i + dx];
            if ((q >> 8) == label && (q & 255) != NONE) best = min(best, dx * dx + (q & 255) * (q & 255));
        }
    }
    // sqrt of the same integer-valued float as the jump flooding's, so equal seeds give equal bits
    dist[i] = best == 0x7fffffff ? cap : min(sqrt(float(best)), cap);
#endif
}
#endif
