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

// The surfaces seen at the photo pixels of the 2x2 block q0 .. q0 + (1, 1) do not hide the texel
// (distance dist from the camera), in textureGather's order: (0, 1), (1, 1), (1, 0), (0, 0). Per
// pixel: nothing rendered there (distance 0), the texel's own facade, or not nearer than dist -
// bias. One gather per buffer, not a texelFetch per pixel and buffer (a fifth of the pass's time
// on llvmpipe); the samplers clamp to the edge (Resampler.resample) as the per-pixel test clamped
// to the frame (the buffers are the frame's size), so the values read are the same.
bvec4 unoccluded4(ivec2 q0, float dist, float bias) {
#ifdef PER_PIXEL_OCCLUSION
    // the reference (tests/test_resample_gather.py): one texelFetch per pixel and buffer
    bvec4 free;
    ivec2 qs[4] = ivec2[4](q0 + ivec2(0, 1), q0 + ivec2(1, 1), q0 + ivec2(1, 0), q0);
    for (int i = 0; i < 4; i++) {
        ivec2 q = clamp(qs[i], ivec2(0), ivec2(cam_width, cam_height) - 1);
        float seen = texelFetch(distance_buffer, q, 0).r;   // 0: nothing rendered at this pixel
        free[i] = seen == 0.0 || texelFetch(id_buffer, q, 0).r == vs_facade + 1u || dist <= seen + bias;
    }
    return free;
#endif
    vec2 corner = vec2(q0 + 1) / vec2(textureSize(distance_buffer, 0));  // between the 4 texel centres
    vec4 seen = textureGather(distance_buffer, corner, 0);
    uvec4 id = textureGather(id_buffer, corner, 0);
    uint own = vs_facade + 1u;
    return bvec4(seen.x == 0.0 || id.x == own || dist <= seen.x + bias,
                 seen.y == 0.0 || id.y == own || dist <= seen.y + bias,
                 seen.z == 0.0 || id.z == own || dist <= seen.z + bias,
                 seen.w == 0.0 || id.w == own || dist <= seen.w + bias);
}

void main() {
    vec4 p = camera_project(vs_world);
    // a point past the fold-back radius (p.w = 0) is outside; its garbage pixel (huge distorted
    // radii) made llvmpipe's 16x anisotropic filter never finish a draw: (0, 0), as behind the camera
    vec2 st = p.w == 0.0 ? vec2(0.0) : p.xy / photo_extent;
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
    // The texel's own pixel q and the 2x2 block q0 .. q0 + (1, 1) that the bilinear footprint
    // reads: q is one of the block's (floor(x) - floor(x - 0.5) is 0 or 1: x - 0.5 is exact in
    // float32 for 0.5 <= x < 2^23, and floors to -1 for 0 <= x < 0.5)
    ivec2 q = ivec2(floor(p.xy));
    ivec2 q0 = ivec2(floor(p.xy - 0.5));
    bvec4 free = unoccluded4(q0, dist, bias);
    ivec2 d = q - q0;
    if (!(d.y == 0 ? (d.x == 0 ? free.w : free.z) : (d.x == 0 ? free.x : free.y))) {
        out_color = vec4(filtered, STATUS_OCCLUDED / 255.0);
        return;
    }
    // Near an occluder's edge the bilinear footprint reaches into the occluder: sample the
    // texel's own pixel only.
    vec3 rgb = all(free) ? filtered : texelFetch(photo, q >> photo_shift, 0).rgb;
    out_color = vec4(rgb, 1.0);
}
#endif
