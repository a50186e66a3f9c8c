// Linear sRGB -> CIELAB (D65 white) pieces, included by consensus_median.glsl (not a program of its
// own; it decodes the 8-bit values by a table first). Twin of fxtex/consensus.py srgb_to_lab: the
// sRGB -> XYZ matrix of IEC 61966-2-1 / Lindbloom, CIE 1976 L*a*b* with the linear segment below (6/29)^3.
const vec3 LAB_WHITE_D65 = vec3(0.95047, 1.0, 1.08883);
const mat3 SRGB_TO_XYZ = mat3(       // columns: the XYZ of linear R, G, B
    0.4124564, 0.2126729, 0.0193339,
    0.3575761, 0.7151522, 0.1191920,
    0.1804375, 0.0721750, 0.9503041);

vec3 lab_f(vec3 t) {
    const float d = 6.0 / 29.0;
    return mix(t / (3.0 * d * d) + 4.0 / 29.0, pow(max(t, vec3(0.0)), vec3(1.0 / 3.0)), greaterThan(t, vec3(d * d * d)));
}
