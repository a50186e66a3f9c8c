// Metashape frame camera, the GLSL twin of fxtex/camera.py (keep them equal term by term;
// tests/test_camera_glsl.py feeds the same points through both).
// Positions are metres relative to the scene's local origin, so float32 only sees small numbers.
// Uniform names are cam_<field> of fxtex.camera.Calibration / ExteriorOrientation.

uniform vec3 cam_position;      // perspective centre C - local origin, metres
uniform mat3 cam_rotation_cv;   // world -> CV camera (FLIP * M)
uniform float cam_width;
uniform float cam_height;
uniform float cam_f;
uniform float cam_cx;
uniform float cam_cy;
uniform float cam_b1;
uniform float cam_b2;
uniform float cam_k1;
uniform float cam_k2;
uniform float cam_k3;
uniform float cam_k4;
uniform float cam_p1;
uniform float cam_p2;
uniform float cam_p3;
uniform float cam_p4;
uniform float cam_foldback_r2;  // squared undistorted radius where the radial polynomial folds back

// Local world point -> CV camera frame (x right, y down, z forward), metres.
vec3 camera_to_cv(vec3 p_local) {
    return cam_rotation_cv * (p_local - cam_position);
}

// Undistorted normalised (x, y) -> distorted normalised (x', y').
vec2 camera_distort(vec2 xy) {
    float x = xy.x, y = xy.y;
    float r2 = x * x + y * y;
    float rad = 1.0 + r2 * (cam_k1 + r2 * (cam_k2 + r2 * (cam_k3 + r2 * cam_k4)));
    float t = 1.0 + r2 * (cam_p3 + r2 * cam_p4);
    float xd = x * rad + (cam_p1 * (r2 + 2.0 * x * x) + 2.0 * cam_p2 * x * y) * t;
    float yd = y * rad + (cam_p2 * (r2 + 2.0 * y * y) + 2.0 * cam_p1 * x * y) * t;
    return vec2(xd, yd);
}

// Distorted normalised coordinates -> Metashape pixels ((0.5, 0.5) = centre of the top-left pixel).
vec2 camera_to_pixel(vec2 xyd) {
    float u = 0.5 * cam_width + cam_cx + xyd.x * (cam_f + cam_b1) + xyd.y * cam_b2;
    float v = 0.5 * cam_height + cam_cy + xyd.y * cam_f;
    return vec2(u, v);
}

// Local world point -> (u, v, Z_cv, ok): pixels, depth along the optical axis, and 1.0 where the
// point is projectable (in front of the camera and inside the fold-back radius), else 0.0.
vec4 camera_project(vec3 p_local) {
    vec3 xc = camera_to_cv(p_local);
    if (xc.z <= 0.0) return vec4(0.0, 0.0, xc.z, 0.0);
    vec2 xy = xc.xy / xc.z;
    float ok = dot(xy, xy) < cam_foldback_r2 ? 1.0 : 0.0;
    return vec4(camera_to_pixel(camera_distort(xy)), xc.z, ok);
}
