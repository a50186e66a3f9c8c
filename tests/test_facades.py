"""facades.py: planar regions, outward normals and texture frames of building meshes."""
import math

import numpy as np
import pytest
from buildings import LARGE_ORIGIN, box, flip_some, gable_house, invert, l_shape

from fxtex.errors import SceneError
from fxtex.scene.facades import (
    PLANE_DISTANCE_TOLERANCE_M,
    WALL_MAX_TILT_DEG,
    extract_facades,
    facade_kind,
    orient_faces,
    texture_frame,
)
from fxtex.scene.load import Building

TEXEL = 0.1
CASES = {
    "box": lambda o: box(o),
    "l_flat": lambda o: l_shape(o),
    "l_hipped": lambda o: l_shape(o, roof="hipped"),
    "l_hipped_no_floor": lambda o: l_shape(o, roof="hipped", floor=False),
    "gable": lambda o: gable_house(o),
    "gable_no_floor": lambda o: gable_house(o, floor=False),
}
ORIGINS = {"zero": (0.0, 0.0, 0.0), "projected": (LARGE_ORIGIN[0], LARGE_ORIGIN[1], 31.5)}


def kinds(facades):
    k = [f.kind for f in facades]
    return k.count("wall"), k.count("roof"), k.count("floor")


def same_facades(a, b):
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert (x.id, x.building, x.kind, x.size) == (y.id, y.building, y.kind, y.size)
        assert np.array_equal(x.triangles, y.triangles)
        for name in ("normal", "origin", "u_axis", "v_axis"):
            assert np.allclose(getattr(x, name), getattr(y, name), rtol=0, atol=1e-9), name
        assert x.area == pytest.approx(y.area, rel=1e-12)


def signed_volume(vertices, faces):
    v = vertices - vertices.min(axis=0)
    a, b, c = v[faces[:, 0]], v[faces[:, 1]], v[faces[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


@pytest.mark.parametrize("roof, walls, roofs", [("flat", 6, 1), ("hipped", 6, 6)])
@pytest.mark.parametrize("origin", ORIGINS.values(), ids=ORIGINS.keys())
def test_l_shape_gives_six_walls_and_its_roof_planes_not_one_polygon_per_triangle(roof, walls, roofs, origin):
    case = l_shape(origin, roof=roof)
    facades = extract_facades([case.building()], TEXEL)
    assert kinds(facades) == (walls, roofs, 1)
    assert len(case.faces) > len(facades)


@pytest.mark.parametrize("name", CASES)
@pytest.mark.parametrize("origin", ORIGINS.values(), ids=ORIGINS.keys())
def test_facade_areas_sum_to_the_true_areas(name, origin):
    case = CASES[name](origin)
    facades = extract_facades([case.building()], TEXEL)
    assert kinds(facades) == (case.walls, case.roofs, case.floors)
    for kind, true in (("wall", case.wall_area), ("roof", case.roof_area), ("floor", case.floor_area)):
        assert sum(f.area for f in facades if f.kind == kind) == pytest.approx(true, rel=1e-9, abs=1e-9)


@pytest.mark.parametrize("name", CASES)
@pytest.mark.parametrize("origin", ORIGINS.values(), ids=ORIGINS.keys())
def test_normals_point_out_of_the_building(name, origin):
    case = CASES[name](origin)
    facades = extract_facades([case.building(invert(case.faces))], TEXEL)
    poly_of = case.face_polygon
    for f in facades:
        p = case.polygons[poly_of[f.triangles[0]]]        # helper polygons are wound outward
        pts = case.vertices[list(p)] - case.vertices[p[0]]
        newell = np.cross(pts, np.roll(pts, -1, axis=0)).sum(axis=0)
        assert f.normal @ (newell / np.linalg.norm(newell)) > 1 - 1e-12
    if case.floors:                                       # closed: outward faces enclose + volume
        faces = orient_faces(case.building(invert(case.faces)))
        assert signed_volume(case.vertices, faces) == pytest.approx(case.volume, rel=1e-9)


@pytest.mark.parametrize("name", CASES)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_flipped_windings_give_the_same_facades(name, seed):
    case = CASES[name](ORIGINS["projected"])
    clean = extract_facades([case.building()], TEXEL)
    flipped = extract_facades([case.building(flip_some(case.faces, 0.1, seed))], TEXEL)
    inverted = extract_facades([case.building(invert(case.faces))], TEXEL)
    same_facades(clean, flipped)
    same_facades(clean, inverted)
    # the oriented faces themselves are identical, whatever the input winding
    assert np.array_equal(orient_faces(case.building()), orient_faces(case.building(invert(case.faces))))


@pytest.mark.parametrize("name", CASES)
def test_frames_are_right_handed_with_u_horizontal_and_v_up(name):
    for f in extract_facades([CASES[name](ORIGINS["projected"]).building()], TEXEL):
        u, v, n = f.u_axis, f.v_axis, f.normal
        assert np.allclose([u @ u, v @ v, n @ n], 1.0, atol=1e-12)
        assert np.allclose(np.cross(u, v), n, atol=1e-12)
        assert abs(u[2]) < 1e-12                           # u horizontal
        if abs(n[2]) > 0.999:
            assert np.allclose(u, [1.0, 0.0, 0.0])         # flat: u east (v north on roofs)
        elif f.kind in ("wall", "roof"):
            assert v[2] > 0                                # v up the facade
        if f.kind == "wall":
            assert np.allclose(v, [0.0, 0.0, 1.0], atol=1e-12)


def test_texture_frame_follows_the_documented_formula():
    n = np.array([0.0, -math.sin(math.radians(30)), math.cos(math.radians(30))])
    u, v = texture_frame(n)
    assert np.allclose(u, [1, 0, 0]) and np.allclose(v, np.cross(n, u)) and v[2] > 0
    u, v = texture_frame(np.array([0.0, 0.0, 1.0]))
    assert np.array_equal(u, [1.0, 0.0, 0.0]) and np.allclose(v, [0, 1, 0])
    u, v = texture_frame(np.array([0.0, 0.0, -1.0]))
    assert np.array_equal(u, [1.0, 0.0, 0.0]) and np.allclose(v, [0, -1, 0])


@pytest.mark.parametrize("name", CASES)
@pytest.mark.parametrize("origin", ORIGINS.values(), ids=ORIGINS.keys())
def test_texel_centres_lie_on_the_plane_inside_the_facade_extent(name, origin):
    case = CASES[name](origin)
    b = case.building()
    for f in extract_facades([b], TEXEL):
        w, h = f.size
        c = f.texel_centres()
        assert c.shape == (h, w, 3) and c.dtype == np.float64
        scale = np.abs(c).max()
        assert np.abs((c - f.origin) @ f.normal).max() <= 1e-9 * max(scale, 1.0)
        # the polygon's vertices lie in the texture rectangle: its left and bottom edges touch
        # the polygon (origin at min u, min v), the right and top edges are within one texel
        corners = b.vertices[np.unique(b.faces[f.triangles])]
        col, row = f.world_to_texel(corners).T
        assert col.min() == pytest.approx(0.0, abs=1e-6) and row.max() == pytest.approx(h, abs=1e-6)
        assert w - 1 - 1e-6 < col.max() <= w + 1e-6 and -1e-6 <= row.min() < 1 + 1e-6
        assert np.abs((corners - f.origin) @ f.normal).max() < PLANE_DISTANCE_TOLERANCE_M
        # world_to_texel inverts texel_centres: centres at (col + 0.5, row + 0.5)
        rows, cols = np.mgrid[0:h, 0:w]
        back = f.world_to_texel(c.reshape(-1, 3)).reshape(h, w, 2)
        assert np.allclose(back[..., 0], cols + 0.5, atol=1e-6)
        assert np.allclose(back[..., 1], rows + 0.5, atol=1e-6)


def test_texel_centre_of_row_zero_is_at_the_top():
    (f,) = [f for f in extract_facades([box().building()], TEXEL) if f.kind == "wall"][:1]
    c = f.texel_centres()
    assert c[0, 0, 2] > c[-1, 0, 2]
    assert c[0, 0] == pytest.approx(f.origin + 0.5 * TEXEL * f.u_axis + (f.height - 0.5) * TEXEL * f.v_axis)
    rel = f.texel_centres(relative_to=np.array([1.0, 2.0, 3.0]))
    assert np.allclose(rel, c - [1.0, 2.0, 3.0], atol=1e-9)


def test_sizes_are_whole_texels_of_the_extent():
    facades = extract_facades([box(LARGE_ORIGIN, size=(10.0, 6.0, 8.0)).building()], TEXEL)
    south = facades[0]
    assert south.kind == "wall" and south.size == (100, 80)            # exactly 10 m x 8 m
    assert np.allclose(south.origin, LARGE_ORIGIN, atol=1e-9)
    roof = [f for f in facades if f.kind == "roof"][0]
    assert roof.size == (100, 60)
    assert extract_facades([box(size=(10.05, 6.0, 8.0)).building()], TEXEL)[0].size == (101, 80)


def test_facade_ids_run_over_buildings_in_order_of_first_triangle():
    b0 = l_shape(ORIGINS["projected"], roof="hipped").building()
    b1 = box((LARGE_ORIGIN[0] + 100.0, LARGE_ORIGIN[1], 0.0)).building()
    facades = extract_facades([b0, b1], TEXEL)
    assert [f.id for f in facades] == list(range(len(facades)))
    assert [f.building for f in facades] == [0] * 13 + [1] * 6
    for bi in (0, 1):
        firsts = [int(f.triangles.min()) for f in facades if f.building == bi]
        assert firsts == sorted(firsts)
        tris = np.sort(np.concatenate([f.triangles for f in facades if f.building == bi]))
        assert np.array_equal(tris, np.arange(len([b0, b1][bi].faces)))   # every triangle once


def test_subdivided_wall_is_one_facade():
    # the south wall of a box split into 4 triangles around a centre vertex
    case = box()
    v = np.vstack([case.vertices, [5.0, 0.0, 4.0]])
    faces = [f for f in case.faces.tolist() if f not in ([0, 1, 5], [0, 5, 4])]
    faces += [[0, 1, 8], [1, 5, 8], [5, 4, 8], [4, 0, 8]]
    facades = extract_facades([Building("b", v, np.array(faces))], TEXEL)
    assert kinds(facades) == (4, 1, 1)
    south = [f for f in facades if f.normal[1] < -0.5][0]
    assert len(south.triangles) == 4 and south.area == pytest.approx(80.0)


def test_wall_kind_is_decided_by_tilt_from_horizontal():
    def n(tilt_deg):
        t = math.radians(tilt_deg)
        return np.array([math.cos(t), 0.0, math.sin(t)])
    assert facade_kind(n(WALL_MAX_TILT_DEG - 0.5)) == "wall"
    assert facade_kind(n(-(WALL_MAX_TILT_DEG - 0.5))) == "wall"
    assert facade_kind(n(WALL_MAX_TILT_DEG + 0.5)) == "roof"
    assert facade_kind(n(-(WALL_MAX_TILT_DEG + 0.5))) == "floor"


def test_polygon_outline_of_the_l_roof_has_its_six_corners():
    case = l_shape(ORIGINS["projected"])
    b = case.building(flip_some(case.faces, 0.3, 4))
    roof = [f for f in extract_facades([b], TEXEL) if f.kind == "roof"][0]
    (loop,) = roof.polygon_outline(b)
    assert len(loop) == 6
    assert {tuple(p) for p in loop.tolist()} == {tuple(p) for p in case.vertices[6:12].tolist()}
    p = loop - loop[0]
    assert 0.5 * np.cross(p, np.roll(p, -1, axis=0)).sum(axis=0) @ roof.normal == pytest.approx(256.0)


def test_degenerate_triangle_is_a_scene_error_naming_the_building():
    case = box()
    v = np.vstack([case.vertices, [20.0, 0.0, 0.0]])
    faces = np.vstack([case.faces, [[0, 1, 8]]])               # collinear: zero area
    with pytest.raises(SceneError, match="degenerate"):
        extract_facades([Building("b", v, faces, source="x.obj: object b")], TEXEL)


@pytest.mark.parametrize("bad", [0.0, -0.1, float("nan")])
def test_texel_size_must_be_positive(bad):
    with pytest.raises(ValueError, match="texel_size"):
        extract_facades([box().building()], bad)


# ---- vectorised region growing and masks (issue 9, point 7) against the seed-by-seed reference


def _regions_one_seed_at_a_time(local, faces, t1, t2):
    """The definition of facades.planar_regions, triangle by triangle (the reference)."""
    from collections import deque

    from fxtex.scene.facades import PLANE_ANGLE_TOLERANCE_DEG, triangle_vector_areas

    m = len(faces)
    vec = triangle_vector_areas(local, faces)
    normal = vec / np.linalg.norm(vec, axis=1)[:, None]
    centroid = local[faces].mean(axis=1)
    nbrs = [[] for _ in range(m)]
    for a, b in zip(t1.tolist(), t2.tolist()):
        nbrs[a].append(b)
        nbrs[b].append(a)
    cos_tol = math.cos(math.radians(PLANE_ANGLE_TOLERANCE_DEG))
    label = np.full(m, -1, np.int64)
    n = 0
    for seed in range(m):
        if label[seed] >= 0:
            continue
        ns = normal[seed]
        d0 = float(centroid[seed] @ ns)
        label[seed] = n
        queue = deque([seed])
        while queue:
            for u in nbrs[queue.popleft()]:
                if label[u] < 0 and normal[u] @ ns > cos_tol and \
                        np.abs(local[faces[u]] @ ns - d0).max() < PLANE_DISTANCE_TOLERANCE_M:
                    label[u] = n
                    queue.append(u)
        n += 1
    return label


def _dome(rings=24, segments=40, radius=12.0):
    """A lat-long dome (rings x segments quads, apex fan): curved, so regions chain and overlap."""
    phi = np.arange(rings) / rings * (math.pi / 2)
    th = 2 * math.pi * np.arange(segments) / segments
    v = np.column_stack([(radius * np.cos(phi)[:, None] * np.cos(th)).ravel(),
                         (radius * np.cos(phi)[:, None] * np.sin(th)).ravel(),
                         (radius * 0.5 * np.sin(phi)[:, None] * np.ones(segments)).ravel()])
    k, k2 = np.arange(segments), (np.arange(segments) + 1) % segments
    f = []
    for r in range(rings - 1):
        a, b = r * segments + k, r * segments + k2
        f += [np.column_stack([a, b, b + segments]), np.column_stack([a, b + segments, a + segments])]
    last = (rings - 1) * segments
    f.append(np.column_stack([last + k, last + k2, np.full(segments, len(v))]))
    v = np.vstack([v, [[0.0, 0.0, radius * 0.5]]]) + np.array([LARGE_ORIGIN[0], LARGE_ORIGIN[1], 31.5])
    return Building("dome", v, np.concatenate(f).astype(np.int64), "dome")


@pytest.mark.parametrize("rings, segments", [(24, 40), (60, 240), (9, 370)])
def test_planar_regions_equal_the_seed_by_seed_definition_on_a_curved_dome(rings, segments):
    from fxtex.scene.facades import planar_regions
    from fxtex.scene.topology import orient_patches

    faces, local, (t1, t2) = orient_patches(_dome(rings, segments))
    got = planar_regions(local, faces, t1, t2)
    want = _regions_one_seed_at_a_time(local, faces, t1, t2)
    assert got.max() > 10 and np.array_equal(got, want)


@pytest.mark.parametrize("name", CASES)
def test_texel_masks_equal_the_per_facade_masks(name):
    from fxtex.pipeline import texel_mask
    from fxtex.scene.facades import texel_masks

    buildings = [CASES[name](ORIGINS["projected"]).building(), _dome(12, 30)]
    facades = extract_facades(buildings, TEXEL)
    oriented = [orient_faces(b) for b in buildings]
    got = texel_masks(facades, [b.vertices for b in buildings], oriented)
    for f, mask in zip(facades, got):
        assert np.array_equal(mask, texel_mask(f, buildings[f.building].vertices, oriented[f.building])), f.id
    assert sum(m.sum() for m in got) > 0
