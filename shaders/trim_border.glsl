// NCC border trimming (trim.py; the module docstring defines every quantity) on a canvas of
// packed samples; a texel only looks at texels of its own tile (label). One invocation per
// examined texel (usable, row 1 .. B-1): `texels` lists them sorted by row (trim.py), a dispatch
// handles texels[first .. first + count).
//   PASS 0  row, outward direction and profiles v_0 .. v_S       -> prof, state
//   PASS 1  window statistics of the row pairs -> stable or not  -> removed (2 = stable, 0 = not)
//   PASS 2  (once per row k = 1 .. B-1, over that row's texels) unstable texels next to the
//           occluded area (k = 1) or to a removed texel of row k - 1 are removed -> removed (1)
// STABLE_ROWS (S, 1 .. 6) is a compile-time define; state is -1 (not examined) unless PASS 0 set it.

#ifdef COMPUTE_SHADER
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Labels { int labels[]; };   // tile per texel, -1 = none
layout(std430, binding = 1) readonly buffer Dist { float dist[]; };     // texels to the occluded area
layout(std430, binding = 2) readonly buffer Lum { float lum[]; };       // luminance 0 .. 1
layout(std430, binding = 3) readonly buffer Usable { int usable[]; };   // 1 = usable polygon texel
layout(std430, binding = 4) buffer Prof { float prof[]; };              // v_0 .. v_S per texel
layout(std430, binding = 5) buffer State { int state[]; };              // row | defined << 8, -1 = not examined
layout(std430, binding = 6) buffer Removed { int removed[]; };          // 2 stable, 1 removed
layout(std430, binding = 7) readonly buffer Texels { int texels[]; };   // examined texels y * width + x

uniform ivec2 size;    // canvas width, height, texels
uniform int band;      // B
uniform int first;     // this dispatch's part of texels[]
uniform int count;

const int DEFINED = 256;
const int NV = STABLE_ROWS + 1;   // profile values per texel

bool in_tile(ivec2 q, int label) {
    return all(greaterThanEqual(q, ivec2(0))) && all(lessThan(q, size)) && labels[q.y * size.x + q.x] == label;
}

#if PASS == 1
uniform int radius;        // W // 2
uniform float min_ncc;     // trim_min_ncc
uniform float max_step;    // trim_max_step, luminance
uniform float flat_var;    // trim_flat_std^2
uniform float noise_var;   // NOISE_FLOOR^2
uniform int min_pairs;     // MIN_PAIRS
#elif PASS == 2
uniform int row;           // k, 1 .. B-1
#endif

#if PASS == 0
bool tap_ok(ivec2 q, int label) {
    return in_tile(q, label) && usable[q.y * size.x + q.x] == 1;
}

// lum at pos (texel index coordinates) when all four taps are usable texels of the tile
bool bilinear(vec2 pos, int label, out float value) {
    ivec2 q = ivec2(floor(pos));
    vec2 f = pos - vec2(q);
    if (!(tap_ok(q, label) && tap_ok(q + ivec2(1, 0), label) && tap_ok(q + ivec2(0, 1), label)
          && tap_ok(q + ivec2(1, 1), label))) { value = 0.0; return false; }
    int i = q.y * size.x + q.x;
    float a = lum[i], b = lum[i + 1], c = lum[i + size.x], d = lum[i + size.x + 1];
    value = a * (1.0 - f.y) * (1.0 - f.x) + c * f.y * (1.0 - f.x) + b * (1.0 - f.y) * f.x + d * f.y * f.x;
    return true;
}

// central difference along axis e, one-sided at the tile's edge, 0 when the tile is one texel across
float derivative(ivec2 p, ivec2 e, int label, float here) {
    bool fwd = in_tile(p + e, label), back = in_tile(p - e, label);
    float df = fwd ? dist[(p + e).y * size.x + (p + e).x] : 0.0;
    float db = back ? dist[(p - e).y * size.x + (p - e).x] : 0.0;
    if (fwd && back) return (df - db) / 2.0;
    if (fwd) return df - here;
    if (back) return here - db;
    return 0.0;
}
#endif

void main() {
    int t = int(gl_GlobalInvocationID.x);
    if (t >= count) return;
    int i = texels[first + t];
    ivec2 p = ivec2(i % size.x, i / size.x);
    int label = labels[i];
#if PASS == 0
    float d = dist[i];
    int row = int(floor(d + 0.5));
    if (label < 0 || usable[i] != 1 || row < 1 || row > band - 1) return;  // not listed, in fact
    vec2 g = vec2(derivative(p, ivec2(1, 0), label, d), derivative(p, ivec2(0, 1), label, d));  // (x, y)
    float norm = length(g);
    bool defined = norm > 0.0;
    prof[i * NV] = lum[i];
    if (defined) g /= norm;
    for (int j = 1; j <= STABLE_ROWS; ++j) {
        float value = 0.0;
        defined = defined && bilinear(vec2(p) + float(j) * g, label, value);
        prof[i * NV + j] = value;
    }
    state[i] = row | (defined ? DEFINED : 0);
#elif PASS == 1
    int s = state[i];
    if (label < 0 || s < 0) return;
    int k = s & 255;
    // the window: texels of row k with defined profiles, |q - p|_inf <= radius; two passes
    // (means, then centred sums) keep float32 variances accurate
    int n = 0;
    float mean[NV];
    for (int j = 0; j < NV; ++j) mean[j] = 0.0;
    for (int dy = -radius; dy <= radius; ++dy) {
        for (int dx = -radius; dx <= radius; ++dx) {
            ivec2 q = p + ivec2(dx, dy);
            if (!in_tile(q, label)) continue;
            int jq = q.y * size.x + q.x;
            int sq = state[jq];
            if (sq < 0 || (sq & 255) != k || (sq & DEFINED) == 0) continue;
            n += 1;
            for (int j = 0; j < NV; ++j) mean[j] += prof[jq * NV + j];
        }
    }
    if (n < min_pairs) { removed[i] = 0; return; }
    for (int j = 0; j < NV; ++j) mean[j] /= float(n);
    float var[NV], cov[NV];   // cov[j]: of v_j and v_j+1
    for (int j = 0; j < NV; ++j) { var[j] = 0.0; cov[j] = 0.0; }
    for (int dy = -radius; dy <= radius; ++dy) {
        for (int dx = -radius; dx <= radius; ++dx) {
            ivec2 q = p + ivec2(dx, dy);
            if (!in_tile(q, label)) continue;
            int jq = q.y * size.x + q.x;
            int sq = state[jq];
            if (sq < 0 || (sq & 255) != k || (sq & DEFINED) == 0) continue;
            float e[NV];
            for (int j = 0; j < NV; ++j) { e[j] = prof[jq * NV + j] - mean[j]; var[j] += e[j] * e[j]; }
            for (int j = 0; j < STABLE_ROWS; ++j) cov[j] += e[j] * e[j + 1];
        }
    }
    bool stable = true;
    for (int j = 0; j < STABLE_ROWS; ++j) {
        float va = var[j] / float(n), vb = var[j + 1] / float(n), c = cov[j] / float(n);
        float r = c / sqrt((va + noise_var) * (vb + noise_var));
        bool flat_pair = va < flat_var && vb < flat_var;
        stable = stable && abs(mean[j] - mean[j + 1]) < max_step && (flat_pair || r >= min_ncc);
    }
    removed[i] = stable ? 2 : 0;
#else
    int s = state[i];
    if (label < 0 || s < 0 || (s & 255) != row || removed[i] == 2) return;
    bool next_to_removed = row == 1;
    for (int dy = -1; dy <= 1 && !next_to_removed; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
            ivec2 q = p + ivec2(dx, dy);
            if ((dx == 0 && dy == 0) || !in_tile(q, label)) continue;
            int j = q.y * size.x + q.x;
            int sq = state[j];
            if (sq >= 0 && (sq & 255) == row - 1 && removed[j] == 1) { next_to_removed = true; break; }
        }
    }
    if (next_to_removed) removed[i] = 1;
#endif
}
#endif
