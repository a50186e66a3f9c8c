// Ranking probe (issue 14.2): the resample pass's per-texel usability test (resample.glsl: inside
// the frame, incidence below max_incidence_deg, not occluded at the texel's own pixel) at a few
// strided texel centres of each facade, before any photo is resampled or even decoded. No colour
// is read. Keep the test equal to resample.glsl's main() line by line.
#ifdef COMPUTE_SHADER
layout(local_size_x = 64) in;
#include "include/camera.glsl"
layout(std430, binding = 0) readonly buffer Points { vec4 points[]; };    // xyz local metres, w = depth-pass id (bits)
layout(std430, binding = 1) readonly buffer Normals { vec4 normals[]; };  // xyz outward unit normal
layout(std430, binding = 2) writeonly buffer Status { uint status[]; };   // STATUS_* code, 255 usable
uniform usampler2D id_buffer;       // facade id + 1 per photo pixel (depth_id pass; valid where distance > 0)
uniform sampler2D distance_buffer;  // metres from the perspective centre, 0 = nothing rendered
uniform float max_incidence_deg;
uniform float depth_bias_m;
uniform float depth_bias_px;
uniform uint n_points;

const float BIAS_MAX_INCIDENCE_DEG = 85.0;

bool unoccluded(ivec2 q, float dist, float bias, uint facade) {
    q = clamp(q, ivec2(0), ivec2(cam_width, cam_height) - 1);
    float seen = texelFetch(distance_buffer, q, 0).r;
    if (seen == 0.0 || texelFetch(id_buffer, q, 0).r == facade + 1u) return true;
    return dist <= seen + bias;
}

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= n_points) return;
    vec3 world = points[i].xyz;
    uint facade = floatBitsToUint(points[i].w);
    vec3 normal = normals[i].xyz;
    vec4 p = camera_project(world);
    vec3 to_cam = cam_position - world;
    float dist = length(to_cam);
    float cos_inc = dot(normal, to_cam) / dist;
    float inc = degrees(acos(clamp(cos_inc, -1.0, 1.0)));
    if (p.w == 0.0 || p.x < 0.0 || p.y < 0.0 || p.x > cam_width || p.y > cam_height) {
        status[i] = 2u;     // STATUS_OUTSIDE
        return;
    }
    if (inc >= max_incidence_deg) {
        status[i] = 3u;     // STATUS_GRAZING
        return;
    }
    float footprint = dist / cam_f;
    float bias = depth_bias_m + depth_bias_px * footprint * tan(radians(min(inc, BIAS_MAX_INCIDENCE_DEG)));
    status[i] = unoccluded(ivec2(floor(p.xy)), dist, bias, facade) ? 255u : 1u;   // usable : STATUS_OCCLUDED
}
#endif
