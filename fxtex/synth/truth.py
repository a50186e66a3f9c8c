"""The ground truth of a synthetic scene: truth.json and the oracles that read it.

Takes (when writing) the spec, city, cameras, calibration, faces and occluders and gives the
truth.json dict (``_face_records``, ``_truth_dict``); takes (when reading) a scene folder and gives
a ``Truth`` (``load_truth``): the true texture at any world point (``sample``, ``sample_lowpass``),
the face holding a point (``face_at``), a projection oracle (``project``: cv2.projectPoints) and a
visibility oracle (``visible``: numpy ray cast against every scene triangle), none of which uses
fxtex's renderer or camera code.

truth.json also records, per face, the photos that see it (``seen_by``: share of its samples
visible at under COVERAGE_MAX_INCIDENCE_DEG incidence).

Texture frames follow fxtex.scene.facades: ``u = normalize(z x n)`` (east when the face is horizontal),
``v = n x u``; texel (row, col) has its centre at
``origin + (col + 0.5) * texel_size * u + (height - row - 0.5) * texel_size * v``, row 0 at the top
of the PNG."""
from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from PIL import Image

from ..errors import FxtexError
from .city import _City, _edge_distance, _far_ground, _frame, _inside_2d
from .photographer import _Cam, _cv_intrinsics, _opk_from_m
from .spec import FLIP, SynthSpec, _cv2

#: the ``format`` of truth.json.
TRUTH_FORMAT = "fxtex-synth-truth/1"
#: Truth.sample: a point belongs to a face when its plane distance is below this (metres) ...
PLANE_TOLERANCE_M = 0.02
#: ... its normal is within acos(this) of the face normal ...
NORMAL_AGREEMENT_COS = 0.9
#: ... and it lies inside the polygon or closer than this to its outline (metres).
EDGE_TOLERANCE_M = 1e-3
#: visibility: an obstacle must be this much nearer than the point itself to hide it (metres).
OCCLUSION_TOLERANCE_M = 0.01
#: coverage samples per face for truth.json's seen_by; a sample counts when visible at an
#: incidence below COVERAGE_MAX_INCIDENCE_DEG (the bake's default threshold).
COVERAGE_SAMPLES = 64
COVERAGE_MAX_INCIDENCE_DEG = 80.0


# --------------------------------------------------------------------------------------------
# truth.json
# --------------------------------------------------------------------------------------------
def _vec(a) -> list[float]:
    return [float(x) for x in np.asarray(a).ravel()]


def _face_records(city: _City, ts: float) -> list[dict]:
    """truth.json face entries (geometry and texture frame) of every wall and roof polygon."""
    faces = []
    for bi, b in enumerate(city.buildings):
        for pi, p in enumerate(b.polys):
            if p.kind == "floor":
                continue
            P = b.vertices[p.verts]
            o, u, v, n, size, _ = _frame(P, ts)
            faces.append(dict(id=len(faces), building=b.name, building_shape=b.shape, kind=p.kind, polygon=[_vec(q) for q in P],
                              normal=_vec(n), origin=_vec(o), u_axis=_vec(u), v_axis=_vec(v), texel_size=ts, size=list(size),
                              png=f"textures/{b.name}_f{pi:02d}.png", _key=(bi, pi)))
    return faces


#: SynthSpec fields left out of truth.json's "spec" while at their default (added after scenes were
#: written: a scene made without them stays byte for byte what it was)
_SPEC_OMITTED_AT_DEFAULT = {"gross_error_photo": -1, "gross_error_m": 5.0, "gross_error_deg": 1.0}


def _truth_dict(spec: SynthSpec, city: _City, cams: list[_Cam], cal: dict, faces: list[dict], occluders: list[dict]) -> dict:
    omitted = spec.gross_error_photo < 0
    return dict(
        format=TRUTH_FORMAT,
        spec={k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(spec).items()
              if not (omitted and k in _SPEC_OMITTED_AT_DEFAULT)},
        origin=_vec(city.origin), ground_z=city.ground_z,
        ground=dict(z=city.ground_z, polygon=[_vec(q) for q in _far_ground(city)]),
        calibration=cal,
        texture_convention="texel (row, col) centre = origin + (col + 0.5) * texel_size * u_axis + "
                           "(height - row - 0.5) * texel_size * v_axis; row 0 = top row of the png; size = [width, height]",
        buildings=[dict(name=b.name, shape=b.shape, ground_z=b.ground_z, eave_z=b.eave_z, top_z=b.top_z) for b in city.buildings],
        faces=[{k: v for k, v in f.items() if not k.startswith("_")} for f in faces],
        cameras=[dict(label=cm.label, image=f"images/{cm.label}.jpg", position=_vec(cm.position), rotation=[_vec(r) for r in cm.rotation],
                      rotation_cv=[_vec(r) for r in cm.rotation_cv], opk_deg=list(_opk_from_m(cm.rotation)),
                      written_position=_vec(cm.written_position), written_rotation=[_vec(r) for r in cm.written_rotation],
                      gain=_vec(cm.gain)) for cm in cams],
        occluders=[dict(kind=oc["kind"], vertices=[_vec(q) for q in oc["vertices"]], triangles=oc["triangles"].tolist()) for oc in occluders],
    )


# --------------------------------------------------------------------------------------------
# Ground truth
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class TruthFace:
    """One textured planar face (a wall or roof polygon of buildings.obj).

    polygon : (k, 3) float64 world metres, outward counter-clockwise. normal, origin, u_axis,
    v_axis : (3,) float64 (texture frame, see the module docstring). size : (width, height) texels."""

    id: int
    building: str
    kind: str
    polygon: np.ndarray
    normal: np.ndarray
    origin: np.ndarray
    u_axis: np.ndarray
    v_axis: np.ndarray
    texel_size: float
    size: tuple[int, int]
    png: str
    polygon_2d: np.ndarray    # (k, 2) float64 texture-frame metres (u, v) from origin

    def to_frame(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """World points (n, 3) -> (u, v, plane distance) in metres."""
        rel = np.asarray(points, dtype=np.float64).reshape(-1, 3) - self.origin
        return rel @ self.u_axis, rel @ self.v_axis, rel @ self.normal

    def to_world(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        return self.origin + np.multiply.outer(u, self.u_axis) + np.multiply.outer(v, self.v_axis)


@dataclass(frozen=True)
class TruthPose:
    """An exterior orientation as fxtex.camera.ExteriorOrientation has it (same field names, so
    ``ExteriorOrientation(p.position, p.rotation)`` converts; fxtex.synth imports no fxtex.camera).

    position : (3,) float64 world metres, the perspective centre C. rotation : (3, 3) float64
    M = world -> camera(PATB), the r11..r33 of exterior.txt."""

    position: np.ndarray
    rotation: np.ndarray


@dataclass(frozen=True)
class TruthCamera:
    """A photo's true pose (the one photographed) and the pose written to exterior.txt.

    position : (3,) float64 C; rotation : (3, 3) M = world -> PATB; rotation_cv = FLIP @ M.
    gross_error : the written pose carries SynthSpec's gross error (one photo at most)."""

    label: str
    image: str
    position: np.ndarray
    rotation: np.ndarray
    written_position: np.ndarray
    written_rotation: np.ndarray
    gain: np.ndarray
    gross_error: bool = False

    @property
    def rotation_cv(self) -> np.ndarray:
        return FLIP @ self.rotation


class Truth:
    """The ground truth of a synthetic scene (``load_truth``)."""

    def __init__(self, folder: Path, data: dict):
        if data.get("format") != TRUTH_FORMAT:
            raise FxtexError(f"{folder}: not a {TRUTH_FORMAT} truth (format {data.get('format')!r})")
        self.folder = Path(folder)
        self.data = data
        self.origin = np.array(data["origin"], dtype=np.float64)
        self.calibration = dict(data["calibration"])
        self.faces: list[TruthFace] = []
        for f in data["faces"]:
            P = np.array(f["polygon"], dtype=np.float64)
            o, u, v = (np.array(f[k], dtype=np.float64) for k in ("origin", "u_axis", "v_axis"))
            rel = P - o
            self.faces.append(TruthFace(int(f["id"]), f["building"], f["kind"], P, np.array(f["normal"], dtype=np.float64), o, u, v,
                                        float(f["texel_size"]), tuple(f["size"]), f["png"], np.column_stack([rel @ u, rel @ v])))
        self.cameras: list[TruthCamera] = [
            TruthCamera(c["label"], c["image"], np.array(c["position"], dtype=np.float64), np.array(c["rotation"], dtype=np.float64),
                        np.array(c["written_position"], dtype=np.float64), np.array(c["written_rotation"], dtype=np.float64),
                        np.array(c["gain"], dtype=np.float64), bool(c.get("gross_error", False)))
            for c in data["cameras"]]
        self._textures: dict[int, np.ndarray] = {}
        self._lowpass: dict[tuple[int, float], np.ndarray] = {}
        self._triangles = self._scene_triangles()

    # ---- textures -----------------------------------------------------------------------
    def texture(self, face: int) -> np.ndarray:
        """(h, w, 3) uint8 RGB true texture of a face, row 0 at the top."""
        if face not in self._textures:
            with Image.open(self.folder / self.faces[face].png) as im:
                self._textures[face] = np.asarray(im.convert("RGB"))
        return self._textures[face]

    def face_at(self, points: np.ndarray, normals: np.ndarray) -> np.ndarray:
        """(n,) int64 id of the truth face containing each point, -1 for none.

        points : (n, 3) float64 world metres; normals : (n, 3) or (3,) (any length, outward).
        Contained = plane distance < PLANE_TOLERANCE_M, normal within acos(NORMAL_AGREEMENT_COS)
        and inside the polygon (or within EDGE_TOLERANCE_M of its outline)."""
        P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        N = np.broadcast_to(np.asarray(normals, dtype=np.float64), P.shape)
        with np.errstate(invalid="ignore", divide="ignore"):
            N = N / np.linalg.norm(N, axis=1, keepdims=True)
        out = np.full(len(P), -1, dtype=np.int64)
        for face in self.faces:
            todo = out < 0
            if not todo.any():
                break
            u, v, d = face.to_frame(P)
            cand = todo & (np.abs(d) < PLANE_TOLERANCE_M) & (N @ face.normal > NORMAL_AGREEMENT_COS)
            if not cand.any():
                continue
            idx = np.flatnonzero(cand)
            uu, vv = u[idx], v[idx]
            inside = _inside_2d(uu, vv, face.polygon_2d) | (_edge_distance(uu, vv, face.polygon_2d) < EDGE_TOLERANCE_M)
            out[idx[inside]] = face.id
        return out

    def sample(self, points: np.ndarray, normals: np.ndarray) -> np.ndarray:
        """(n, 3) float64 RGB in [0, 255]: the true texture (bilinear between texel centres) at
        each world point; NaN where no truth face contains the point (see ``face_at``)."""
        return self._sample(points, normals, None)

    def sample_lowpass(self, points: np.ndarray, normals: np.ndarray, sigma_m: float) -> np.ndarray:
        """Like ``sample`` on the true texture blurred by a Gaussian of ``sigma_m`` metres (standard
        deviation on the facade): the reference for a bake at a coarser resolution (PSNR tests)."""
        if not sigma_m > 0:
            raise ValueError(f"sigma_m = {sigma_m!r}: must be positive")
        return self._sample(points, normals, float(sigma_m))

    def _sample(self, points, normals, sigma_m):
        P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        ids = self.face_at(P, normals)
        out = np.full((len(P), 3), np.nan)
        for fid in np.unique(ids[ids >= 0]):
            face = self.faces[int(fid)]
            sel = np.flatnonzero(ids == fid)
            u, v, _ = face.to_frame(P[sel])
            img = self._texture_f(int(fid), sigma_m)
            out[sel] = _bilinear(img, u / face.texel_size - 0.5, face.size[1] - v / face.texel_size - 0.5)
        return out

    def _texture_f(self, fid: int, sigma_m: float | None) -> np.ndarray:
        if sigma_m is None:
            return self.texture(fid)
        key = (fid, sigma_m)
        if key not in self._lowpass:
            cv2 = _cv2()
            sig = sigma_m / self.faces[fid].texel_size
            self._lowpass[key] = cv2.GaussianBlur(self.texture(fid).astype(np.float32), (0, 0), sigmaX=sig, sigmaY=sig,
                                                  borderType=cv2.BORDER_REPLICATE)
        return self._lowpass[key]

    def interior_points(self, face: int, spacing_m: float, inset_m: float = 0.0) -> np.ndarray:
        """(n, 3) float64 world points on a regular grid of the face, at least ``inset_m`` inside its outline."""
        f = self.faces[face]
        lo, hi = f.polygon_2d.min(axis=0), f.polygon_2d.max(axis=0)
        us = np.arange(lo[0] + spacing_m / 2, hi[0], spacing_m)
        vs = np.arange(lo[1] + spacing_m / 2, hi[1], spacing_m)
        uu, vv = (a.ravel() for a in np.meshgrid(us, vs))
        keep = _inside_2d(uu, vv, f.polygon_2d) & (_edge_distance(uu, vv, f.polygon_2d) >= inset_m)
        return f.to_world(uu[keep], vv[keep]).reshape(-1, 3)

    # ---- cameras ------------------------------------------------------------------------
    @property
    def true_exteriors(self) -> dict[str, TruthPose]:
        """{PhotoID: the true pose} (the one the photo was taken from), in exterior.txt order."""
        return {c.label: TruthPose(c.position.copy(), c.rotation.copy()) for c in self.cameras}

    @property
    def published_exteriors(self) -> dict[str, TruthPose]:
        """{PhotoID: the pose written to exterior.txt} (with SynthSpec's noise and gross error)."""
        return {c.label: TruthPose(c.written_position.copy(), c.written_rotation.copy()) for c in self.cameras}

    @property
    def gross_error_photo(self) -> str | None:
        """The PhotoID whose published pose has the gross error, or None."""
        return next((c.label for c in self.cameras if c.gross_error), None)

    def camera(self, which: int | str) -> TruthCamera:
        """A camera by index or label (with or without the image extension)."""
        if isinstance(which, (int, np.integer)):
            return self.cameras[int(which)]
        for c in self.cameras:
            if which in (c.label, Path(c.image).name, Path(c.image).stem):
                return c
        raise KeyError(f"no camera {which!r} in {self.folder}")

    def project(self, points: np.ndarray, camera: int | str) -> np.ndarray:
        """World points (n, 3) -> (n, 2) float64 Metashape pixels of the *true* pose, by
        cv2.projectPoints with the conventions.md §5 mapping; NaN where Z_cv <= 0."""
        cv2 = _cv2()
        cam = self.camera(camera)
        P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        R_cv = cam.rotation_cv
        K, dist = _cv_intrinsics(self.calibration)
        rvec = cv2.Rodrigues(R_cv)[0]
        tvec = -R_cv @ (cam.position - self.origin)
        if len(P) == 0:
            return np.zeros((0, 2))
        uv, _ = cv2.projectPoints(P - self.origin, rvec, tvec, K, dist)
        uv = uv.reshape(-1, 2) + 0.5
        z = (P - cam.position) @ R_cv[2]
        uv[~(z > 0)] = np.nan
        return uv

    def visible(self, points: np.ndarray, camera: int | str, normals: np.ndarray | None = None) -> np.ndarray:
        """(n,) bool: the point shows in the camera's photo: in front, inside the frame, facing the
        camera (when normals (n, 3) are given) and not hidden by any scene triangle (buildings,
        ground, occluders; numpy ray cast, tolerance OCCLUSION_TOLERANCE_M)."""
        cam = self.camera(camera)
        P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        uv = self.project(P, camera)
        W, H = self.calibration["width"], self.calibration["height"]
        with np.errstate(invalid="ignore"):
            ok = (uv[:, 0] >= 0) & (uv[:, 0] <= W) & (uv[:, 1] >= 0) & (uv[:, 1] <= H)
        if normals is not None:
            N = np.broadcast_to(np.asarray(normals, dtype=np.float64), P.shape)
            ok &= np.einsum("ij,ij->i", N, cam.position - P) > 0
        idx = np.flatnonzero(ok)
        if idx.size:
            ok[idx] = ~_segments_blocked(cam.position - self.origin, P[idx] - self.origin, self._triangles)
        return ok

    def coverage(self, face: int) -> dict[str, float]:
        """{camera label: share of the face's interior samples it sees at an incidence below
        COVERAGE_MAX_INCIDENCE_DEG}, for the cameras seeing any."""
        f = self.faces[face]
        area = 0.5 * abs(np.sum(f.polygon_2d[:, 0] * np.roll(f.polygon_2d[:, 1], -1) - np.roll(f.polygon_2d[:, 0], -1) * f.polygon_2d[:, 1]))
        spacing = max(math.sqrt(area / COVERAGE_SAMPLES), 0.05)
        pts = self.interior_points(face, spacing, inset_m=min(0.2, 0.25 * spacing))
        if len(pts) == 0:
            return {}
        out = {}
        cos_max = math.cos(math.radians(COVERAGE_MAX_INCIDENCE_DEG))
        for c in self.cameras:
            to_cam = c.position - pts
            facing = (to_cam @ f.normal) / np.linalg.norm(to_cam, axis=1) > cos_max
            share = float(np.mean(self.visible(pts, c.label, f.normal) & facing))
            if share > 0:
                out[c.label] = round(share, 3)
        return out

    def _scene_triangles(self) -> np.ndarray:
        """(t, 3, 3) float64 local metres: every face polygon (fan from vertex 0, which the
        writer keeps fan-safe), the ground and the occluders."""
        tris = []
        for f in self.faces:
            P = f.polygon - self.origin
            tris += [np.stack([P[0], P[i], P[i + 1]]) for i in range(1, len(P) - 1)]
        G = np.array(self.data["ground"]["polygon"], dtype=np.float64) - self.origin
        tris += [np.stack([G[0], G[1], G[2]]), np.stack([G[0], G[2], G[3]])]
        for oc in self.data.get("occluders", []):
            V = np.array(oc["vertices"], dtype=np.float64) - self.origin
            tris += [V[list(t)] for t in oc["triangles"]]
        return np.array(tris)


def _bilinear(img: np.ndarray, col: np.ndarray, row: np.ndarray) -> np.ndarray:
    """(h, w, 3) image sampled at fractional (col, row) texel centres, edge clamped -> (n, 3) float64."""
    h, w = img.shape[:2]
    col = np.clip(col, 0.0, w - 1.0)
    row = np.clip(row, 0.0, h - 1.0)
    c0 = np.minimum(np.floor(col).astype(np.int64), w - 2) if w > 1 else np.zeros(len(col), np.int64)
    r0 = np.minimum(np.floor(row).astype(np.int64), h - 2) if h > 1 else np.zeros(len(row), np.int64)
    fc = (col - c0)[:, None]
    fr = (row - r0)[:, None]
    c1 = np.minimum(c0 + 1, w - 1)
    r1 = np.minimum(r0 + 1, h - 1)
    im = img.astype(np.float64) if img.dtype != np.float64 else img
    return ((im[r0, c0] * (1 - fc) + im[r0, c1] * fc) * (1 - fr) + (im[r1, c0] * (1 - fc) + im[r1, c1] * fc) * fr)


def _segments_blocked(origin: np.ndarray, targets: np.ndarray, tris: np.ndarray, chunk_elems: int = 2_000_000) -> np.ndarray:
    """(n,) bool: a triangle crosses the segment origin -> target before OCCLUSION_TOLERANCE_M of its end.

    Moller-Trumbore with the shared origin: s = O - v0 and q = s x e1 are per triangle only."""
    v0 = tris[:, 0]
    e1 = tris[:, 1] - v0
    e2 = tris[:, 2] - v0
    s = origin - v0
    q = np.cross(s, e1)
    e2q = np.einsum("tk,tk->t", e2, q)
    D = targets - origin
    L = np.linalg.norm(D, axis=1)
    t_max = 1.0 - OCCLUSION_TOLERANCE_M / np.maximum(L, 1e-12)
    blocked = np.zeros(len(D), dtype=bool)
    step = max(1, chunk_elems // max(len(tris), 1))
    for a in range(0, len(D), step):
        d = D[a:a + step]
        p = np.cross(d[:, None, :], e2[None, :, :])
        det = np.einsum("ntk,tk->nt", p, e1)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / det
            u = np.einsum("ntk,tk->nt", p, s) * inv
            v = (d @ q.T) * inv
            t = e2q[None, :] * inv
        hit = (np.abs(det) > 1e-12) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-9) & (t < t_max[a:a + step, None])
        blocked[a:a + step] = hit.any(axis=1)
    return blocked


def load_truth(path: Path) -> Truth:
    """The ground truth of a synthetic scene: ``path`` is the scene folder, its truth/ folder or truth.json."""
    path = Path(path)
    if path.is_dir():
        path = path / "truth.json" if (path / "truth.json").is_file() else path / "truth" / "truth.json"
    if not path.is_file():
        raise FxtexError(f"{path}: no synthetic-scene truth here")
    return Truth(path.parent, json.loads(path.read_text()))
