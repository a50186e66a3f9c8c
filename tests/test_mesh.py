"""formats/mesh.py: our OBJ reader (exact float64, file:line errors) and the trimesh formats."""

import re

import numpy as np
import pytest
from buildings import LARGE_ORIGIN, box, l_shape, obj_text

from fxtex.errors import SceneError
from fxtex.scene.formats.mesh import read_buildings


def write(tmp_path, text, name="b.obj"):
    p = tmp_path / name
    p.write_text(text)
    return p


TRI = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"


def test_obj_coordinates_are_bit_identical_to_the_text(tmp_path):
    texts = ["500123.456789012345", "4400000.123456789012", "37.000000000000001", "-0.1", "1e-3",
             "4400000.1", "499999.99999999994", "0.30000000000000004", "1E2"]
    lines = [f"v {texts[i % len(texts)]} {texts[(i + 1) % len(texts)]} {texts[(i + 2) % len(texts)]}"
             for i in range(len(texts))]
    faces = [f"f {i + 1} {i + 2} {i + 3}" for i in range(0, len(texts) - 2)]
    (b,) = read_buildings(write(tmp_path, "o x\n" + "\n".join(lines + faces) + "\n"))
    expected = np.array([[float(t) for t in line.split()[1:]] for line in lines])
    used = np.unique(b.faces)
    assert b.vertices.dtype == np.float64
    assert b.vertices.tobytes() == expected[used].tobytes()
    assert b.vertices[0, 0] == float("500123.456789012345")


def test_obj_extra_vertex_fields_are_ignored(tmp_path):
    (b,) = read_buildings(write(tmp_path, "v 0 0 0 1.0\nv 1 0 0 0.5 0.5 0.5\nv 0 1 0\nf 1 2 3\n"))
    assert b.vertices.tolist() == [[0, 0, 0], [1, 0, 0], [0, 1, 0]]


def test_obj_negative_indices_mean_the_same_as_positive(tmp_path):
    pos = read_buildings(write(tmp_path, TRI + "v 1 1 0\nf 1 2 4\nf 1 4 3\n", "p.obj"))
    neg = read_buildings(write(tmp_path, TRI + "f -3 -2 -1\nv 1 1 0\nf -4 -1 -2\n", "n.obj"))
    # -3 -2 -1 right after three vertices is the first triangle; after the 4th vertex, -4 -1 -2 = 1 4 3
    assert neg[0].faces.tolist() == [[0, 1, 2], [0, 3, 2]]
    assert pos[0].faces.tolist() == [[0, 1, 3], [0, 3, 2]]


@pytest.mark.parametrize("face", ["f 1 2 3", "f 1/1 2/2 3/3", "f 1/1/1 2/2/2 3/3/3", "f 1//1 2//2 3//3"])
def test_obj_all_face_index_forms_read_the_vertex_index(tmp_path, face):
    text = TRI + "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\n" + face + "\n"
    (b,) = read_buildings(write(tmp_path, text))
    assert b.faces.tolist() == [[0, 1, 2]]


def test_obj_ngons_are_fan_triangulated_and_keep_their_line(tmp_path):
    text = ("# a header\n"
            "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1.5 0\nv 0 1 0\n"
            "\n"
            "f 1 2 3 4 5\n"          # line 8: convex pentagon -> 3 triangles
            "f 1 2 3\n")             # line 9
    (b,) = read_buildings(write(tmp_path, text))
    assert b.faces.tolist() == [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 1, 2]]
    assert b.face_lines.tolist() == [8, 8, 8, 9]


def test_obj_concave_polygon_is_triangulated_without_folding(tmp_path):
    # the L-shaped roof outline, started at the corner (20, 0) from which a fan would fold over
    corners = [(20, 0), (20, 8), (8, 8), (8, 20), (0, 20), (0, 0)]
    text = "".join(f"v {x} {y} 5\n" for x, y in corners) + "f 1 2 3 4 5 6\n"
    (b,) = read_buildings(write(tmp_path, text))
    v = b.vertices[b.faces]
    cross = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    assert len(b.faces) == 4
    assert (cross[:, 2] > 0).all()                       # no triangle wound backwards (folded)
    assert 0.5 * cross[:, 2].sum() == pytest.approx(256.0)


def test_obj_collinear_polygon_corner_leaves_no_zero_area_triangle(tmp_path):
    # a wall quad with an extra corner in the middle of its top edge (a T-junction vertex)
    text = "v 0 0 0\nv 4 0 0\nv 4 0 3\nv 2 0 3\nv 0 0 3\nf 1 2 3 4 5\n"
    (b,) = read_buildings(write(tmp_path, text))
    v = b.vertices[b.faces]
    area = 0.5 * np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1)
    assert area.min() > 1e-3 and area.sum() == pytest.approx(12.0)
    assert len(b.vertices) == 5


def test_obj_o_statements_start_buildings_named_after_them(tmp_path):
    text = obj_text([box(), box(origin=(20.0, 0.0, 0.0)), box(origin=(40.0, 0.0, 0.0))], ["a", "b", "a"])
    bs = read_buildings(write(tmp_path, text))
    assert [b.name for b in bs] == ["a", "b", "a"]
    assert all(len(b.vertices) == 8 and len(b.faces) == 12 for b in bs)
    assert bs[1].vertices[:, 0].min() == 20.0
    assert "object b" in bs[1].source and "b.obj" in bs[1].source


def test_obj_g_groups_when_there_is_no_o_and_ignored_inside_objects(tmp_path):
    text = obj_text([box(), box(origin=(20.0, 0.0, 0.0))], ["a", "b"])
    as_g = text.replace("o ", "g ")
    assert [b.name for b in read_buildings(write(tmp_path, as_g, "g.obj"))] == ["a", "b"]
    # g inside o (e.g. wall/roof groups of one object) does not split the object
    lines = text.splitlines()
    with_sub = "\n".join(lines[:9] + ["g walls"] + lines[9:13] + ["g roof"] + lines[13:]) + "\n"
    bs = read_buildings(write(tmp_path, with_sub, "og.obj"))
    assert [b.name for b in bs] == ["a", "b"] and len(bs[0].faces) == 12


def test_obj_without_groups_gives_one_building_per_connected_component(tmp_path):
    text = obj_text([box(origin=(30.0, 0.0, 0.0)), box(), l_shape(origin=(0.0, 50.0, 0.0))])
    text = "\n".join(line for line in text.splitlines() if not line.startswith("o ")) + "\n"
    bs = read_buildings(write(tmp_path, text, "city.obj"))
    assert [b.name for b in bs] == ["city_0", "city_1", "city_2"]       # order of first face
    assert [len(b.faces) for b in bs] == [12, 12, len(l_shape().faces)]
    assert bs[0].vertices[:, 0].min() == 30.0


def test_obj_building_holds_only_its_vertices_in_input_order(tmp_path):
    text = TRI + "v 9 9 9\nv 5 0 0\nv 6 0 0\nv 5 1 0\no second\nf 5 6 7\no first\nf 3 1 2\n"
    second, first = read_buildings(write(tmp_path, text))
    assert second.vertices.tolist() == [[5, 0, 0], [6, 0, 0], [5, 1, 0]]
    assert first.vertices.tolist() == [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    assert first.faces.tolist() == [[2, 0, 1]]


def test_obj_ignores_statements_without_geometry(tmp_path):
    text = ("mtllib m.mtl\r\n# comment\r\n\r\nv 0 0 0 # inline comment\r\nv 1 0 0\r\nv 0 1 0\r\n"
            "vt 0 0\r\nvn 0 0 1\r\nusemtl wall\r\ns off\r\nl 1 2\r\nvp 0.5\r\nf 1 2 3\r\n")
    (b,) = read_buildings(write(tmp_path, text))
    assert b.faces.tolist() == [[0, 1, 2]] and b.face_lines.tolist() == [13]


@pytest.mark.parametrize("body, line, words", [
    ("v 0 0 x\n", 4, "malformed"),
    ("v 0 0 1_0\n", 4, "malformed"),
    ("v 0 0 nan\n", 4, "malformed"),
    ("v 0 0\n", 4, "malformed vertex"),
    ("f 1 2 9\n", 4, "out of range"),
    ("f 1 2 -4\n", 4, "out of range"),
    ("f 0 1 2\n", 4, "out of range"),
    ("f 1 a 3\n", 4, "malformed face index"),
    ("f 1//1 /2 3\n", 4, "malformed face index"),
    ("f 1 2\n", 4, "face with 2 vertices"),
    ("v 2 0 0\nf 1 2 4\n", 5, "degenerate (zero-area) face"),            # collinear triangle
    ("v 1 0 0\nf 1 2 4\n", 5, "degenerate (zero-area) face"),            # repeated vertex
    ("v 2 0 0\nv 3 0 0\nf 1 2 4 5\n", 6, "degenerate (zero-area) face"),  # collinear quad
])
def test_obj_bad_input_names_file_and_line(tmp_path, body, line, words):
    p = write(tmp_path, TRI + body, "bad.obj")
    with pytest.raises(SceneError) as e:
        read_buildings(p)
    assert f"{p}:{line}:" in str(e.value) and words in str(e.value)


def test_obj_bad_face_after_good_faces_reports_its_own_line(tmp_path):
    text = TRI + "f 1 2 3\n" * 5 + "f 1 2 3 12\n" + "f 1 2 3\n"
    p = write(tmp_path, text, "late.obj")
    with pytest.raises(SceneError, match=r"late\.obj:9: vertex index 12 out of range"):
        read_buildings(p)


def test_obj_without_faces_is_an_error(tmp_path):
    p = write(tmp_path, TRI + "vt 0 0\n", "empty.obj")
    with pytest.raises(SceneError, match=r"empty\.obj:4: no faces"):
        read_buildings(p)


def test_missing_file_and_unknown_extension_name_the_file(tmp_path):
    with pytest.raises(SceneError, match="nothere.obj"):
        read_buildings(tmp_path / "nothere.obj")
    p = write(tmp_path, TRI + "f 1 2 3\n", "model.stl")
    with pytest.raises(SceneError, match=r"model\.stl.*unknown"):
        read_buildings(p)


def test_many_buildings_keep_their_names_order_and_exact_coordinates(tmp_path):
    """(benchmarks/mesh.py times a 1e6-line file; this checks what such a file must give.)"""
    cases = [box(origin=(LARGE_ORIGIN[0] + 20.5 * i, LARGE_ORIGIN[1], 0.0)) for i in range(3000)]
    p = write(tmp_path, obj_text(cases, [f"b{i}" for i in range(len(cases))]), "big.obj")
    bs = read_buildings(p)
    assert [b.name for b in bs] == [f"b{i}" for i in range(len(cases))]
    assert bs[-1].vertices[0, 0] == LARGE_ORIGIN[0] + 20.5 * 2999


# ----------------------------------------------------------------------------- trimesh formats

def _two_boxes():
    return box(size=(4.0, 2.0, 3.0)), box(origin=(10.0, 0.5, 0.25), size=(2.0, 2.0, 2.0))


def test_ply_written_by_trimesh_round_trips_one_building_per_component(tmp_path):
    import trimesh
    a, b = _two_boxes()
    v = np.vstack([a.vertices, b.vertices])
    f = np.vstack([a.faces, b.faces + len(a.vertices)])
    p = tmp_path / "city.ply"
    trimesh.Trimesh(v, f, process=False).export(p)
    bs = read_buildings(p)
    assert [x.name for x in bs] == ["city_0", "city_1"]
    for x, case in zip(bs, (a, b)):
        assert x.vertices.dtype == np.float64 and x.faces.dtype == np.int64
        assert np.array_equal(x.vertices, case.vertices)     # values exact in float32 here
        assert np.array_equal(x.faces, case.faces)


def test_glb_written_by_trimesh_round_trips_one_building_per_geometry(tmp_path):
    import trimesh
    scene = trimesh.Scene()
    cases = _two_boxes()
    for name, case in zip(("a", "b"), cases):
        scene.add_geometry(trimesh.Trimesh(case.vertices, case.faces, process=False),
                           node_name=name, geom_name=name)
    p = tmp_path / "city.glb"
    scene.export(p)
    bs = read_buildings(p)
    assert [x.name for x in bs] == ["a", "b"]
    for x, case in zip(bs, cases):
        assert np.array_equal(x.vertices, case.vertices) and np.array_equal(x.faces, case.faces)


def test_glb_scene_gives_one_building_per_node_with_its_transform(tmp_path):
    import trimesh
    a = box(size=(4.0, 2.0, 3.0))
    scene = trimesh.Scene()
    mesh = trimesh.Trimesh(a.vertices, a.faces, process=False)
    scene.add_geometry(mesh, node_name="house_a", geom_name="house")
    shift = np.array([500000.0, 4400000.0, 30.0])
    scene.add_geometry(mesh, node_name="house_b", geom_name="house",
                       transform=trimesh.transformations.translation_matrix(shift))
    p = tmp_path / "scene.glb"
    scene.export(p)
    bs = read_buildings(p)
    assert sorted(b.name for b in bs) == ["house_a", "house_b"]
    by = {b.name: b for b in bs}
    assert np.array_equal(by["house_a"].vertices, a.vertices)
    assert np.array_equal(by["house_b"].vertices, a.vertices + shift)   # float64 transform


def test_ply_degenerate_face_names_file_and_face(tmp_path):
    import trimesh
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0]], dtype=np.float64)
    f = np.array([[0, 1, 2], [0, 1, 3]])
    p = tmp_path / "flat.ply"
    trimesh.Trimesh(v, f, process=False).export(p)
    with pytest.raises(SceneError, match=r"flat\.ply.*face 1: degenerate \(zero-area\) face"):
        read_buildings(p)


def test_unreadable_ply_is_a_scene_error(tmp_path):
    p = write(tmp_path, "ply\nformat nonsense\n", "broken.ply")
    with pytest.raises(SceneError, match="broken.ply"):
        read_buildings(p)


def test_obj_of_a_helper_building_reads_back_its_exact_arrays(tmp_path):
    case = l_shape(LARGE_ORIGIN, roof="hipped")
    shifted = case.vertices + [0.123456789012, 0.987654321098, 0.0]
    text = "o house\n" + "".join(f"v {x!r} {y!r} {z!r}\n" for x, y, z in shifted.tolist())
    text += "".join("f " + " ".join(str(i + 1) for i in p) + "\n" for p in case.polygons)
    (b,) = read_buildings(write(tmp_path, text))
    assert b.vertices.tobytes() == shifted.tobytes()
    walls_and_roofs = case.face_polygon < len(case.polygons) - 1
    assert np.array_equal(b.faces[:walls_and_roofs.sum()], case.faces[walls_and_roofs])   # convex: fans
    assert np.array_equal(b.face_lines, case.face_polygon + 2 + len(shifted))
    v = b.vertices[b.faces[~walls_and_roofs]] - b.vertices.min(axis=0)      # the concave L floor
    cross = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    assert (cross[:, 2] < 0).all() and -0.5 * cross[:, 2].sum() == pytest.approx(256.0)


def test_obj_with_a_utf8_bom_reads_its_first_vertex(tmp_path):
    from scenefiles import box, obj_text

    text = obj_text([("b1", *box(0.0, 0.0, 0.0, 1.0, 1.0, 1.0))]).replace("o b1\n", "")   # first line: a vertex
    plain, bom = tmp_path / "plain.obj", tmp_path / "bom.obj"
    plain.write_text(text)
    bom.write_bytes(b"\xef\xbb\xbf" + text.encode())
    (a,), (b,) = read_buildings(plain), read_buildings(bom)
    np.testing.assert_array_equal(a.vertices, b.vertices)
    np.testing.assert_array_equal(a.faces, b.faces)


_LAYOUTS = ("# header\nmtllib m.mtl\no Münster 1\nv 0 0 0\nv 1 0 0\n"
            "v 1 1 0.1000000000000000055511151231257827021181583404541015625\nv 0 1 1e-3\nvt 0 0\nvn 0 0 1\n"
            "usemtl a\nf 1/1/1 2/1/1 3/1/1 4/1/1\ng grp\nf -4//1 -3//1 -2//1\ns off\no\nv\t5 5 5\t\n"
            "v 6 5 5  \nv 6 6 5\nf 5 6 7\n\n\nf +5 0006 7   ")


@pytest.mark.parametrize("text", [_LAYOUTS, _LAYOUTS.replace("\n", "\r\n"),
                                  "v 500000.123456789012 4400000.000000001 -0.5\nv 1e5 2E-3 .5\nv 5. +3 -0\nf 1 2 3\n"])
def test_bulk_obj_scan_equals_the_line_by_line_scan_bit_for_bit(tmp_path, text):
    from fxtex.scene.formats.mesh import _scan_obj, _scan_obj_fast

    path = write(tmp_path, text)
    text = path.read_text(encoding="utf-8-sig")
    fast, slow = _scan_obj_fast(path, text), _scan_obj(path, text)
    assert fast is not None                        # the usual layout takes the bulk path
    for a, b in zip(fast, slow):
        if isinstance(a, np.ndarray):
            assert a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
        else:
            assert a == b


@pytest.mark.parametrize("line,expect", [
    ("f 1 2 3 /4", "b.obj:4: malformed face index ''"),
    ("f 1 2 3 # c\nf 1 2 0", "b.obj:5: vertex index 0 out of range"),
    ("f 1 2 99999999999999999999", "b.obj:4: malformed face index '99999999999999999999'"),
    ("f 1 2 3.0", "b.obj:4: malformed face index '3.0'"),
    ("f 1 2", "b.obj:4: face with 2 vertices"),
    ("f 1 2 3\nf", "b.obj:5: face with 0 vertices"),
    ("v 1 2 3 4\nv 5 6\nf 1 2 3", "b.obj:5: malformed vertex 'v 5 6'"),    # 6 numbers on 2 lines
])
def test_statements_the_bulk_scan_leaves_are_named_by_line(tmp_path, line, expect):
    path = write(tmp_path, "v 0 0 0\nv 1 0 0\nv 1 1 0\n" + line + "\n")
    with pytest.raises(SceneError, match="^" + re.escape(f"{tmp_path}/{expect}")):
        read_buildings(path)
