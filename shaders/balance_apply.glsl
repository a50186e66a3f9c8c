// Colour balancing (fxtex/balance.py apply_gains): one photo's colour transfer applied to a run of
// RGBA8 texels packed one per uint (r in the low byte). The transfer, a per-channel gain in linear
// RGB, maps each 8-bit level to one 8-bit level, so it arrives as three 256-entry tables built from
// the exact formula floor(255 srgb(gain linear(c / 255)) + 0.5) (balance.transfer_tables).
// Alpha (the STATUS_* code) is copied unchanged.
#ifdef COMPUTE_SHADER
layout(local_size_x = 256) in;

layout(std430, binding = 0) readonly buffer Src { uint src[]; };
layout(std430, binding = 1) writeonly buffer Dst { uint dst[]; };
layout(std430, binding = 2) readonly buffer Lut { uint lut[]; };  // r, g, b tables of 256 levels
uniform uint count;   // texels in this run

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    uint p = src[i];
    uvec3 c = uvec3(p, p >> 8u, p >> 16u) & 0xFFu;
    dst[i] = (p & 0xFF000000u) | lut[c.r] | (lut[256u + c.g] << 8u) | (lut[512u + c.b] << 16u);
}
#endif
