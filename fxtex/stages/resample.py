"""Texture-space resampling: every texel of every facade a photo sees, sampled from that photo.

One fragment per texel of each chart on an atlas page: texel centre -> world point -> distorted
pixel through the shared GLSL camera -> photo colour, with mipmaps and 16x anisotropic filtering
driven by the texel's footprint in the photo (so neither minification nor magnification aliases).
Per texel the pass also decides usability: inside the frame, incidence < max_incidence_deg, and
not occluded according to the depth + facade-ID buffer of the same photo."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..camera import Camera, project
from ..gl.context import GLContext
from ..gl.uniforms import camera_uniforms, set_uniforms
from ..scene.facades import Facade
from .atlas import AtlasLayout
from .render import DepthIdRenderer

#: alpha codes of the resample target (alpha 255 = usable)
STATUS_USABLE = 255
STATUS_OCCLUDED = 1
STATUS_OUTSIDE = 2
STATUS_GRAZING = 3
STATUS_NONE = 0  # not drawn (outside every chart, or facade not visible in this photo)
STATUS_TRIMMED = 4   # removed by NCC border trimming (trim.py)
STATUS_REJECTED = 5  # disagrees with the consensus of 3+ photos (consensus.py)

#: Visibility bias: constant metres + this many pixel footprints times tan(incidence).
DEPTH_BIAS_M = 0.05
DEPTH_BIAS_PX = 1.5
ANISOTROPY = 16.0
#: a chart whose texel footprint in the photo has an axis ratio <= this everywhere is sampled with
#: one trilinear lookup (anisotropy 1), the others with ANISOTROPY; 0: always anisotropic. Opt-in
#: (issue 14.2): at 1.5 the M city's resample takes ~9 % less CPU and scores +0.6 dB PSNR against
#: the truth, but 3 demo facades move by 2.1-2.2 levels mean (the goldens allow 2.0)
ISO_MAX_RATIO = 0.0
#: a page's charts are read back in one box when they fill at least this share of it, else one by one
READ_BOX_SHARE = 0.5


@dataclass(frozen=True)
class ChartQuads:
    """Vertex data of every facade chart: 4 corners each (top-left, top-right, bottom-right, bottom-left).

    page_xy : (n, 4, 2) float32 texel coordinates on the chart's page; world : (n, 4, 3) float32
    local metres; normal : (n, 3) float32; page : (n,) int64."""

    page_xy: np.ndarray
    world: np.ndarray
    normal: np.ndarray
    page: np.ndarray


def chart_quads(facades: list[Facade], layout: AtlasLayout, origin: np.ndarray) -> ChartQuads:
    n = len(facades)
    page_xy = np.zeros((n, 4, 2), np.float32)
    world = np.zeros((n, 4, 3), np.float32)
    normal = np.zeros((n, 3), np.float32)
    for fa in facades:
        w, h = fa.size
        x0, y0 = float(layout.x[fa.id]), float(layout.y[fa.id])
        page_xy[fa.id] = [(x0, y0), (x0 + w, y0), (x0 + w, y0 + h), (x0, y0 + h)]
        ts = fa.texel_size
        corners = [(0, h), (w, h), (w, 0), (0, 0)]  # (u, v) texels: row 0 (top) is v = h
        pts = np.array([fa.origin + cu * ts * fa.u_axis + cv * ts * fa.v_axis for cu, cv in corners])
        world[fa.id] = (pts - origin).astype(np.float32)
        normal[fa.id] = fa.normal
    return ChartQuads(page_xy, world, normal, layout.page.copy())


class Resampler:
    """Owns the chart vertex buffer, the page target and the photo texture; ``release()`` frees them."""

    def __init__(self, gl: GLContext, facades: list[Facade], layout: AtlasLayout, origin: np.ndarray,
                 depth_ids: np.ndarray | None = None):
        """facades : the charts to resample, chart i = facades[i] (their ``id`` must be i).
        depth_ids : (n,) the id each chart's facade has in the depth + ID pass (default: i)."""
        self.gl = gl
        self.layout = layout
        self.program = gl.program("resample")
        q = chart_quads(facades, layout, origin)
        n = len(facades)
        self._page = q.page
        # world corners + centre and one texel's step along u and v, for the footprint (isotropic)
        self._corners = np.zeros((n, 5, 3))
        self._steps = np.zeros((n, 2, 3))
        for fa in facades:
            w, h = fa.size
            uv = np.array([(0, 0), (w, 0), (w, h), (0, h), (w / 2, h / 2)], float) * fa.texel_size
            self._corners[fa.id] = fa.origin + uv[:, :1] * fa.u_axis + uv[:, 1:] * fa.v_axis
            self._steps[fa.id] = [fa.texel_size * fa.u_axis, fa.texel_size * fa.v_axis]
        verts = np.zeros((n, 4), dtype=[("p", "f4", 2), ("w", "f4", 3), ("n", "f4", 3), ("id", "u4")])
        verts["p"], verts["w"] = q.page_xy, q.world
        verts["n"] = q.normal[:, None, :]
        verts["id"] = (np.arange(n) if depth_ids is None else np.asarray(depth_ids)).astype(np.uint32)[:, None]
        ctx = gl.ctx
        self._vbo = ctx.buffer(verts.tobytes() or bytes(36))
        self._ibo = None
        self._vao = None
        self._fbo = self._target = None
        self._target_size = None
        self._photo = None
        self._photo_size = None
        # the depth + ID buffers as the pass reads them: textureGather of 2x2 blocks clamped to the
        # frame's edge (resample.glsl unoccluded4), whatever the textures' own wrap mode
        mgl = gl.mgl
        self._depth_samplers = [ctx.sampler(repeat_x=False, repeat_y=False, filter=(mgl.NEAREST, mgl.NEAREST))
                                for _ in range(2)]

    def _bind_target(self, size):
        if self._target_size != size:
            self.gl.home()
            for obj in (self._fbo, self._target):
                if obj is not None:
                    obj.release()
            self._target = self.gl.ctx.texture(size, 4, dtype="f1")
            self._fbo = self.gl.ctx.framebuffer([self._target])
            self._target_size = size
        self._fbo.use()
        self._fbo.viewport = (0, 0, *size)
        # not cleared: every texel read back is drawn first (a chart's quad covers each of its texel
        # centres once; the charts are read, never the gutters between them), and a clear of the
        # charts' box cost a tenth of the pass on a 4096^2 page

    def upload_photo(self, image: np.ndarray, shift: int = 0, frame: tuple[int, int] | None = None) -> None:
        """image : (h, w, 3) uint8 RGB, row 0 at the top; mipmapped, anisotropic. shift : the image
        is the frame decoded at 1 / 2**shift (scene.images.decode_shift): reduced pixel i covers
        frame pixels [i 2**shift, (i + 1) 2**shift), so the pass maps a frame pixel p to texture
        coordinate p / (2**shift x size) (uniform photo_extent; the full frame's (width, height)
        when shift is 0, as before) and its own-pixel fallback to texel p >> shift (photo_shift).
        The filter then reads level L - shift where the full frame would read level L. frame : the
        calibration's (width, height), checked against the image (ValueError: a loader that did
        not decode at the requested scale would otherwise map every texel wrong)."""
        h, w = image.shape[:2]
        if frame is not None and (-(-frame[0] >> shift), -(-frame[1] >> shift)) != (w, h):
            raise ValueError(f"photo of {w} x {h} px is not the {frame[0]} x {frame[1]} px frame at 1/{1 << shift}")
        mgl = self.gl.mgl
        if self._photo_size != (w, h):
            if self._photo is not None:
                self._photo.release()
            self._photo = self.gl.ctx.texture((w, h), 3, dtype="f1")
            self._photo_size = (w, h)
        # the array itself (buffer protocol), not a bytes copy: 450 MB less at 150 MP
        self._photo.write(np.ascontiguousarray(image[..., :3]))
        set_uniforms(self.program, {"photo_extent": (float(w << shift), float(h << shift)), "photo_shift": int(shift)})
        self._photo.build_mipmaps()
        self._photo.filter = (mgl.LINEAR_MIPMAP_LINEAR, mgl.LINEAR)
        self._photo.anisotropy = ANISOTROPY
        self._photo.repeat_x = self._photo.repeat_y = False

    def isotropic(self, camera: Camera, facade_ids: np.ndarray) -> np.ndarray:
        """(n,) bool per listed chart: its texels' footprint in the photo is about round everywhere
        (axis ratio <= ISO_MAX_RATIO at its corners and centre), so one trilinear lookup at the
        mip level of the larger axis samples it; False: the anisotropic filter. All False when
        ISO_MAX_RATIO is 0. The footprint: the pixel steps of one texel along u and v (finite
        differences through the camera model, float64), its axes their Jacobian's singular values."""
        facade_ids = np.asarray(facade_ids, np.int64)
        if not ISO_MAX_RATIO or not len(facade_ids):
            return np.zeros(len(facade_ids), bool)
        c = self._corners[facade_ids]                                   # (n, 5, 3) world
        du, dv = self._steps[facade_ids, None, 0], self._steps[facade_ids, None, 1]   # (n, 1, 3) one texel
        pts = np.concatenate([c, c + du, c + dv], axis=1).reshape(-1, 3)
        uv = project(pts, camera).reshape(len(facade_ids), 3, 5, 2)
        fx, fy = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]     # pixels per texel step along u, v
        # the footprint ellipse's axes: singular values of the Jacobian [fx fy] (a sheared
        # footprint has equal steps along u and v and is still elongated)
        a, b, c = (fx * fx).sum(-1), (fy * fy).sum(-1), (fx * fy).sum(-1)
        root = np.sqrt(((a - b) / 2) ** 2 + c * c)
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = np.sqrt(((a + b) / 2 + root) / ((a + b) / 2 - root))
        return np.isfinite(ratio).all(axis=1) & (ratio <= ISO_MAX_RATIO).all(axis=1)

    def resample(self, camera: Camera, origin: np.ndarray, depth: DepthIdRenderer, facade_ids: np.ndarray,
                 max_incidence_deg: float) -> dict[int, np.ndarray]:
        """Resample the listed facades from the uploaded photo.

        Returns {facade id: (height, width, 4) uint8 texture}, row 0 at the top of the facade;
        alpha is STATUS_* per texel. ``depth`` must hold this camera's depth + ID buffers."""
        facade_ids = np.asarray(facade_ids, np.int64)
        out: dict[int, np.ndarray] = {}
        if facade_ids.size == 0:
            return out
        prog = self.program
        set_uniforms(prog, camera_uniforms(camera, origin))
        set_uniforms(prog, {"max_incidence_deg": float(max_incidence_deg), "depth_bias_m": DEPTH_BIAS_M,
                            "depth_bias_px": DEPTH_BIAS_PX, "photo": 0, "id_buffer": 1, "distance_buffer": 2})
        self._photo.use(0)
        iso = self.isotropic(camera, facade_ids)
        depth.id_texture.use(1)
        depth.distance_texture.use(2)
        for unit, sampler in ((1, self._depth_samplers[0]), (2, self._depth_samplers[1])):
            sampler.use(unit)
        try:
            self._draw_and_read(prog, facade_ids, iso, out)
        finally:
            for unit, sampler in ((1, self._depth_samplers[0]), (2, self._depth_samplers[1])):
                sampler.clear(unit)     # the units' other users sample with their textures' own state
            self._photo.anisotropy = ANISOTROPY
        return out

    def _draw_and_read(self, prog, facade_ids: np.ndarray, iso: np.ndarray, out: dict) -> None:
        """Draw the listed charts on their pages and read each back into ``out`` {facade id: (h, w, 4)}."""
        ctx = self.gl.ctx
        ctx.disable(self.gl.mgl.DEPTH_TEST)
        lay = self.layout
        quad = np.array([0, 1, 2, 0, 2, 3], np.uint32)
        for page in np.unique(self._page[facade_ids]):
            on_page = self._page[facade_ids] == page
            ids = facade_ids[on_page]
            size = lay.page_sizes[page]
            set_uniforms(prog, {"page_size": (float(size[0]), float(size[1]))})
            # the box that holds these charts (read back in one piece when they fill most of it)
            y0, y1 = int(lay.y[ids].min()), int((lay.y[ids] + lay.h[ids]).max())
            x0, x1 = int(lay.x[ids].min()), int((lay.x[ids] + lay.w[ids]).max())
            self._bind_target(size)
            # one draw per filter: a per-fragment choice would run both (llvmpipe samples both sides
            # of a branch), a per-draw one runs the anisotropic filter only on the charts that need it
            for group, aniso in ((ids[iso[on_page]], 1.0), (ids[~iso[on_page]], ANISOTROPY)):
                if not len(group):
                    continue
                index = (group[:, None].astype(np.uint32) * 4 + quad[None, :]).ravel()
                ibo = ctx.buffer(index.tobytes())
                vao = ctx.vertex_array(prog, [(self._vbo, "2f 3f 3f u", "in_page", "in_world", "in_normal", "in_facade")], ibo)
                try:
                    self._photo.anisotropy = aniso
                    vao.render(self.gl.mgl.TRIANGLES)
                finally:
                    vao.release()
                    ibo.release()
            if (lay.w[ids] * lay.h[ids]).sum() >= READ_BOX_SHARE * (x1 - x0) * (y1 - y0):
                data = self._fbo.read(viewport=(x0, y0, x1 - x0, y1 - y0), components=4)
                band = np.frombuffer(data, np.uint8).reshape(y1 - y0, x1 - x0, 4)
                for i in ids:
                    ys, xs = int(lay.y[i]) - y0, int(lay.x[i]) - x0
                    out[int(i)] = band[ys:ys + int(lay.h[i]), xs:xs + int(lay.w[i])].copy()
            else:
                # a few charts scattered over the page (the ranking leaves most out): each its own read,
                # straight into its array (a read costs ~10 us once the draws are done)
                for i in ids:
                    w, h = int(lay.w[i]), int(lay.h[i])
                    out[int(i)] = tex = np.empty((h, w, 4), np.uint8)
                    self._fbo.read_into(tex, viewport=(int(lay.x[i]), int(lay.y[i]), w, h), components=4)

    def release(self) -> None:
        self.gl.home()
        for obj in (self._fbo, self._target, self._photo, self._vbo, *self._depth_samplers):
            if obj is not None:
                obj.release()
        self._fbo = self._target = self._photo = self._vbo = None
        self._depth_samplers = []

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.release()


#: texel centres per facade probed for the ranking (strided over its polygon texels)
RANK_POINTS = 256


def probe_texels(mask: np.ndarray, n: int | None = None) -> np.ndarray:
    """Flat indices of about ``n`` (default RANK_POINTS) of the polygon texels of ``mask`` on an
    even 2-D grid (a flat stride would line up in a few columns when it nears a multiple of the
    width); every texel when the polygon has fewer. The same for every photo and every chunk: they
    depend on the facade only."""
    n = RANK_POINTS if n is None else n
    h, w = mask.shape
    n_mask = int(mask.sum())
    if n_mask <= n:
        return np.flatnonzero(mask.ravel())
    step = np.sqrt(n_mask / n)
    while True:
        rows = np.unique(np.floor(np.arange(step / 2, h, step)).astype(np.int64))
        cols = np.unique(np.floor(np.arange(step / 2, w, step)).astype(np.int64))
        idx = (rows[:, None] * w + cols[None, :]).ravel()
        idx = idx[mask.ravel()[idx]]
        if len(idx) >= n // 2 or step <= 1.0:     # thin or slanted polygons: a finer grid
            return idx
        step = max(1.0, step / 1.5)


class RankProbe:
    """The resample pass's usability test (STATUS_* per texel, resample.glsl) at a few texel centres
    of each facade (shaders/resample_rank.glsl), from a photo's depth + ID buffers alone: the
    coverage part of the ranking that decides which facades a photo resamples (pipeline.py).
    ``release()`` frees the buffers."""

    def __init__(self, gl: GLContext, points: list[np.ndarray], normals: np.ndarray, depth_ids: np.ndarray):
        """points : per chart, (k, 3) float64 local metres of its probed texel centres;
        normals : (n, 3) outward unit normals; depth_ids : (n,) the charts' ids in the depth pass."""
        self.gl = gl
        self.program = gl.program("resample_rank")
        # every chart's probes in one array (chart i: rows start[i] .. start[i + 1]), so that a
        # photo's charts are gathered with one index, not a concatenation of per-chart arrays
        counts = np.array([len(p) for p in points], np.int64)
        self._start = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
        self._flat = (np.concatenate([np.asarray(p, np.float64).reshape(-1, 3) for p in points])
                      if len(points) else np.zeros((0, 3)))
        flat_ids = np.repeat(np.asarray(depth_ids, np.uint32), counts)
        self._gpu = np.zeros((len(self._flat), 2, 4), np.float32)   # per probe: xyz + id bits, normal
        self._gpu[:, 0, :3] = self._flat
        self._gpu[:, 0, 3] = flat_ids.view(np.float32)
        self._gpu[:, 1, :3] = np.repeat(np.asarray(normals, np.float32).reshape(-1, 3), counts, axis=0)
        self._bufs = None
        self._capacity = 0

    def rows(self, facade_ids: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(row indices of the listed charts' probes in order (m,), per chart its probe count (n,))."""
        facade_ids = np.asarray(facade_ids, np.int64)
        first, counts = self._start[facade_ids], np.diff(self._start)[facade_ids]
        offsets = np.repeat(first - np.concatenate([[0], np.cumsum(counts)[:-1]]), counts)
        return np.arange(int(counts.sum()), dtype=np.int64) + offsets, counts

    def points(self, rows: np.ndarray) -> np.ndarray:
        """(m, 3) float64 local metres of the probes at ``rows`` (RankProbe.rows)."""
        return self._flat[rows]

    def _buffers(self, n: int):
        if n > self._capacity:
            self.release()
            self._capacity = max(n, 2 * self._capacity, 4096)
            ctx = self.gl.ctx
            self._bufs = (ctx.buffer(reserve=16 * self._capacity), ctx.buffer(reserve=16 * self._capacity),
                          ctx.buffer(reserve=4 * self._capacity))
        return self._bufs

    def status(self, camera: Camera, origin: np.ndarray, depth: DepthIdRenderer, facade_ids: np.ndarray,
               max_incidence_deg: float) -> list[np.ndarray]:
        """Per listed chart, (k,) uint8 STATUS_* of its probed texels as the resample would mark them
        from this photo (``depth`` must hold this camera's depth + ID buffers)."""
        rows, counts = self.rows(facade_ids)
        out = self.status_rows(camera, origin, depth, rows, max_incidence_deg)
        return np.split(out, np.cumsum(counts)[:-1])

    def status_rows(self, camera: Camera, origin: np.ndarray, depth: DepthIdRenderer, rows: np.ndarray,
                    max_incidence_deg: float) -> np.ndarray:
        """(m,) uint8 STATUS_* of the probes at ``rows`` (RankProbe.rows), as ``status``."""
        n = len(rows)
        if n == 0:
            return np.zeros(0, np.uint8)
        data = self._gpu[rows]
        src, nbuf, dst = self._buffers(n)
        src.write(np.ascontiguousarray(data[:, 0]))
        nbuf.write(np.ascontiguousarray(data[:, 1]))
        prog = self.program
        set_uniforms(prog, camera_uniforms(camera, origin))
        set_uniforms(prog, {"max_incidence_deg": float(max_incidence_deg), "depth_bias_m": DEPTH_BIAS_M,
                            "depth_bias_px": DEPTH_BIAS_PX, "id_buffer": 1, "distance_buffer": 2, "n_points": n})
        depth.id_texture.use(1)
        depth.distance_texture.use(2)
        src.bind_to_storage_buffer(0)
        nbuf.bind_to_storage_buffer(1)
        dst.bind_to_storage_buffer(2)
        prog.run((n + 63) // 64)
        return np.frombuffer(dst.read(size=4 * n), np.uint32).astype(np.uint8)

    def release(self) -> None:
        for b in self._bufs or ():
            b.release()
        self._bufs = None
        self._capacity = 0
