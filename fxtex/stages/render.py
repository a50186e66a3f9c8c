"""Depth + facade-ID pass: the z-buffer that replaces the paper's vector occlusion test (2.4).

All building triangles are rendered from a photo's camera (lens distortion per vertex, edges
tessellated on the GPU until a chord deviates < ``EDGE_TOLERANCE_PX`` from the curved image of the
edge) into two targets of the photo's size: the facade id + 1 (0 = nothing) and the distance from
the perspective centre in metres (0 = nothing rendered there; the id is valid only where the
distance is > 0). Array row r is image row r (pixel centre v = r + 0.5).

The triangles are drawn in batches of at most ``PATCHES_PER_DRAW`` patches (one multi-draw
call): Mesa's software vertex pipeline (llvmpipe, softpipe: gallium's draw module) numbers the
tessellated vertices of a split of a draw with 16-bit indices, so once one split's tessellated
output passes 65,536 vertices the indices wrap and triangles join vertices of unrelated patches,
drawing surfaces (ids and depths) anywhere in the frame, off-frame buildings' included. A triangle
patch at the maximum level 64 has 3,169 tessellated vertices, so 20 patches never pass the limit.

A render may be limited to a scissor box of the frame; then only the buildings whose image can
reach the box are drawn (``reachable_groups``: a conservative bound of each building's bounding
box through the rasterizer's own projection), so a photo's pass pays neither for pixels nor for
city outside the part it needs."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..camera import Camera
from ..gl.context import GLContext
from ..gl.uniforms import camera_uniforms, set_uniforms
from ..scene.building import Building
from ..scene.facades import Facade

#: Target deviation of a tessellated edge's chord from the true curved image, pixels. A chord of
#: sagitta s split in n leaves about s / n^2; the test measures the bound actually reached.
EDGE_TOLERANCE_PX = 0.1
#: Far limit of the depth buffer, metres from the perspective centre (24-bit depth: ~1 mm steps).
DEPTH_RANGE_M = 20000.0
#: The radial polynomial is held constant beyond this multiple of the frame corner's radius (or
#: 0.9 of the fold-back radius, if nearer): far-off-frame vertices then cannot fold back into view.
R_CLAMP_CORNER_FACTOR = 1.5
#: Triangles are split in world space (once per scene) until no edge is longer than this, so that
#: the GPU's per-edge tessellation limit (64 pieces) is never the binding constraint.
MAX_WORLD_EDGE_M = 16.0
#: Patches (triangles) per draw of the depth pass, so that no draw's tessellation can reach the
#: 65,536 vertices whose 16-bit indices wrap in Mesa's draw module (module docstring):
#: 20 x 3,169 (a triangle patch at tessellation level 64) = 63,380.
PATCHES_PER_DRAW = 20
#: near clipping distance of shaders/depth_id.glsl (NEAR_M), metres along the optical axis
NEAR_M = 0.1
#: pixels a building's bound is grown by before it is tested against the scissor box: float32 on
#: the GPU against float64 here, and a pixel is drawn when its centre is inside a triangle
CULL_MARGIN_PX = 2.0


@dataclass(frozen=True)
class FacadeMesh:
    """The scene's facade triangles as a triangle soup for the GPU.

    positions : (3 k, 3) float32, metres relative to the local origin.
    facade_ids : (3 k,) uint32 facade id of each vertex.
    groups : (g, 2) int64 [first vertex, vertex count] of each building's run of vertices, the
    unit the depth pass culls by; None: each run of one facade id is a group."""

    positions: np.ndarray
    facade_ids: np.ndarray
    groups: np.ndarray | None = None


def facade_mesh(buildings: list[Building], facades: list[Facade], origin: np.ndarray) -> FacadeMesh:
    """Triangle soup of every facade; ``origin`` (3,) float64 is subtracted in float64 first."""
    pos, ids, owner = [], [], []
    for fa in facades:
        b = buildings[fa.building]
        tri = split_long_edges(b.vertices[b.faces[fa.triangles]] - origin, MAX_WORLD_EDGE_M)
        pos.append(tri.reshape(-1, 3).astype(np.float32))
        ids.append(np.full(tri.shape[0] * 3, fa.id, np.uint32))
        owner.append(np.full(tri.shape[0] * 3, fa.building, np.int64))
    if not pos:
        return FacadeMesh(np.zeros((0, 3), np.float32), np.zeros(0, np.uint32), np.zeros((0, 2), np.int64))
    return FacadeMesh(np.concatenate(pos), np.concatenate(ids), _runs(np.concatenate(owner)))


def _runs(keys: np.ndarray) -> np.ndarray:
    """(g, 2) int64 [first, count] of the runs of equal values in ``keys`` (n,)."""
    if not len(keys):
        return np.zeros((0, 2), np.int64)
    first = np.flatnonzero(np.r_[True, keys[1:] != keys[:-1]])
    return np.stack([first, np.diff(np.r_[first, len(keys)])], axis=1).astype(np.int64)


def _merge_runs(runs: np.ndarray) -> np.ndarray:
    """(g, 2) [first, count] runs in order -> the same vertices with touching runs joined."""
    if len(runs) < 2:
        return runs
    new = np.r_[True, runs[1:, 0] != runs[:-1, 0] + runs[:-1, 1]]
    first = runs[new, 0]
    end = np.maximum.reduceat(runs[:, 0] + runs[:, 1], np.flatnonzero(new))
    return np.stack([first, end - first], axis=1)


def reachable_groups(lo: np.ndarray, hi: np.ndarray, camera: Camera, origin: np.ndarray,
                     box: tuple[int, int, int, int]) -> np.ndarray:
    """(g,) bool: the groups (axis-aligned boxes ``lo``..``hi`` (g, 3) float64, metres relative to
    ``origin``) whose depth pass fragments can fall inside ``box`` (x, y, w, h) pixels. False only
    where that is proven impossible:

    - every corner nearer than NEAR_M (or beyond the far plane): the clipper removes it all;
    - else, with every corner at z_cv > NEAR_M, the pinhole image of the box is the hull of its
      corners' images, inside the rectangle R (normalised x, y), and every rasterised point lies
      in the hull of its (tessellated) vertices' images (clipping keeps it there while w > 0):
      - R inside the clamp radius (shaders/depth_id.glsl's distortion branch): every point is
        displaced by at most delta(r_max of R) from its pinhole point, so the pixels drawn lie in
        the pixel-map bounds of R grown by delta;
      - R wholly outside the clamp radius (the frozen branch): every point maps linearly (the
        pinhole map scaled by the frozen radial factor), so the pixels lie in R's bounds under it;
      either bound, grown by CULL_MARGIN_PX, must meet the box.

    Kept: partly behind the camera (a corner at z_cv <= NEAR_M, another beyond), and R across
    the clamp radius (within 10 % of it, for float32)."""
    cal = camera.calibration
    rot = camera.exterior.rotation_cv
    c = camera.exterior.position - np.asarray(origin, np.float64)
    g = len(lo)
    sel = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 0, 1], [1, 0, 1], [0, 1, 1], [1, 1, 1]], bool)
    corners = np.where(sel[None], hi[:, None, :], lo[:, None, :])            # (g, 8, 3)
    xc = (corners - c) @ rot.T
    z = xc[..., 2]
    keep = np.ones(g, bool)
    # half / 1 % of slack against float32 on the GPU
    clipped = (z.max(axis=1) < 0.5 * NEAR_M) | (z.min(axis=1) > 1.01 * (NEAR_M + DEPTH_RANGE_M))
    keep[clipped] = False
    front = (z.min(axis=1) > NEAR_M) & ~clipped
    if not front.any():
        return keep
    xy = xc[front, :, :2] / z[front, :, None]
    x0, y0 = xy[..., 0].min(axis=1), xy[..., 1].min(axis=1)
    x1, y1 = xy[..., 0].max(axis=1), xy[..., 1].max(axis=1)
    r2_max = np.maximum(x0 * x0, x1 * x1) + np.maximum(y0 * y0, y1 * y1)
    # squared distance from the optical axis to R (0 where R holds it)
    r2_min = np.maximum(0.0, np.maximum(x0, -x1)) ** 2 + np.maximum(0.0, np.maximum(y0, -y1)) ** 2
    r2c = raster_r2_clamp(camera)
    delta = _displacement_bound(cal, np.minimum(r2_max, r2c))
    rad = 1.0 + r2c * (cal.k1 + r2c * (cal.k2 + r2c * (cal.k3 + r2c * cal.k4)))   # the frozen factor
    u0, v0 = 0.5 * cal.width + cal.cx, 0.5 * cal.height + cal.cy

    def pixel_bounds(xa, xb, ya, yb, scale):
        # the affine pixel map's extremes over a rectangle are at its corners
        us = [u0 + scale * (x * (cal.f + cal.b1) + y * cal.b2) for x in (xa, xb) for y in (ya, yb)]
        vs = [v0 + scale * cal.f * y for y in (ya, yb)]
        return np.min(us, axis=0), np.max(us, axis=0), np.min(vs, axis=0), np.max(vs, axis=0)

    inside = r2_max < 0.9 * r2c
    outside = (r2_min > 1.1 * r2c) & (rad > 0.0)
    ua, ub, va, vb = pixel_bounds(x0 - delta, x1 + delta, y0 - delta, y1 + delta, 1.0)
    fa, fb, fc, fd = pixel_bounds(x0, x1, y0, y1, max(rad, 0.0))
    ua, ub = np.where(outside, fa, ua), np.where(outside, fb, ub)
    va, vb = np.where(outside, fc, va), np.where(outside, fd, vb)
    bx, by, bw, bh = box
    m = CULL_MARGIN_PX
    meets = (ub + m >= bx) & (ua - m <= bx + bw) & (vb + m >= by) & (va - m <= by + bh)
    keep[front] = meets | ~np.isfinite(ua + ub + va + vb) | ~(inside | outside)
    return keep


def _displacement_bound(cal, r2: np.ndarray) -> np.ndarray:
    """(g,) upper bound, normalised units, of each axis of |distort(x, y) - (x, y)| over the disc of
    squared radius ``r2`` (g,): every term by its absolute value, which grows with the radius."""
    radial = np.sqrt(r2) * r2 * (abs(cal.k1) + r2 * (abs(cal.k2) + r2 * (abs(cal.k3) + r2 * abs(cal.k4))))
    # |p1 (r2 + 2x^2) + 2 p2 x y| <= (3|p1| + |p2|) r2, and likewise for y
    tangential = 3.0 * (abs(cal.p1) + abs(cal.p2)) * r2 * (1.0 + r2 * (abs(cal.p3) + r2 * abs(cal.p4)))
    return radial + tangential


def split_long_edges(tri: np.ndarray, max_edge: float) -> np.ndarray:
    """(k, 3, 3) float64 triangles -> triangles with every edge <= max_edge (midpoint 4-splits)."""
    done = []
    while len(tri):
        edge = np.linalg.norm(tri - np.roll(tri, -1, axis=1), axis=2).max(axis=1)
        long = edge > max_edge
        done.append(tri[~long])
        t = tri[long]
        a, b, c = t[:, 0], t[:, 1], t[:, 2]
        ab, bc, ca = (a + b) / 2, (b + c) / 2, (c + a) / 2
        tri = np.concatenate([np.stack(x, axis=1) for x in ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
    return np.concatenate(done) if done else tri


def draw_commands(runs: np.ndarray, per_draw: int = PATCHES_PER_DRAW) -> np.ndarray:
    """(d, 5) uint32 indirect draw commands [count, 1 instance, first, 0, 0] covering the vertex
    runs ``runs`` (r, 2) [first, count] in order, each at most ``per_draw`` patches of 3 vertices."""
    runs = np.asarray(runs, np.int64).reshape(-1, 2)
    runs = runs[runs[:, 1] > 0]
    step = 3 * per_draw
    pieces = -(-runs[:, 1] // step)                       # draws per run
    run = np.repeat(np.arange(len(runs)), pieces)
    k = np.arange(len(run)) - np.repeat(np.cumsum(pieces) - pieces, pieces)   # piece index in its run
    first = runs[run, 0] + k * step
    count = np.minimum(step, runs[run, 0] + runs[run, 1] - first)
    # 20-byte records: moderngl 5 passes the stride of glMultiDrawElementsIndirect also to
    # glMultiDrawArraysIndirect (whose 16-byte command is the first four fields)
    out = np.zeros((len(run), 5), np.uint32)
    out[:, 0], out[:, 1], out[:, 2] = count, 1, first
    return out


def raster_r2_clamp(camera: Camera) -> float:
    """Squared normalised radius up to which the rasterizer uses the full distortion model."""
    cal = camera.calibration
    r_corner = np.hypot(0.5 * cal.width + abs(cal.cx), 0.5 * cal.height + abs(cal.cy)) / cal.f
    # the distorted corner radius; the factor leaves room for barrel distortion's larger undistorted radius
    r2 = (R_CLAMP_CORNER_FACTOR * r_corner) ** 2
    return float(min(r2, 0.9 * cal.foldback_r2))


class DepthIdRenderer:
    """Owns the GPU copy of the facade mesh and the photo-sized targets; ``release()`` frees them.

    Targets are reallocated only when the photo size changes, so a run over one sensor's photos
    reuses them."""

    def __init__(self, gl: GLContext, mesh: FacadeMesh):
        self.gl = gl
        ctx = gl.ctx
        self.program = gl.program("depth_id")
        self.n_vertices = len(mesh.positions)
        self._vbo_pos = ctx.buffer(np.ascontiguousarray(mesh.positions).tobytes() or b"\0" * 12)
        self._vbo_id = ctx.buffer(np.ascontiguousarray(mesh.facade_ids).tobytes() or b"\0" * 4)
        self.vao = ctx.vertex_array(self.program, [(self._vbo_pos, "3f", "in_position"), (self._vbo_id, "u", "in_facade")])
        self._commands = None           # the indirect draw buffer, grown as needed (_draw)
        groups = mesh.groups if mesh.groups is not None else _runs(mesh.facade_ids)
        self.groups = np.asarray(groups, np.int64).reshape(-1, 2)
        pos = mesh.positions.astype(np.float64)
        # each group's bounding box of the float32 positions the GPU draws
        starts = self.groups[:, 0]
        self.group_lo = np.minimum.reduceat(pos, starts, axis=0) if len(starts) else np.zeros((0, 3))
        self.group_hi = np.maximum.reduceat(pos, starts, axis=0) if len(starts) else np.zeros((0, 3))
        #: vertices drawn by the last render() (after culling), for benchmarks and tests
        self.last_drawn = 0
        self.size: tuple[int, int] | None = None
        self.id_texture = self.distance_texture = self.depth = self.fbo = None

    def _targets(self, size: tuple[int, int]) -> None:
        if self.size == size:
            return
        self._release_targets()
        ctx = self.gl.ctx
        self.id_texture = ctx.texture(size, 1, dtype="u4")
        self.distance_texture = ctx.texture(size, 1, dtype="f4")
        for t in (self.id_texture, self.distance_texture):
            t.filter = (self.gl.mgl.NEAREST, self.gl.mgl.NEAREST)
        self.depth = ctx.depth_renderbuffer(size)
        self.fbo = ctx.framebuffer([self.id_texture, self.distance_texture], self.depth)
        self.size = size

    def render(self, camera: Camera, origin: np.ndarray, box: tuple[int, int, int, int] | None = None,
               cull: bool = True) -> None:
        """Render the facades from ``camera`` into ``id_texture`` / ``distance_texture`` (kept on the
        GPU), rasterising only inside ``box`` (x, y, w, h) pixels (a scissor; None: the whole frame).
        Inside it the pixels are those of the whole frame's render of every facade: with ``cull``
        only the groups ``reachable_groups`` keeps are drawn, in mesh order (a dropped one covers no
        pixel of the box, so no depth test's outcome changes). Outside it the buffers hold stale values."""
        cal = camera.calibration
        self._targets((cal.width, cal.height))
        ctx = self.gl.ctx
        mgl = self.gl.mgl
        set_uniforms(self.program, camera_uniforms(camera, origin))
        set_uniforms(self.program, {
            "cam_r2_clamp": raster_r2_clamp(camera),
            "depth_range_m": DEPTH_RANGE_M,
            "edge_tolerance_px": EDGE_TOLERANCE_PX,
        })
        keep = np.ones(len(self.groups), bool)
        if cull and len(keep):
            keep = reachable_groups(self.group_lo, self.group_hi, camera, origin, box or (0, 0, cal.width, cal.height))
        runs = _merge_runs(self.groups[keep])
        self.last_drawn = int(runs[:, 1].sum())
        self.fbo.scissor = box          # texel (x, y) of the buffers = image pixel (x, y)
        try:
            self.fbo.use()
            self.fbo.viewport = (0, 0, cal.width, cal.height)
            # Clears the float distance target to 0 = "nothing here"; the integer id target is not
            # cleared (glClear on integer targets is undefined) and is only read where distance > 0.
            self.fbo.clear(depth=1.0)
            ctx.enable(mgl.DEPTH_TEST)
            ctx.disable(mgl.CULL_FACE)
            ctx.patch_vertices = 3
            self._draw(runs)            # in mesh order
        finally:
            ctx.disable(mgl.DEPTH_TEST)
            self.fbo.scissor = None

    def _draw(self, runs: np.ndarray) -> None:
        """Draw the vertex runs ``runs`` (r, 2) [first, count] (counts multiples of 3) as patches,
        cut into draws of at most PATCHES_PER_DRAW patches, all in one multi-draw-indirect call."""
        commands = draw_commands(runs)
        if not len(commands):
            return
        data = commands.tobytes()
        if self._commands is None or self._commands.size < len(data):
            if self._commands is not None:
                self._commands.release()
            self._commands = self.gl.ctx.buffer(reserve=max(len(data), 4096))
        self._commands.write(data)
        self.vao.render_indirect(self._commands, self.gl.mgl.PATCHES, count=len(commands))

    def read(self) -> tuple[np.ndarray, np.ndarray]:
        """(ids (h, w) uint32 facade id + 1, distance (h, w) float32 metres; both 0 where nothing)."""
        w, h = self.size
        ids = np.frombuffer(self.id_texture.read(), np.uint32).reshape(h, w)
        dist = np.frombuffer(self.distance_texture.read(), np.float32).reshape(h, w)
        return np.where(dist > 0, ids, 0).astype(np.uint32), dist.copy()

    def _release_targets(self) -> None:
        self.gl.home()
        for obj in (self.fbo, self.depth, self.id_texture, self.distance_texture):
            if obj is not None:
                obj.release()
        self.fbo = self.depth = self.id_texture = self.distance_texture = None
        self.size = None

    def release(self) -> None:
        self._release_targets()
        for obj in (self.vao, self._vbo_pos, self._vbo_id, self._commands):
            if obj is not None:
                obj.release()
        self._commands = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.release()
