// Projects a buffer of local points through the shared camera model (test and diagnostics pass).
#ifdef COMPUTE_SHADER
layout(local_size_x = 64) in;
#include "include/camera.glsl"
layout(std430, binding = 0) readonly buffer Points { vec4 points[]; };   // xyz local metres
layout(std430, binding = 1) writeonly buffer Pixels { vec4 pixels[]; };  // u, v, Z_cv, ok
uniform uint n_points;
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= n_points) return;
    pixels[i] = camera_project(points[i].xyz);
}
#endif
