"""Ray casting a glTF model as trimesh loads it, for the tests that check what a viewer shows
(tests/test_holes.py, tests/test_encoding.py). Coordinates in the file's frame (glTF: Y up)."""
import numpy as np


def ray_hits(origins, directions, triangles):
    """Every (ray, triangle) hit, Moller-Trumbore over all pairs: (ray index, triangle index,
    distance, (k, 3) barycentric weights)."""
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    e1, e2 = b - a, c - a
    p = np.cross(directions[:, None], e2[None])                           # (rays, tris, 3)
    det = np.einsum("rtk,tk->rt", p, e1)
    ok = np.abs(det) > 1e-12
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = origins[:, None] - a[None]
    u = np.einsum("rtk,rtk->rt", s, p) * inv
    q = np.cross(s, e1[None])
    v = np.einsum("rtk,rk->rt", q, directions) * inv
    t = np.einsum("rtk,tk->rt", q, e2) * inv
    hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-6)
    r, k = np.nonzero(hit)
    return r, k, t[r, k], np.column_stack([1 - u[r, k] - v[r, k], u[r, k], v[r, k]])


def texels_hit(mesh, tri, bary, img: np.ndarray) -> np.ndarray:
    """The texel of ``img`` (h, w, c) nearest to each hit's texture coordinate: hits given as
    triangle indices ``tri`` of the trimesh ``mesh`` and (k, 3) barycentric weights ``bary``."""
    uv = np.einsum("ij,ijk->ik", bary, mesh.visual.uv[mesh.faces[tri]])
    h, w = img.shape[:2]
    col = np.clip((uv[:, 0] * w).astype(int), 0, w - 1)
    row = np.clip(((1.0 - uv[:, 1]) * h).astype(int), 0, h - 1)     # trimesh flips v on load
    return img[row, col]
