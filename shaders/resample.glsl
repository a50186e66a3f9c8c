// Resample pass, in texture space: one fragment per texel of every visible facade chart on an
// atlas page. Texel centre -> local world point -> distorted pixel (shared camera model) -> photo.
// Output RGBA8: rgb = photo colour; alpha = 255 usable, else a reason code (resample.py: STATUS_*).
// Page row r is framebuffer row r, so read-backs need no flip.

#include "include/camera.glsl"

#ifdef VERTEX_SHADER
uniform vec2 page_size;          // texels
in vec2 in_page;                 // texel coordinates on the page (x right, y down)
in vec3 in_world;                // local metres
in vec3 in_normal;               // outward unit normal
in uint in_facade;
out vec3 vs_world;
flat out vec3 vs_normal;
flat out uint vs_facade;
void main() {
    vs_world = in_world;
    vs_normal = in_normal;
    vs_facade = in_facade;
    gl_Position = vec4(in_page / page_size * 2.0 - 1.0, 0.0, 1.0);
}
#endif

#ifdef FRAGMENT_SHADER
uniform sampler2D photo;            // mipmapped, anisotropic; row 0 = top image row
uniform vec2 photo_extent;          // frame pixels the photo texture spans: (width, height), or 2^shift x its size
uniform int photo_shift;            // the texture is the frame decoded at 1 / 2^photo_shift (resample.py upload_photo)
uniform usampler2D id_buffer;       // facade id + 1 per photo pixel (depth_id pass; valid where distance > 0)
uniform sampler2D distance_buffer;  // metres from the perspective centre, 0 = nothing rendered
uniform float max_incidence_deg;
uniform float depth_bias_m;         // constant part of the visibility bias
uniform float depth_bias_px;        // per-pixel-footprint part, scaled by tan(incidence)
in vec3 vs_world;
flat in vec3 vs_normal;
flat in uint vs_facade;
layout(location = 0) out vec4 out_color;

const float STATUS_OCCLUDED = 1.0;
const float STATUS_OUTSIDE = 2.0;
const float STATUS_GRAZING = 3.0;
const float BIAS_MAX_INCIDENCE_DEG = 85.0;  // tan() of the bias is capped here (it grows without bound at 90)

// The surface seen at photo pixel q does not hide the texel (distance dist from the camera).
bool unoccluded(ivec2 q, float dist, float bias) {
    q = clamp(q, ivec2(0), ivec2(cam_width, cam_height) - 1);
    float seen = texelFetch(distance_buffer, q, 0).r;   // 0: nothing rendered at this pixel
    if (seen == 0.0 || texelFetch(id_buffer, q, 0).r == vs_facade + 1u) return true;
    return dist <= seen + bias;
}

void main() {
    vec4 p = camera_project(vs_world);
    vec2 st = p.xy / photo_extent;
    // Derivatives in uniform control flow: the texel's footprint in the photo drives mip level
    // and anisotropy (a photo pixel covering several texels, or a texel covering several pixels).
    vec2 dx = dFdx(st), dy = dFdy(st);
    vec3 filtered = textureGrad(photo, st, dx, dy).rgb;

    vec3 to_cam = cam_position - vs_world;
    float dist = length(to_cam);
    float cos_inc = dot(vs_normal, to_cam) / dist;
    float inc = degrees(acos(clamp(cos_inc, -1.0, 1.0)));

    if (p.w == 0.0 || p.x < 0.0 || p.y < 0.0 || p.x > cam_width || p.y > cam_height) {
        out_color = vec4(0.0, 0.0, 0.0, STATUS_OUTSIDE / 255.0);
        return;
    }
    if (inc >= max_incidence_deg) {
        out_color = vec4(filtered, STATUS_GRAZING / 255.0);
        return;
    }
    // The depth along a pixel's footprint varies by about footprint * tan(incidence): grazing
    // views need the larger bias (capped at 85 degrees).
    float footprint = dist / cam_f;
    float bias = depth_bias_m + depth_bias_px * footprint * tan(radians(min(inc, BIAS_MAX_INCIDENCE_DEG)));
    ivec2 q = ivec2(floor(p.xy));
    if (!unoccluded(q, dist, bias)) {
        out_color = vec4(filtered, STATUS_OCCLUDED / 255.0);
        return;
    }
    // Near an occluder's edge the bilinear footprint reaches into the occluder: sample the
    // texel's own pixel only.
    ivec2 q0 = ivec2(floor(p.xy - 0.5));
    bool clean = unoccluded(q0, dist, bias) && unoccluded(q0 + ivec2(1, 0), dist, bias)
              && unoccluded(q0 + ivec2(0, 1), dist, bias) && unoccluded(q0 + ivec2(1, 1), dist, bias);
    vec3 rgb = clean ? filtered : texelFetch(photo, q >> photo_shift, 0).rgb;
    out_color = vec4(rgb, 1.0);
}
#endif
