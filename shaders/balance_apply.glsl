// Colour balancing (fxtex/balance.py apply_gains): each photo's colour transfer applied to runs of
// RGBA8 texels packed one per uint (r in the low byte), in place. The transfer, a per-channel gain
// in linear RGB, maps each 8-bit level to one 8-bit level, so it arrives as three 256-entry tables
// per photo built from the exact formula floor(255 srgb(gain linear(c / 255)) + 0.5)
// (balance.transfer_tables). Every run starts on a work group (256 texels, 4 per invocation:
// fewer, wider loads); photo[] names each group's photo. Alpha (the STATUS_* code) is copied
// unchanged.
#ifdef COMPUTE_SHADER
layout(local_size_x = 64) in;

layout(std430, binding = 0) buffer Texels { uvec4 texel[]; };
layout(std430, binding = 2) readonly buffer Lut { uint lut[]; };  // per photo: r, g, b tables of 256 levels
layout(std430, binding = 3) readonly buffer Photo { uint photo[]; };  // per work group
uniform uint count;   // texels in this dispatch (whole work groups)

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (4u * i >= count) return;
    uint t = 768u * photo[gl_WorkGroupID.x];
    uvec4 p = texel[i];
    uvec4 r = p & 0xFFu, g = (p >> 8u) & 0xFFu, b = (p >> 16u) & 0xFFu;
    uvec4 o = p & 0xFF000000u;
    for (int k = 0; k < 4; k++)
        o[k] |= lut[t + r[k]] | (lut[t + 256u + g[k]] << 8u) | (lut[t + 512u + b[k]] << 16u);
    texel[i] = o;
}
#endif
