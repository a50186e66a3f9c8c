// sRGB <-> linear RGB (IEC 61966-2-1), componentwise on [0, 1]: included by blend_step.glsl (not a
// program of its own). Twin of fxtex/balance.py srgb_to_linear / linear_to_srgb.
vec3 srgb_to_linear(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

vec3 linear_to_srgb(vec3 l) {
    l = clamp(l, 0.0, 1.0);
    return mix(l * 12.92, 1.055 * pow(l, vec3(1.0 / 2.4)) - 0.055, greaterThan(l, vec3(0.0031308)));
}
