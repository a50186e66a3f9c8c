"""The synthetic scene maker (the package fxtex/synth/), the project's test oracle.

The photographer is checked here without fxtex.camera: the camera model is rebuilt from the written
files (calibration XML, OPK export) with conventions.md §4/§5 written out again in this file, and
the photos must show the true texture where cv2.projectPoints puts the faces."""
from __future__ import annotations

import argparse
import ast
import math
import subprocess
import sys
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")

from fxtex.cli import commands as cli_commands  # noqa: E402
from fxtex.errors import FxtexError, OutputError  # noqa: E402
from fxtex.synth import SynthSpec, load_truth, photographer, scene_files, write_synthetic_scene  # noqa: E402
from fxtex.synth import city as synth_city  # noqa: E402

TINY = SynthSpec(n_buildings=4, width=480, height=360, gsd_m=0.25, truth_texel_m=0.05, photos_per_direction=2, seed=5)


@pytest.fixture(scope="module")
def scene(tmp_path_factory) -> Path:
    out = write_synthetic_scene(tmp_path_factory.mktemp("synth") / "tiny", TINY)
    from fxtex.gl.context import GLContext

    ctx = GLContext.shared().ctx
    assert ctx.error == "GL_NO_ERROR"
    rb = ctx.renderbuffer((4, 4))                  # the context stays usable: no released framebuffer left bound
    fb = ctx.framebuffer([rb])
    fb.release()
    rb.release()
    assert ctx.error == "GL_NO_ERROR"
    return out


@pytest.fixture(scope="module")
def truth(scene):
    return load_truth(scene)


# ---- independent camera model (conventions.md §4 and §5, written again) -------------------------
def m_from_opk(omega, phi, kappa):
    o, p, k = np.radians([omega, phi, kappa])
    rx = np.array([[1, 0, 0], [0, np.cos(o), -np.sin(o)], [0, np.sin(o), np.cos(o)]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rz = np.array([[np.cos(k), -np.sin(k), 0], [np.sin(k), np.cos(k), 0], [0, 0, 1]])
    return (rx @ ry @ rz).T


def read_calibration(path: Path) -> dict:
    root = ET.parse(path).getroot()
    assert root.tag == "calibration"
    assert root.find("projection").text == "frame"
    c = {k: 0.0 for k in ("cx", "cy", "b1", "b2", "k1", "k2", "k3", "k4", "p1", "p2", "p3", "p4")}
    for child in root:
        if child.tag not in ("projection", "date"):
            c[child.tag] = float(child.text)
    c["width"], c["height"] = int(c["width"]), int(c["height"])
    return c


def read_exterior(path: Path) -> dict[str, tuple[np.ndarray, tuple, np.ndarray]]:
    lines = path.read_text().splitlines()
    assert lines[0].startswith("# Cameras (") and lines[1].startswith("# PhotoID, X, Y, Z, Omega, Phi, Kappa, r11")
    out = {}
    for line in lines[2:]:
        f = line.split("\t")
        assert len(f) == 16, line
        out[f[0]] = (np.array(f[1:4], float), tuple(float(x) for x in f[4:7]), np.array(f[7:], float).reshape(3, 3))
    return out


def cv_project(points, C, M, cal, origin):
    """cv2.projectPoints with the §5 mapping -> Metashape pixels; NaN behind the camera."""
    R_cv = np.diag([1.0, -1.0, -1.0]) @ M
    K = np.array([[cal["f"] + cal["b1"], 0, cal["width"] / 2 + cal["cx"] - 0.5], [0, cal["f"], cal["height"] / 2 + cal["cy"] - 0.5], [0, 0, 1]])
    dist = np.array([cal["k1"], cal["k2"], cal["p2"], cal["p1"], cal["k3"]])
    uv, _ = cv2.projectPoints(points - origin, cv2.Rodrigues(R_cv)[0], -R_cv @ (C - origin), K, dist)
    uv = uv.reshape(-1, 2) + 0.5
    uv[(points - C) @ R_cv[2] <= 0] = np.nan
    return uv


def bilinear(img, u, v):
    """Photo colour at Metashape pixel (u, v) (pixel centres at +0.5)."""
    x, y = u - 0.5, v - 0.5
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    fx, fy = (x - x0)[:, None], (y - y0)[:, None]
    h, w = img.shape[:2]
    x0, y0 = np.clip(x0, 0, w - 2), np.clip(y0, 0, h - 2)
    im = img.astype(float)
    return (im[y0, x0] * (1 - fx) + im[y0, x0 + 1] * fx) * (1 - fy) + (im[y0 + 1, x0] * (1 - fx) + im[y0 + 1, x0 + 1] * fx) * fy


# ---- files ------------------------------------------------------------------------------------
def test_scene_files_parse(scene, truth):
    toml = tomllib.loads((scene / "scene.toml").read_text())
    assert set(toml) == {"buildings", "sensors", "exterior", "bake"}
    assert toml["buildings"]["path"] == "buildings.obj" and toml["exterior"]["path"] == "exterior.txt"
    assert toml["sensors"] == [{"calibration": "calibration.xml", "images": "images/*.jpg"}]
    assert 0.05 <= toml["bake"]["texel_size"] <= 0.5
    cal = read_calibration(scene / "calibration.xml")
    assert (cal["width"], cal["height"]) == (TINY.width, TINY.height)
    assert cal["k1"] == TINY.k1 and cal["p1"] == TINY.p1 and cal["b1"] == TINY.b1 and cal["cx"] == TINY.cx
    ext = read_exterior(scene / "exterior.txt")
    images = sorted((scene / "images").glob("*.jpg"))
    assert sorted(ext) == sorted(p.stem for p in images) and len(images) == TINY.n_photos
    for p in images:
        assert cv2.imread(str(p)).shape == (TINY.height, TINY.width, 3)
    assert (scene / "truth" / "truth.json").is_file()
    assert all((scene / "truth" / f.png).is_file() for f in truth.faces)


def test_angles_rebuild_written_matrix_and_match_true_pose(scene, truth):
    for label, (C, opk, M) in read_exterior(scene / "exterior.txt").items():
        assert np.abs(m_from_opk(*opk) - M).max() < 1e-9
        assert np.abs(M @ M.T - np.eye(3)).max() < 1e-12
        assert -M[2, 2] < -0.5                        # oblique, looking down (pitfall P12)
        off_nadir = math.degrees(math.acos(M[2, 2]))
        assert 38 < off_nadir < 52
        cam = truth.camera(label)
        assert np.abs(cam.rotation - M).max() < 1e-15 and np.array_equal(cam.position, C)


def test_obj_is_exact_closed_and_has_real_data_quirks(scene, truth):
    text = (scene / "buildings.obj").read_text().splitlines()
    names = [line[2:] for line in text if line.startswith("o ")]
    assert names == [f"building_{i:03d}" for i in range(TINY.n_buildings)]
    V = np.array([[float(x) for x in line.split()[1:]] for line in text if line.startswith("v ")])
    assert 4e5 < V[:, 0].min() and 4.3e6 < V[:, 1].min() and 45 < V[:, 2].min()
    exact = {tuple(v) for v in V}
    assert all(tuple(q) in exact for f in truth.faces for q in f.polygon)   # repr round trip, bit for bit
    faces = [[int(i) - 1 for i in line.split()[1:]] for line in text if line.startswith("f ")]
    sizes = {len(f) for f in faces}
    assert 3 in sizes and 4 in sizes and max(sizes) >= 5                      # triangles, quads, n-gons
    # closed: every undirected edge is used by exactly two polygons
    edges = {}
    for f in faces:
        for a, b in zip(f, f[1:] + f[:1]):
            key = (min(a, b), max(a, b))
            edges[key] = edges.get(key, 0) + 1
    assert set(edges.values()) == {2}
    # the winding written on each truth face's line is outward unless the truth says it is flipped
    data = {f["id"]: f for f in truth.data["faces"]}
    flipped = 0
    for f in truth.faces:
        line = text[data[f.id]["obj_line"] - 1].split()[1:]
        P = V[[int(i) - 1 for i in line]]
        n = np.cross(P[1] - P[0], P[2] - P[0])
        outward = n @ f.normal > 0
        assert outward != data[f.id]["flipped_in_obj"]
        flipped += data[f.id]["flipped_in_obj"]
    n_polys = len(truth.faces) + TINY.n_buildings   # + floors
    assert 1 <= flipped and sum(1 for f in truth.data["faces"] if f["flipped_in_obj"]) <= 0.2 * n_polys + 1


def test_buildings_cover_the_required_shapes_and_heights(truth):
    shapes = {b["shape"] for b in truth.data["buildings"]}
    assert shapes == {"flat", "gable", "hip", "L"}
    heights = [b["top_z"] - b["ground_z"] for b in truth.data["buildings"]]
    assert 8 <= min(heights) and max(heights) <= 46 and max(heights) >= 30
    assert {f.kind for f in truth.faces} == {"wall", "roof"}


def test_every_wall_is_seen_by_two_photos(truth):
    for f in truth.data["faces"]:
        if f["kind"] == "wall":
            assert len(f["seen_by"]) >= 2, (f["building"], f["id"], f["seen_by"])


# ---- the photographer, checked with cv2.projectPoints -----------------------------------------
def test_photos_show_the_true_texture_where_opencv_projects_it(scene, truth):
    cal = read_calibration(scene / "calibration.xml")
    ext = read_exterior(scene / "exterior.txt")
    origin = np.round(np.mean([f.polygon.mean(axis=0) for f in truth.faces], axis=0))
    P, N = [], []
    for f in truth.faces:
        pts = truth.interior_points(f.id, 0.29, inset_m=0.4)
        P.append(pts)
        N.append(np.broadcast_to(f.normal, pts.shape))
    P, N = np.concatenate(P), np.concatenate(N)
    for label, (C, _, M) in ext.items():
        photo = cv2.cvtColor(cv2.imread(str(scene / "images" / f"{label}.jpg")), cv2.COLOR_BGR2RGB)
        vis = truth.visible(P, label, N)
        assert vis.sum() > 2000, label
        p, n = P[vis], N[vis]
        uv = cv_project(p, C, M, cal, origin)
        assert np.allclose(uv, truth.project(p, label), atol=1e-6)
        # polygon corners seen in the photo (pulled 0.6 m towards the face centre, so that a
        # 3x3 pixel patch stays on the face) project into the frame and show the face's colour
        corners, cn = [], []
        for f in truth.faces:
            c = f.polygon + 0.6 * (f.polygon.mean(axis=0) - f.polygon) / np.linalg.norm(f.polygon.mean(axis=0) - f.polygon, axis=1)[:, None]
            corners.append(c)
            cn.append(np.broadcast_to(f.normal, c.shape))
        corners, cn = np.concatenate(corners), np.concatenate(cn)
        seen = truth.visible(corners, label, cn)
        assert seen.sum() >= 8, label
        cuv = cv_project(corners[seen], C, M, cal, origin)
        assert np.all((cuv >= 0) & (cuv <= [cal["width"], cal["height"]]))
        gsd = float(np.median(np.linalg.norm(p - C, axis=1))) / cal["f"]
        ref = truth.sample_lowpass(p, n, 0.5 * gsd)
        got = bilinear(photo, uv[:, 0], uv[:, 1])
        r0 = np.corrcoef(got.ravel(), ref.ravel())[0, 1]
        assert r0 > 0.8, (label, r0)
        assert np.median(np.abs(got - ref)) < 10, label
        # the mean colour of a 3x3 pixel patch agrees with the true texture blurred to that size,
        # at the corners and at points well inside the faces
        sel = np.linspace(0, len(p) - 1, 40).astype(int)
        for pts, nrm, puv in ((corners[seen], cn[seen], cuv), (p[sel], n[sel], uv[sel])):
            ok = np.all((puv >= 1.5) & (puv <= [cal["width"] - 1.5, cal["height"] - 1.5]), axis=1)
            pts, nrm, puv = pts[ok], nrm[ok], puv[ok]
            patch = np.array([photo[int(v) - 1:int(v) + 2, int(u) - 1:int(u) + 2].reshape(-1, 3).mean(axis=0) for u, v in puv])
            ref_patch = truth.sample_lowpass(pts, nrm, 1.2 * gsd)
            assert np.median(np.abs(patch - ref_patch)) < 15, label
        # registration: shifting by one pixel makes the agreement clearly worse, and so does half a
        # pixel (the size of the OpenCV / Metashape pixel-origin slip, conventions.md P5)
        for du, dv, margin in ((1, 0, 0.02), (-1, 0, 0.02), (0, 1, 0.02), (0, -1, 0.02), (0.5, 0.5, 0.005), (-0.5, -0.5, 0.005),
                               (0.5, 0, 0.003), (-0.5, 0, 0.003), (0, 0.5, 0.003), (0, -0.5, 0.003)):
            r = np.corrcoef(bilinear(photo, uv[:, 0] + du, uv[:, 1] + dv).ravel(), ref.ravel())[0, 1]
            assert r < r0 - margin, (label, du, dv, r, r0)


# ---- truth ------------------------------------------------------------------------------------
def test_truth_sample_returns_texels_on_faces_and_nan_off_them(truth):
    for f in truth.faces[:6]:
        img = truth.texture(f.id)
        h = f.size[1]
        rows, cols = np.meshgrid(np.arange(2, h - 2, 7), np.arange(2, f.size[0] - 2, 7), indexing="ij")
        rows, cols = rows.ravel(), cols.ravel()
        pts = f.origin + np.outer((cols + 0.5) * f.texel_size, f.u_axis) + np.outer((h - rows - 0.5) * f.texel_size, f.v_axis)
        inside = truth.face_at(pts, f.normal) == f.id
        assert inside.mean() > 0.3
        got = truth.sample(pts[inside], f.normal)
        assert np.allclose(got, img[rows[inside], cols[inside]], rtol=0, atol=1e-6)
        inner = truth.interior_points(f.id, 0.5, inset_m=0.1)
        assert np.isfinite(truth.sample(inner, f.normal)).all()
        assert np.isnan(truth.sample(inner + 0.05 * f.normal, f.normal)).all()          # off the plane
        assert np.isnan(truth.sample(inner, -f.normal)).all()                            # wrong side
        tilted = f.normal + 2.0 * f.u_axis
        assert np.isnan(truth.sample(inner, tilted)).all()                               # normal disagrees
        far = f.origin - 3.0 * f.u_axis - 3.0 * f.v_axis                                  # in plane, outside
        assert np.isnan(truth.sample(far[None], f.normal)).all()
    ground = np.array([[*truth.origin[:2] + 500.0, truth.data["ground_z"]]])
    assert np.isnan(truth.sample(ground, [0, 0, 1])).all()


def test_truth_lowpass_smooths_the_texture(truth):
    f = max(truth.faces, key=lambda f: f.size[0] * f.size[1])
    pts = truth.interior_points(f.id, 0.07, inset_m=1.0)
    sharp = truth.sample(pts, f.normal)
    nearly = truth.sample_lowpass(pts, f.normal, 0.1 * f.texel_size)
    soft = truth.sample_lowpass(pts, f.normal, 0.5)
    assert np.abs(nearly - sharp).max() < 3
    assert soft.std(axis=0).mean() < 0.8 * sharp.std(axis=0).mean()
    assert np.abs(soft.mean(axis=0) - sharp.mean(axis=0)).max() < 5


def test_visibility_oracle_sees_roofs_and_hides_covered_points(truth):
    b = max(truth.data["buildings"], key=lambda b: b["top_z"])
    roof = [f for f in truth.faces if f.building == b["name"] and f.kind == "roof"][0]
    pts = truth.interior_points(roof.id, 1.0, inset_m=0.5)
    for cam in truth.cameras:
        vis = truth.visible(pts, cam.label, roof.normal)
        uv = truth.project(pts, cam.label)
        in_frame = (uv[:, 0] > 0) & (uv[:, 0] < TINY.width) & (uv[:, 1] > 0) & (uv[:, 1] < TINY.height)
        assert np.array_equal(vis, in_frame)          # the tallest roof is never hidden
        below = pts - np.array([0, 0, 2.0])             # inside the building
        assert not truth.visible(below, cam.label).any()
        assert not truth.visible(pts, cam.label, -roof.normal).any()
    wall = next(f for f in truth.faces if f.kind == "wall")
    centre = wall.polygon.mean(axis=0)
    far_cam = min(truth.cameras, key=lambda c: (c.position - centre) @ wall.normal)   # behind the wall
    assert not truth.visible(truth.interior_points(wall.id, 1.0, 0.3), far_cam.label, wall.normal).any()


# ---- determinism, atomic writing, CLI ------------------------------------------------------------
def test_same_seed_writes_identical_files(scene, tmp_path):
    again = write_synthetic_scene(tmp_path / "again", TINY)
    a = sorted(p.relative_to(scene) for p in scene.rglob("*") if p.is_file())
    b = sorted(p.relative_to(again) for p in again.rglob("*") if p.is_file())
    assert a == b
    for rel in a:
        assert (scene / rel).read_bytes() == (again / rel).read_bytes(), rel


def test_other_seed_other_city():
    a = synth_city._make_city(TINY)
    b = synth_city._make_city(SynthSpec(**{**TINY.__dict__, "seed": TINY.seed + 1}))
    assert not np.array_equal(a.buildings[0].vertices, b.buildings[0].vertices)


def test_orientation_noise_changes_only_the_written_pose():
    city = synth_city._make_city(TINY)
    clean = photographer._make_cameras(TINY, city)
    noisy = photographer._make_cameras(SynthSpec(**{**TINY.__dict__, "angle_noise_deg": 0.05, "position_noise_m": 0.2}), city)
    for c, n in zip(clean, noisy):
        assert np.array_equal(c.position, n.position) and np.array_equal(c.rotation_cv, n.rotation_cv)
        assert 0 < np.abs(n.written_position - n.position).max() < 2.0
        assert 0 < np.abs(n.written_rotation - n.rotation).max() < 0.01
        assert np.array_equal(c.written_rotation, c.rotation)


def test_refuses_a_non_empty_folder_and_replaces_it_atomically(tmp_path, monkeypatch):
    def fake(root, spec):
        (root / "scene.toml").write_text("new\n")

    monkeypatch.setattr(scene_files, "_write_scene_into", fake)
    out = tmp_path / "scene"
    out.mkdir()
    (out / "old.txt").write_text("old\n")
    with pytest.raises(OutputError, match="not empty"):
        write_synthetic_scene(out, TINY)
    assert (out / "old.txt").is_file()
    write_synthetic_scene(out, TINY, overwrite=True)
    assert sorted(p.name for p in out.iterdir()) == ["scene.toml"]
    assert [p.name for p in tmp_path.iterdir()] == ["scene"]          # no temporary folders left

    def broken(root, spec):
        (root / "half").write_text("x")
        raise RuntimeError("boom")

    monkeypatch.setattr(scene_files, "_write_scene_into", broken)
    with pytest.raises(RuntimeError):
        write_synthetic_scene(out, TINY, overwrite=True)
    assert sorted(p.name for p in out.iterdir()) == ["scene.toml"]
    assert [p.name for p in tmp_path.iterdir()] == ["scene"]


def test_cli_builds_the_spec(tmp_path, monkeypatch, capsys):
    seen = {}
    monkeypatch.setattr(cli_commands, "write_synthetic_scene", lambda out, spec, overwrite=False: seen.update(out=out, spec=spec, ow=overwrite) or out)
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="command")
    cli_commands.register_synth(sub)
    args = parser.parse_args(["synth", str(tmp_path / "x"), "--size", "medium", "--buildings", "5", "--photos-per-direction", "3",
                              "--seed", "7", "--overwrite"])
    assert args.func(args) == 0
    spec = seen["spec"]
    assert (spec.n_buildings, spec.photos_per_direction, spec.seed, spec.width, seen["ow"]) == (5, 3, 7, 1600, True)
    assert capsys.readouterr().out.strip() == str(tmp_path / "x")


def test_missing_opencv_is_a_clear_error(monkeypatch):
    monkeypatch.setitem(sys.modules, "cv2", None)
    with pytest.raises(FxtexError, match=r'pip install "fxtex\[synth\]"'):
        write_synthetic_scene(Path("/nonexistent/never"), TINY)


def test_spec_rejects_bad_values():
    with pytest.raises(ValueError, match="n_buildings"):
        SynthSpec(n_buildings=0)
    with pytest.raises(ValueError, match="truth_texel_m"):
        SynthSpec(truth_texel_m=0.2)
    with pytest.raises(ValueError, match="directions"):
        SynthSpec(directions=("NE",))
    assert SynthSpec.preset("small").width == 1000


# ---- the package ---------------------------------------------------------------------------------
SYNTH_DIR = Path(__file__).resolve().parent.parent / "fxtex" / "synth"


def test_synth_shares_no_code_with_the_pipeline():
    """The oracle stays independent: fxtex.synth's modules import only fxtex.errors and fxtex.gl's
    context (its own GL program) from fxtex; evaluate.py, which scores a bake, and __main__.py, the
    ``python -m fxtex.synth`` entry point into the CLI, are the exceptions."""
    outside = {}
    for path in sorted(SYNTH_DIR.glob("*.py")):
        if path.name in ("evaluate.py", "__main__.py"):
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level >= 2:
                outside.setdefault(path.name, set()).add(node.module)
            elif isinstance(node, (ast.Import, ast.ImportFrom)):
                names = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module or ""]
                assert not any(n.startswith("fxtex") for n in names), (path.name, names)
    assert set().union(*outside.values()) <= {"errors", "gl.context"}, outside


def test_python_m_fxtex_synth_still_runs():
    run = subprocess.run([sys.executable, "-m", "fxtex.synth", "--help"], capture_output=True, text=True,
                         cwd=SYNTH_DIR.parent.parent, timeout=120)
    assert run.returncode == 0, run.stderr
    assert "--photos-per-direction" in run.stdout


def test_the_wheel_lists_the_package():
    packages = tomllib.loads((SYNTH_DIR.parent.parent / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]
    assert "fxtex.synth" in packages
