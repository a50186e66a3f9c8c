// Measuring variant of depth_id.glsl: instead of rasterizing, a geometry stage compares every
// tessellated edge with the true curved image of that edge (the exact camera model at 8 points
// along it) and keeps the largest deviation, in pixels; it also counts the tessellated triangles.
// Used by tests/test_render.py.
// stages: VERTEX_SHADER TESS_CONTROL_SHADER TESS_EVALUATION_SHADER GEOMETRY_SHADER
#include "depth_id.glsl"

#ifdef GEOMETRY_SHADER
layout(triangles) in;
layout(points, max_vertices = 1) out;
in vec3 te_position[];
flat in uint te_facade[];
layout(std430, binding = 0) buffer Deviation { uint max_deviation_bits; uint n_triangles; uint n_tessellated; };

float chord_deviation(vec3 a, vec3 b, vec2 pa, vec2 pb) {
    float worst = 0.0;
    for (int i = 1; i < 8; ++i) {
        float t = float(i) / 8.0;
        vec4 p = camera_project(mix(a, b, t));
        if (p.w == 0.0) return 0.0;
        worst = max(worst, length(p.xy - mix(pa, pb, t)));
    }
    return worst;
}

void main() {
    atomicAdd(n_tessellated, 1u);       // every triangle out of the tessellator, on the frame or not
    vec2 px[3];
    for (int i = 0; i < 3; ++i) {
        vec4 c = gl_in[i].gl_Position;
        px[i] = (c.xy / c.w + 1.0) * 0.5 * vec2(cam_width, cam_height);
        vec4 p = camera_project(te_position[i]);
        // only edges whose ends are on the frame count (off-frame the rasterizer's extension applies)
        if (p.w == 0.0 || p.x < 0.0 || p.y < 0.0 || p.x > cam_width || p.y > cam_height) return;
    }
    float d = max(chord_deviation(te_position[0], te_position[1], px[0], px[1]),
              max(chord_deviation(te_position[1], te_position[2], px[1], px[2]),
                  chord_deviation(te_position[2], te_position[0], px[2], px[0])));
    atomicMax(max_deviation_bits, floatBitsToUint(d));   // positive floats order like their bits
    atomicAdd(n_triangles, 1u);
}
#endif
