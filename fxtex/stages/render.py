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
patch at the maximum level 64 has 3,169 tessellated vertices, so 20 patches never pass the limit."""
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


@dataclass(frozen=True)
class FacadeMesh:
    """The scene's facade triangles as a triangle soup for the GPU.

    positions : (3 k, 3) float32, metres relative to the local origin.
    facade_ids : (3 k,) uint32 facade id of each vertex."""

    positions: np.ndarray
    facade_ids: np.ndarray


def facade_mesh(buildings: list[Building], facades: list[Facade], origin: np.ndarray) -> FacadeMesh:
    """Triangle soup of every facade; ``origin`` (3,) float64 is subtracted in float64 first."""
    pos, ids = [], []
    for fa in facades:
        b = buildings[fa.building]
        tri = split_long_edges(b.vertices[b.faces[fa.triangles]] - origin, MAX_WORLD_EDGE_M)
        pos.append(tri.reshape(-1, 3).astype(np.float32))
        ids.append(np.full(tri.shape[0] * 3, fa.id, np.uint32))
    if not pos:
        return FacadeMesh(np.zeros((0, 3), np.float32), np.zeros(0, np.uint32))
    return FacadeMesh(np.concatenate(pos), np.concatenate(ids))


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

    def render(self, camera: Camera, origin: np.ndarray) -> None:
        """Render every facade from ``camera`` into ``id_texture`` / ``distance_texture`` (kept on the GPU)."""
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
        self.fbo.use()
        self.fbo.viewport = (0, 0, cal.width, cal.height)
        # Clears the float distance target to 0 = "nothing here"; the integer id target is not
        # cleared (glClear on integer targets is undefined) and is only read where distance > 0.
        self.fbo.clear(depth=1.0)
        ctx.enable(mgl.DEPTH_TEST)
        ctx.disable(mgl.CULL_FACE)
        try:
            if self.n_vertices:
                ctx.patch_vertices = 3
                self._draw(np.array([[0, self.n_vertices]], np.int64))
        finally:
            ctx.disable(mgl.DEPTH_TEST)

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
