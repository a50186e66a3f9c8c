// NCC border trimming (trim.py; the module docstring defines every quantity) on a canvas of
// packed samples; a texel only looks at texels of its own tile (label). One invocation per
// examined texel (usable, row 1 .. B-1) a pass asks: `texels` lists them sorted by row (trim.py);
// a dispatch handles texels[first .. first + count) (listed = 0) or the t in sub[first .. first +
// count) (listed = 1). Per-texel buffers span the canvas; prof (8 floats: two vec4 loads) and
// removed are per list entry t (compact: a canvas is mostly not examined), index maps a texel to
// its t (-1: not examined; uploaded by trim.py).
//   PASS 0  row, outward direction and profiles v_0 .. v_S       -> prof, state
//           (row 1: every texel; a row k > 1: the texels of the windows PASS 1 will read, listed)
//   PASS 1  (once per row k = 1 .. B-1) the texels that can be removed: all of row 1 (next to the
//           occluded area), in a row k > 1 those PASS 2 listed; only for them the window
//           statistics of the row pairs -> stable or not -> removed (2 = stable, 1 = removed, 0 =
//           cannot be removed); the removed ones are appended to sub[removed_at ..]
//   PASS 2  (after PASS 1 of row k, over the texels it removed) mark 0: every examined texel of
//           row k + 1 within radius + 1 (the windows of their 8-neighbours) gets need >= 2 (k + 1)
//           and is listed for PASS 0; mark 1: their 8-neighbours of the same tile in row k + 1
//           get need = 2 (k + 1) + 1 and are listed for PASS 1 (each texel once: atomicMax says
//           who raised it first; a list's order varies, its set and every result keyed by t do not)
// So, row by row outward, the costly profiles and windows follow the removal front, not the
// whole band (need is 0 at the start and only grows); a row without a removal ends the pass.
// STABLE_ROWS (S, 1 .. 6) is a compile-time define. state is 0 (not examined: trim.py clears it)
// unless PASS 0 set it to row | DEFINED | label << 9 (row >= 1, label < 2^22): one load and one
// compare tell a neighbour's tile, row and definedness at once.

#ifdef COMPUTE_SHADER
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Labels { int labels[]; };   // tile per texel, -1 = none
layout(std430, binding = 1) readonly buffer Dist { float dist[]; };     // texels to the occluded area
layout(std430, binding = 2) readonly buffer Lum { float lum[]; };       // usable polygon texels: luminance 0 .. 1; -1 elsewhere
layout(std430, binding = 3) buffer Index { int index[]; };              // per texel: its t, -1 if not examined
layout(std430, binding = 4) buffer Prof { float prof[]; };              // v_0 .. v_S per t (8 floats a t)
layout(std430, binding = 4) readonly buffer Prof4 { vec4 prof4[]; };    // the same, 2 loads a t
layout(std430, binding = 5) buffer State { int state[]; };              // per texel, see above
layout(std430, binding = 5) readonly buffer State4 { ivec4 state4[]; };  // the same, 4 texels a load
layout(std430, binding = 6) buffer Removed { int removed[]; };          // per t: 2 stable, 1 removed, 0 neither
layout(std430, binding = 7) readonly buffer Texels { int texels[]; };   // examined texels y * width + x
layout(std430, binding = 8) buffer Need { int need[]; };                // per texel: 2 k + 1 asked in row k, 2 k in a window
layout(std430, binding = 9) buffer Sub { int sub[]; };                  // lists of t: PASS 0's, PASS 1's, the removed
layout(std430, binding = 10) buffer Counters { int counters[]; };       // their lengths

uniform ivec2 size;    // canvas width, height, texels
uniform int band;      // B
uniform int first;     // this dispatch's part of texels[] (listed = 0) or of sub[] (listed = 1)
uniform int count;
uniform int listed;    // 1: the invocation's t is sub[first + invocation]
uniform int removed_at;  // where in sub[] PASS 1 appends the texels it removes

const int DEFINED = 256;
const int LABEL_SHIFT = 9;
const int MAX_RADIUS = 15;        // trim.py check_settings: trim_window_texels <= 31
const int NV = STABLE_ROWS + 1;   // profile values per texel

bool in_canvas(ivec2 q) { return all(greaterThanEqual(q, ivec2(0))) && all(lessThan(q, size)); }

#if PASS == 0
#elif PASS == 2
uniform int radius;        // W // 2
uniform int row;           // k, 1 .. B-2
uniform int mark;          // 0: the windows, 1: the 8-neighbours in row k + 1
uniform ivec2 next_rows;   // row k + 1's part of texels[]: t in [x, y)
uniform int append_at;     // where in sub[] this mark appends the texels it marks first
#else
uniform int radius;        // W // 2
uniform int row;           // k, 1 .. B-1
#endif
#if PASS == 1
uniform float min_ncc;     // trim_min_ncc
uniform float max_step;    // trim_max_step, luminance
uniform float flat_var;    // trim_flat_std^2
uniform float noise_var;   // NOISE_FLOOR^2
uniform int min_pairs;     // MIN_PAIRS
#endif

#if PASS == 0
bool in_tile(ivec2 q, int label) { return in_canvas(q) && labels[q.y * size.x + q.x] == label; }

// usable texel of the tile: its luminance (>= 0), else -1
float tap(ivec2 q, int label) { return in_tile(q, label) ? lum[q.y * size.x + q.x] : -1.0; }

// lum at p + o (texel index coordinates) when all four taps are usable texels of the tile. The
// integer texel and the fraction come from the offset o alone: p + o in float32 would round the
// fraction by p's magnitude, so a sample's result would depend on where its tile lies on the
// canvas (i.e. on the other samples of the batch, and a chunked bake would differ from one run)
bool bilinear(ivec2 p, vec2 o, int label, out float value) {
    vec2 fo = floor(o);
    ivec2 q = p + ivec2(fo);
    vec2 f = o - fo;
    float a = tap(q, label), b = tap(q + ivec2(1, 0), label);
    float c = tap(q + ivec2(0, 1), label), d = tap(q + ivec2(1, 1), label);
    if (a < 0.0 || b < 0.0 || c < 0.0 || d < 0.0) { value = 0.0; return false; }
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
    int e = int(gl_GlobalInvocationID.x);
    if (e >= count) return;
    int t = listed == 0 ? first + e : sub[first + e];
    int i = texels[t];
    ivec2 p = ivec2(i % size.x, i / size.x);
#if PASS == 0
    int label = labels[i];
    float d = dist[i];
    int row = int(floor(d + 0.5));
    float here = lum[i];
    if (label < 0 || here < 0.0 || row < 1 || row > band - 1) return;  // not listed, in fact
    vec2 g = vec2(derivative(p, ivec2(1, 0), label, d), derivative(p, ivec2(0, 1), label, d));  // (x, y)
    float norm = length(g);
    bool defined = norm > 0.0;
    prof[t * 8] = here;
    if (defined) g /= norm;
    for (int j = 1; j <= STABLE_ROWS; ++j) {
        float value = 0.0;
        defined = defined && bilinear(p, float(j) * g, label, value);
        prof[t * 8 + j] = value;
    }
    for (int j = NV; j < 8; ++j) prof[t * 8 + j] = 0.0;   // unused slots of the second vec4
    index[i] = t;
    state[i] = row | (defined ? DEFINED : 0) | (label << LABEL_SHIFT);
#elif PASS == 1
    int s = state[i];
    removed[t] = 0;
    if (s == 0) return;
    // the window: texels of row k with defined profiles, |q - p|_inf <= radius, i.e. those whose
    // state is exactly `want` (same tile, row, DEFINED), tested 4 texels a load; two passes (means,
    // then centred sums) keep float32 variances accurate. The hits of each window row are noted
    // (bit dx + radius), so both sums visit only them, row by row and left to right; the profiles
    // are summed as two vec4 (v_0 .. v_3, v_4 .. v_7): the same float operations per v_j.
    int want = s | DEFINED;
    int y0 = max(-radius, -p.y), y1 = min(radius, size.y - 1 - p.y);
    int x0 = max(-radius, -p.x), x1 = min(radius, size.x - 1 - p.x);
    uint hits[2 * MAX_RADIUS + 1];
    int n = 0;
    vec4 mean_a = vec4(0.0), mean_b = vec4(0.0);   // v_0 .. v_3, v_4 .. v_7
    for (int dy = y0; dy <= y1; ++dy) {
        uint bits = 0u;
        int jrow = i + dy * size.x;
        int lo = jrow + x0, hi = jrow + x1;
        for (int k = lo >> 2; k <= hi >> 2; ++k) {
            bvec4 eq = equal(state4[k], ivec4(want));
            for (int c = 0; c < 4; ++c) {
                int idx = 4 * k + c;
                if (eq[c] && idx >= lo && idx <= hi) bits |= 1u << uint(idx - jrow + radius);
            }
        }
        hits[dy + radius] = bits;
        n += bitCount(bits);
        while (bits != 0u) {
            int b = findLSB(bits);
            bits &= bits - 1u;
            int tq = index[jrow + b - radius] * 2;
            mean_a += prof4[tq];
            if (NV > 4) mean_b += prof4[tq + 1];
        }
    }
    if (n < min_pairs) {   // cannot be judged: not stable
        removed[t] = 1;
        sub[removed_at + atomicAdd(counters[2], 1)] = t;
        return;
    }
    mean_a /= float(n);
    mean_b /= float(n);
    vec4 var_a = vec4(0.0), var_b = vec4(0.0), cov_a = vec4(0.0), cov_b = vec4(0.0);   // cov_j: of v_j and v_j+1
    for (int dy = y0; dy <= y1; ++dy) {
        uint bits = hits[dy + radius];
        while (bits != 0u) {
            int b = findLSB(bits);
            bits &= bits - 1u;
            int tq = index[i + dy * size.x + b - radius] * 2;
            vec4 ea = prof4[tq] - mean_a, eb = NV > 4 ? prof4[tq + 1] - mean_b : vec4(0.0);
            var_a += ea * ea;
            var_b += eb * eb;
            cov_a += ea * vec4(ea.yzw, eb.x);
            cov_b += eb * vec4(eb.yzw, 0.0);
        }
    }
    float mean[8] = float[8](mean_a.x, mean_a.y, mean_a.z, mean_a.w, mean_b.x, mean_b.y, mean_b.z, mean_b.w);
    float var[8] = float[8](var_a.x, var_a.y, var_a.z, var_a.w, var_b.x, var_b.y, var_b.z, var_b.w);
    float cov[8] = float[8](cov_a.x, cov_a.y, cov_a.z, cov_a.w, cov_b.x, cov_b.y, cov_b.z, cov_b.w);
    bool stable = true;
    for (int j = 0; j < STABLE_ROWS; ++j) {
        float va = var[j] / float(n), vb = var[j + 1] / float(n), c = cov[j] / float(n);
        float r = c / sqrt((va + noise_var) * (vb + noise_var));
        bool flat_pair = va < flat_var && vb < flat_var;
        stable = stable && abs(mean[j] - mean[j + 1]) < max_step && (flat_pair || r >= min_ncc);
    }
    removed[t] = stable ? 2 : 1;
    if (!stable) sub[removed_at + atomicAdd(counters[2], 1)] = t;
#else
    // after PASS 1 of row k, from each texel it removed: every texel within radius + 1 (the
    // windows of its 8-neighbours) gets need >= 2 (k + 1) (mark 0), then its 8-neighbours of the
    // same tile in row k + 1 (examined: usable, that row) get need = 2 (k + 1) + 1 (mark 1, a
    // dispatch of its own: plain writes, each dispatch's writers all write the same value)
    // t is a texel PASS 1 removed (the list it appended)
    int label = labels[i];
    int next = row + 1;
    int reach = mark == 0 ? radius + 1 : 1;
    for (int dy = -reach; dy <= reach; ++dy) {
        for (int dx = -reach; dx <= reach; ++dx) {
            ivec2 q = p + ivec2(dx, dy);
            if (!in_canvas(q) || (mark == 1 && dx == 0 && dy == 0)) continue;
            int j = q.y * size.x + q.x;
            int tq = index[j];
            if (tq < next_rows.x || tq >= next_rows.y) continue;   // not an examined texel of row k + 1
            if (mark == 1 && labels[j] != label) continue;
            int value = 2 * next + mark;
            if (atomicMax(need[j], value) < value) sub[append_at + atomicAdd(counters[mark], 1)] = tq;
        }
    }
#endif
}
#endif
