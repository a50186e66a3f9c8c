// Synthetic photographer (fxtex/synth.py): one textured pinhole view of the synthetic city.
// There is deliberately no lens model here and no include of the project's camera code: the
// matrix comes from synth.py (numpy, from R_cv, C and a pinhole K), and OpenCV adds the distortion.
#ifdef VERTEX_SHADER
uniform mat4 synth_mvp;      // clip <- local metres (world - origin): projection @ view
in vec3 in_pos;              // local metres
in vec2 in_uv;               // texture coordinates, t = 0 at the first row of the uploaded image
out vec2 v_uv;
void main() {
    v_uv = in_uv;
    gl_Position = synth_mvp * vec4(in_pos, 1.0);
}
#endif

#ifdef FRAGMENT_SHADER
uniform sampler2D synth_texture;   // mipmapped, anisotropic; unlit: the photo shows the albedo
in vec2 v_uv;
out vec4 frag_colour;
void main() {
    frag_colour = vec4(texture(synth_texture, v_uv).rgb, 1.0);
}
#endif
