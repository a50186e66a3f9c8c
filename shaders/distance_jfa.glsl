// Jump flooding (Rong & Tan 2006) on tiles packed side by side in one canvas: distance.py.
// Per texel the buffers hold the nearest area texel found so far, packed as (y << 16) | x, -1 when
// none. A candidate counts only when the texel it is read from lies in the same tile (label):
// every texel holds a seed of its own tile (true at the start, kept by this rule), so packed masks
// never see each other's areas.
//   PASS 0: one jump of `step` texels: read src, write dst (ping-pong).
//   PASS 1: distance = min(|texel - seed|, cap) in texels (cap where no seed), float per texel.

#ifdef COMPUTE_SHADER
layout(local_size_x = 8, local_size_y = 8) in;

layout(std430, binding = 0) readonly buffer Src { int src[]; };
layout(std430, binding = 1) readonly buffer Labels { int labels[]; };  // tile per texel, -1 = gap
#if PASS == 0
layout(std430, binding = 2) writeonly buffer Dst { int dst[]; };
uniform int step;           // jump length, texels
#else
layout(std430, binding = 2) writeonly buffer Dist { float dist[]; };
uniform float cap;          // texels
#endif
uniform ivec2 size;         // canvas width, height in texels

float d2(ivec2 p, int seed) {
    ivec2 s = ivec2(seed & 0xffff, seed >> 16);
    vec2 d = vec2(s - p);
    return dot(d, d);
}

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= size.x || p.y >= size.y) return;
    int i = p.y * size.x + p.x;
    int label = labels[i];
#if PASS == 0
    int best = src[i];
    float best_d2 = best >= 0 ? d2(p, best) : 3.0e38;
    if (label >= 0) {
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                ivec2 q = p + ivec2(dx, dy) * step;
                if ((dx == 0 && dy == 0) || any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size))) continue;
                int j = q.y * size.x + q.x;
                int s = src[j];
                if (s < 0 || labels[j] != label) continue;
                float e = d2(p, s);
                // ties go to the smaller (y, x), so the result does not depend on the visiting order
                if (e < best_d2 || (e == best_d2 && s < best)) { best = s; best_d2 = e; }
            }
        }
    }
    dst[i] = best;
#else
    int s = src[i];
    dist[i] = (s >= 0 && label >= 0) ? min(sqrt(d2(p, s)), cap) : cap;
#endif
}
#endif
