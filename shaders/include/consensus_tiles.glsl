// The texel an invocation of the consensus passes works on (consensus_median.glsl, consensus_reject.glsl):
// work group = one 8 x 8 tile, tiles[tile] = (piece, x0, y0, -); pa = pieces[2 piece],
// pb = pieces[2 piece + 1] (layouts in consensus_median.glsl); q = the texel within its piece.
// False for invocations past the tile list or outside their piece (they do nothing).
// Expects n_tiles, tiles[] and pieces[] declared by the including pass.
bool consensus_texel(out ivec4 pa, out ivec4 pb, out ivec2 q) {
    int tile = int(gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x);
    if (tile >= n_tiles) return false;
    ivec4 tl = tiles[tile];
    pa = pieces[2 * tl.x];
    pb = pieces[2 * tl.x + 1];
    q = tl.yz + ivec2(gl_LocalInvocationID.xy);
    return q.x < pa.z && q.y < pa.w;
}
