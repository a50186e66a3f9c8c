// Depth + facade-ID pass: every building triangle rendered from a calibrated camera, lens
// distortion applied per vertex. Tessellation subdivides each edge until the chord between two
// projected vertices deviates from the true (curved) image of the edge by < EDGE_TOLERANCE_PX.
// Targets: 0 = facade id + 1 (R32UI, 0 = nothing), 1 = distance from the perspective centre (R32F, metres).
// Rows: framebuffer row r holds image row r (v = r + 0.5), so read-back arrays need no flip.

#include "include/camera.glsl"

uniform float cam_r2_clamp;     // beyond this squared radius the radial factor is held constant (monotone, off-frame)
uniform float depth_range_m;    // gl_FragDepth = distance / depth_range_m
uniform float edge_tolerance_px;
const float MAX_TESS_LEVEL = 64.0;  // GL guarantees at least 64
const float MAX_PIECE_PX = 48.0;    // longest tessellated piece of an edge on the image, pixels
const float NEAR_M = 0.1;       // near clipping distance along the optical axis, metres

// Projection used for rasterizing, as clip coordinates with w = Z_cv (perspective-correct
// interpolation and clipping). Inside cam_r2_clamp it is the camera model; outside (off the frame,
// or behind the camera) the radial factor is held at its value at the clamp and the tangential
// terms dropped: linear in (X_cv, Z_cv), monotone, so far-off vertices cannot fold back into view.
vec4 raster_clip(vec3 p_local) {
    vec3 xc = camera_to_cv(p_local);
    float z = xc.z;
    vec2 u0v0 = vec2(0.5 * cam_width + cam_cx, 0.5 * cam_height + cam_cy);
    vec2 a = 2.0 * u0v0 / vec2(cam_width, cam_height) - 1.0;
    vec2 clip;
    vec2 xy = xc.xy / z;
    if (z > 0.0 && dot(xy, xy) < cam_r2_clamp) {
        vec2 px = camera_to_pixel(camera_distort(xy));
        clip = (2.0 * px / vec2(cam_width, cam_height) - 1.0) * z;
    } else {
        float rc = cam_r2_clamp;
        float rad = 1.0 + rc * (cam_k1 + rc * (cam_k2 + rc * (cam_k3 + rc * cam_k4)));
        clip = a * z + 2.0 * rad * vec2(((cam_f + cam_b1) * xc.x + cam_b2 * xc.y) / cam_width, cam_f * xc.y / cam_height);
    }
    float zc = (2.0 * (z - NEAR_M) / depth_range_m - 1.0) * z;   // near/far clipping only (depth: gl_FragDepth)
    return vec4(clip, zc, z);
}

vec2 raster_px(vec3 p_local) {
    vec4 c = raster_clip(p_local);
    return (c.xy / c.w + 1.0) * 0.5 * vec2(cam_width, cam_height);
}

#ifdef VERTEX_SHADER
in vec3 in_position;     // local metres
in uint in_facade;       // facade id
out vec3 vs_position;
flat out uint vs_facade;
void main() { vs_position = in_position; vs_facade = in_facade; }
#endif

#ifdef TESS_CONTROL_SHADER
layout(vertices = 3) out;
in vec3 vs_position[];
flat in uint vs_facade[];
out vec3 tc_position[];
flat out uint tc_facade[];

float edge_level(vec3 a, vec3 b) {
    if (camera_to_cv(a).z <= 0.0 || camera_to_cv(b).z <= 0.0) return MAX_TESS_LEVEL;  // crosses the camera plane
    vec2 pa = raster_px(a), pb = raster_px(b);
    // The sagitta (chord-to-curve distance) of a piece shrinks with the square of its length:
    // n pieces leave about dev / n^2. Curvature varies along long edges, so dev is the worst of
    // three samples, and pieces are also kept below MAX_PIECE_PX on the image.
    float dev = 0.0;
    for (int i = 1; i < 4; ++i) {
        float t = float(i) / 4.0;
        dev = max(dev, length(raster_px(mix(a, b, t)) - mix(pa, pb, t)));
    }
    float n = max(sqrt(dev / edge_tolerance_px), length(pb - pa) / MAX_PIECE_PX);
    return clamp(ceil(n), 1.0, MAX_TESS_LEVEL);
}

// True when the whole triangle lies in the frozen (linear) branch of raster_clip and its image
// (then the triangle of its vertices' images) is beyond one edge of the frame by > 1 px: it draws
// no pixel however it is tessellated, so one piece an edge is enough. Its pinhole image lies in
// the hull of its vertices' normalised images; all three beyond the same side of the square of
// half-width sqrt(cam_r2_clamp) keep that hull outside the clamp disc.
bool off_frame_linear(vec3 p0, vec3 p1, vec3 p2) {
    vec3 c0 = camera_to_cv(p0), c1 = camera_to_cv(p1), c2 = camera_to_cv(p2);
    if (c0.z <= NEAR_M || c1.z <= NEAR_M || c2.z <= NEAR_M) return false;
    vec2 n0 = c0.xy / c0.z, n1 = c1.xy / c1.z, n2 = c2.xy / c2.z;
    float r = sqrt(cam_r2_clamp);
    bvec4 out_disc = bvec4(min(n0.x, min(n1.x, n2.x)) > r, max(n0.x, max(n1.x, n2.x)) < -r,
                           min(n0.y, min(n1.y, n2.y)) > r, max(n0.y, max(n1.y, n2.y)) < -r);
    if (!any(out_disc)) return false;
    vec2 q0 = raster_px(p0), q1 = raster_px(p1), q2 = raster_px(p2);
    vec2 lo = min(q0, min(q1, q2)), hi = max(q0, max(q1, q2));
    return hi.x < -1.0 || hi.y < -1.0 || lo.x > cam_width + 1.0 || lo.y > cam_height + 1.0;
}

void main() {
    tc_position[gl_InvocationID] = vs_position[gl_InvocationID];
    tc_facade[gl_InvocationID] = vs_facade[gl_InvocationID];
    if (gl_InvocationID == 0) {
        vec3 p0 = vs_position[0], p1 = vs_position[1], p2 = vs_position[2];
        // outer level i is the edge opposite vertex i
        float e0 = 1.0, e1 = 1.0, e2 = 1.0;
        if (!off_frame_linear(p0, p1, p2)) {
            e0 = edge_level(p1, p2); e1 = edge_level(p2, p0); e2 = edge_level(p0, p1);
        }
        gl_TessLevelOuter[0] = e0;
        gl_TessLevelOuter[1] = e1;
        gl_TessLevelOuter[2] = e2;
        gl_TessLevelInner[0] = max(e0, max(e1, e2));
    }
}
#endif

#ifdef TESS_EVALUATION_SHADER
layout(triangles, equal_spacing, ccw) in;
in vec3 tc_position[];
flat in uint tc_facade[];
out vec3 te_position;
flat out uint te_facade;
void main() {
    vec3 p = gl_TessCoord.x * tc_position[0] + gl_TessCoord.y * tc_position[1] + gl_TessCoord.z * tc_position[2];
    te_position = p;
    te_facade = tc_facade[0];
    gl_Position = raster_clip(p);
}
#endif

#ifdef FRAGMENT_SHADER
in vec3 te_position;
flat in uint te_facade;
layout(location = 0) out uint out_facade;
layout(location = 1) out float out_distance;
void main() {
    float d = length(te_position - cam_position);
    out_facade = te_facade + 1u;
    out_distance = d;
    gl_FragDepth = clamp(d / depth_range_m, 0.0, 1.0);
}
#endif
