"""The fxtex command: info, project, and one-line errors (exit 2, no traceback) for bad input."""
import numpy as np
import pytest
from camera_vectors import CAL, CAMERA, NOT_PROJECTABLE, POINTS, UV
from scenefiles import TEST_CAMERA_OPK_LINE, box, image_bytes, obj_text, write_calibration, write_opk, write_scene

from fxtex.cli.main import main

_BIG_JPEG = {}


def camera_scene(root):
    """The conventions.md §6 camera (B1 = B2 = 0) as a scene: photo OBL_0001, a 6000 x 4000 JPEG."""
    if "jpeg" not in _BIG_JPEG:
        _BIG_JPEG["jpeg"] = image_bytes(CAL.width, CAL.height, quality=30)
    write_scene(root, 1)
    write_calibration(root / "calibration.xml", CAL)
    (root / "images" / "IMG_0000.jpg").unlink()
    (root / "images" / "OBL_0001.jpg").write_bytes(_BIG_JPEG["jpeg"])
    write_opk(root / "exterior.txt", [TEST_CAMERA_OPK_LINE])
    return root




def run(capsys, *argv):
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def test_project_prints_the_conventions_pixels(tmp_path, capsys):
    scene = camera_scene(tmp_path)
    rc, out, err = run(capsys, "project", scene, "OBL_0001", *POINTS.ravel().tolist())
    assert rc == 0 and err == ""
    lines = out.splitlines()
    assert len(lines) == 5
    uv = np.array([[float(t) for t in line.split()] for line in lines])
    np.testing.assert_allclose(uv, UV, rtol=0, atol=1e-4)
    assert all("#" not in line for line in lines)
    assert lines[0] == f"{UV[0, 0]:.4f} {UV[0, 1]:.4f}"


def test_project_flags_points_it_cannot_project_or_outside_the_frame(tmp_path, capsys):
    scene = camera_scene(tmp_path)
    eo = CAMERA.exterior
    outside = eo.position + eo.rotation_cv.T @ np.array([600.0, 0.0, 1000.0])     # x = 0.6: past the right edge
    folded = eo.position + eo.rotation_cv.T @ np.array([4.0, 0.0, 1.0])            # r^2 = 16 > 12.45
    pts = np.vstack([NOT_PROJECTABLE, outside, folded])
    rc, out, err = run(capsys, "project", scene, "OBL_0001.jpg", *pts.ravel().tolist())
    assert rc == 0, err
    lines = out.splitlines()
    assert lines[:3] == ["nan nan  # behind camera"] * 3
    assert lines[3].endswith("  # outside frame") and float(lines[3].split()[0]) > CAL.width
    assert lines[4] == "nan nan  # beyond lens fold-back"


def test_project_negative_coordinates_after_double_dash(tmp_path, capsys):
    scene = write_scene(tmp_path, 1)
    rc, out, _ = run(capsys, "project", scene, "IMG_0000", "--", "500000", "4400000", "-1e1")
    assert rc == 0 and len(out.splitlines()) == 1


@pytest.mark.parametrize("args,expect", [
    (["IMG_0000", "1", "2"], "2 coordinates given"),
    (["IMG_0000", "1", "2", "x"], "coordinate 3 is not a number"),
    (["NOPE", "1", "2", "3"], "no photo 'NOPE'"),
])
def test_project_bad_arguments_exit_2_with_one_line(tmp_path, capsys, args, expect):
    scene = write_scene(tmp_path, 1)
    rc, out, err = run(capsys, "project", scene, *args)
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("fxtex: error: ") and expect in err


def test_info_prints_counts(tmp_path, capsys):
    scene = write_scene(tmp_path, 3)
    rc, out, err = run(capsys, "info", scene)
    assert rc == 0, err
    assert "sensors: 1" in out and "64 x 48 px" in out and "f 80.000 px" in out and "3 photos" in out
    assert "photos: 3" in out
    assert "buildings: 2 (16 vertices, 24 triangles)" in out
    assert "facades: 12 (walls 8, roofs 2, floors 2)" in out
    assert "E 499990.000 .. 500030.000" in out
    assert "local origin (world, m): 500010 4400002 6" in out
    assert "warnings: 0" in out


# ---------------------------------------------------------------------------------- bad input


def _replace(path, old, new):
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new))


def _missing_calibration(root):
    (root / "calibration.xml").unlink()
    return "calibration.xml"


def _photo_without_image(root):
    (root / "images" / "IMG_0001.jpg").unlink()
    return "exterior.txt:4:"


def _wrong_image_size(root):
    (root / "images" / "IMG_0001.jpg").write_bytes(image_bytes(32, 24))
    return "IMG_0001.jpg: image is 32 x 24 px"


def _matrix_contradicts_angles(root):
    lines = (root / "exterior.txt").read_text().splitlines()
    parts = lines[3].split("\t")
    parts[6] = "12.0"                                   # kappa no longer matches r11..r33
    lines[3] = "\t".join(parts)
    (root / "exterior.txt").write_text("\n".join(lines) + "\n")
    return "exterior.txt:4:"


def _nan_orientation(root):
    lines = (root / "exterior.txt").read_text().splitlines()
    parts = lines[2].split("\t")
    parts[4] = "nan"
    lines[2] = "\t".join(parts)
    (root / "exterior.txt").write_text("\n".join(lines) + "\n")
    return "exterior.txt:3:"


def _unknown_projection(root):
    _replace(root / "calibration.xml", "<projection>frame</projection>", "<projection>fisheye</projection>")
    return "calibration.xml:3:"


def _unknown_toml_key(root):
    _replace(root / "scene.toml", "[exterior]\n", "[exterior]\nformat = \"opk\"\n")
    return "scene.toml:9:"


def _degenerate_face(root):
    v, quads = box(499990.0, 4399990.0, 0.0, 500010.0, 4400000.0, 12.0)
    (root / "buildings.obj").write_text(obj_text([("b1", v, quads + [[1, 2, 2]])]))
    return "buildings.obj:16:"


def _toml_syntax_error(root):
    _replace(root / "scene.toml", 'path = "exterior.txt"', 'path = "exterior.txt')
    return "scene.toml:9:"


def _broken_image_header(root):
    (root / "images" / "IMG_0002.jpg").write_bytes(b"\xff\xd8\xff\xe0\x00\x10JFIF\x00broken")
    return "IMG_0002.jpg:"


def _broken_xml(root):
    _replace(root / "calibration.xml", "</calibration>", "</calib>")
    return "calibration.xml:"


def _missing_scene_toml(root):
    (root / "scene.toml").unlink()
    return "scene.toml"


BREAKERS = [_missing_calibration, _photo_without_image, _wrong_image_size, _matrix_contradicts_angles,
            _nan_orientation, _unknown_projection, _unknown_toml_key, _degenerate_face, _toml_syntax_error,
            _broken_image_header, _broken_xml, _missing_scene_toml]


@pytest.mark.parametrize("command", ["info", "project"])
@pytest.mark.parametrize("breaker", BREAKERS, ids=lambda f: f.__name__.lstrip("_"))
def test_bad_input_exits_2_with_one_line_naming_the_file(tmp_path, capsys, breaker, command):
    root = write_scene(tmp_path / "scene", 3)
    expect = breaker(root)
    extra = ["IMG_0000", "500000", "4400000", "0"] if command == "project" else []
    rc, out, err = run(capsys, command, root, *extra)
    assert rc == 2, (out, err)
    assert "Traceback" not in err and out == ""
    assert err.count("\n") == 1 and err.startswith("fxtex: error: "), err
    assert expect in err, err


@pytest.mark.parametrize("name", ["exterior.txt", "calibration.xml", "scene.toml", "images/IMG_0001.jpg"])
def test_permission_errors_exit_2_with_one_line(tmp_path, capsys, monkeypatch, name):
    import builtins
    import io
    import pathlib

    root = write_scene(tmp_path / "scene", 3)
    target = root / name
    real_read, real_open, real_io_open = pathlib.Path.read_bytes, builtins.open, io.open

    def denied(path):
        if pathlib.Path(path) == target:
            raise PermissionError(13, "Permission denied", str(path))

    def read_bytes(self):
        denied(self)
        return real_read(self)

    def open_(file, *a, **kw):
        if isinstance(file, (str, pathlib.Path)):
            denied(file)
        return real_open(file, *a, **kw)

    monkeypatch.setattr(pathlib.Path, "read_bytes", read_bytes)
    monkeypatch.setattr(builtins, "open", open_)
    rc, out, err = run(capsys, "info", root)
    assert rc == 2 and "Traceback" not in err and err.count("\n") == 1
    assert f"{target}: " in err and "Permission denied" in err


def test_info_lists_warnings(tmp_path, capsys):
    from scenefiles import SMALL_CAL, write_image

    root = write_scene(tmp_path, 2)
    write_image(root / "images" / "LOOSE.jpg", SMALL_CAL.width, SMALL_CAL.height)
    rc, out, _ = run(capsys, "info", root)
    assert rc == 0 and "warnings: 1" in out and "LOOSE.jpg" in out


# ------------------------------------------------------------- bake settings and size (issue 9)


@pytest.mark.parametrize("flag, value, expect", [
    ("--texel-size", "nan", "must be finite"),
    ("--texel-size", "0", "texel_size = 0.0 is outside (0, inf)"),
    ("--texel-size", "-0.1", "texel_size = -0.1 is outside"),
    ("--texel-size", "1O", "expected a number, got '1O'"),
    ("--max-incidence-deg", "95", "max_incidence_deg = 95.0 is outside (0, 90]"),
    ("--max-incidence-deg", "0", "max_incidence_deg = 0.0 is outside (0, 90]"),
    ("--trim-window-texels", "0", "trim_window_texels = 0 is outside [1, 31]"),
    ("--trim-window-texels", "8", "must be odd"),
    ("--trim-window-texels", "7.5", "expected a whole number"),
    ("--max-texels", "-1", "max_texels = -1.0 is outside"),
])
def test_bad_bake_flags_exit_2_with_one_line_and_write_nothing(tmp_path, capsys, monkeypatch, flag, value, expect):
    import fxtex.farm

    def no_bake(*a, **kw):
        raise AssertionError("the bake must not start")
    monkeypatch.setattr(fxtex.farm, "run_bake", no_bake)
    scene = write_scene(tmp_path / "s", 1)
    out = tmp_path / "out"
    rc, _, err = run(capsys, "bake", scene, "-o", out, flag, value)
    assert rc == 2 and "Traceback" not in err and err.count("\n") == 1, err
    assert err.startswith(f"fxtex: error: {flag}: ") and expect in err, err
    assert not out.exists()


def test_toml_and_api_settings_go_through_the_same_checks(tmp_path):
    from fxtex.errors import SceneError
    from fxtex.scene.load import load_scene, make_scene
    from fxtex.settings import BakeSettings

    # trim_window_texels = 40 was accepted by [bake] and failed later in every chunk
    write_scene(tmp_path, 1, bake={"trim_window_texels": 41})
    with pytest.raises(SceneError, match=r"scene\.toml:\d+: bake setting trim_window_texels = 41 is outside \[1, 31\]"):
        load_scene(tmp_path)
    with pytest.raises(SceneError, match=r"^BakeSettings: bake setting texel_size must be finite"):
        BakeSettings(texel_size=float("nan"))
    with pytest.raises(SceneError, match="max_incidence_deg = 95.0 is outside"):
        make_scene([], [], settings={"max_incidence_deg": 95})
    assert BakeSettings(max_photos_per_facade=np.int64(4), texel_size=1).texel_size == 1.0


def test_a_unit_slip_in_texel_size_is_refused_before_planning(tmp_path, capsys, monkeypatch):
    import fxtex.farm

    def no_plan(*a, **kw):
        raise AssertionError("no chunk may be planned")
    monkeypatch.setattr(fxtex.farm, "run_bake", no_plan)
    # two 10 x 6 x 8 m boxes: ~1e9 texels at 1 mm, over a max_texels of 1e8
    scene = write_scene(tmp_path / "s", 1, bake={"texel_size": 0.001, "max_texels": 1e8})
    out = tmp_path / "out"
    rc, _, err = run(capsys, "bake", scene, "-o", out)
    assert rc == 2 and err.count("\n") == 1 and "Traceback" not in err, err
    assert "texels" in err and "over max_texels = 100,000,000" in err
    assert "texel_size = 0.001 m: did you mean 0.1 (metres per texel)?" in err
    assert not out.exists()
    # the flag raises the limit; the default limit (2e9) also refuses 0.1 mm
    rc, _, err = run(capsys, "bake", scene, "-o", out, "--texel-size", "0.0001", "--max-texels", "2e9")
    assert rc == 2 and err.startswith("fxtex: error: --texel-size: the bake would need") and not out.exists()


def test_info_prints_the_bake_estimate(tmp_path, capsys):
    from fxtex.estimate import estimate_bake
    from fxtex.scene.load import load_scene
    from fxtex.stages.atlas import pack_charts

    scene = write_scene(tmp_path, 1, bake={"texel_size": 0.001, "max_texels": 1e8})
    rc, out, err = run(capsys, "info", scene)
    assert rc == 0, err
    facades = [f for f in load_scene(scene).facades if f.kind != "floor"]
    texels = sum(f.size[0] * f.size[1] for f in facades)
    pages = len(pack_charts([f.size for f in facades]).page_sizes)
    line = next(x for x in out.splitlines() if x.startswith("bake estimate: "))
    assert f"{texels:,} texels on {len(facades)} facades" in line and f"atlas {pages} pages" in line
    assert "GiB RGBA" in line and "of memory" in line
    assert "fxtex bake would refuse it" in out and "did you mean 0.1" in out
    est = estimate_bake(facades)
    assert est.texels == texels and est.pages == pages and est.atlas_bytes == 4 * est.page_texels


def test_bake_prints_the_scene_warnings_and_exits_3(tmp_path, capsys):
    from scenefiles import SMALL_CAL, write_image

    root = write_scene(tmp_path / "s", 2)
    write_image(root / "images" / "LOOSE.jpg", SMALL_CAL.width, SMALL_CAL.height)   # no orientation: a warning
    rc, out, err = run(capsys, "bake", root, "-o", tmp_path / "out", "--texel-size", "0.5")
    assert rc == 3, err
    warnings = [x for x in err.splitlines() if x.startswith("fxtex: warning: ")]
    assert len(warnings) == 1 and "LOOSE.jpg" in warnings[0] and "no orientation" in warnings[0]
    assert (tmp_path / "out" / "model.obj").exists()


def test_a_bake_that_covers_nothing_warns_and_names_a_small_max_incidence(tmp_path, capsys):
    from fxtex.scene.load import load_scene

    root = write_scene(tmp_path / "s", 2)                  # nadir photos: walls seen edge-on
    walls = [f.id for f in load_scene(root).facades if f.kind == "wall"]
    rc, out, err = run(capsys, "bake", root, "-o", tmp_path / "out", "--texel-size", "0.5",
                       "--max-incidence-deg", "5", "--facades", ",".join(map(str, walls)), "--no-trim",
                       "--no-balance", "--no-consensus", "--no-blend")
    assert rc == 3, err
    line = next(x for x in err.splitlines() if x.startswith("fxtex: warning: no photo supplied a single texel"))
    assert "max_incidence_deg = 5" in line and "(0 of " in line


def test_a_resumed_bake_with_another_max_texels_skips_every_chunk(tmp_path, capsys):
    # max_texels only decides whether a bake may run, never what it writes (farm.plan.UNHASHED_SETTINGS)
    root, out = write_scene(tmp_path / "s", 2), tmp_path / "out"
    rc, _, err = run(capsys, "bake", root, "-o", out, "--texel-size", "0.5", "--chunks", "2", "--max-texels", "1e9")
    assert rc == 0, err
    rc, _, err = run(capsys, "bake", root, "-o", out, "--texel-size", "0.5", "--max-texels", "3e9")
    assert rc == 0, err
    assert "chunk 1/2: up to date, skipped" in err and "chunk 2/2: up to date, skipped" in err, err
    assert "merge: up to date" in err


def test_the_api_refuses_a_unit_slip_as_the_cli_does(tmp_path, monkeypatch):
    from dataclasses import replace

    import fxtex
    import fxtex.pipeline
    from fxtex.errors import SceneError

    def no_work(*a, **kw):
        raise AssertionError("nothing may be extracted, rendered or written")
    monkeypatch.setattr(fxtex.pipeline, "extract_facades", no_work)
    scene = fxtex.load_scene(write_scene(tmp_path / "s", 1, bake={"texel_size": 0.001, "max_texels": 1e8}))
    out = tmp_path / "out"
    with pytest.raises(SceneError, match=r"^max_texels: the bake would need [\d,]+ texels .*over max_texels = "
                                         r"100,000,000; texel_size = 0.001 m: did you mean 0.1"):
        fxtex.bake(scene, out=out)
    # settings given to bake() are checked, not only the scene's
    with pytest.raises(SceneError, match="over max_texels = 2,000,000,000"):
        fxtex.bake(scene, fxtex.BakeSettings(texel_size=0.0001), out=out)
    with pytest.raises(SceneError, match="over max_texels = 100,000,000"):
        fxtex.bake(scene, replace(scene.settings, texel_size=0.002), facade_ids=[0, 1, 2, 3])
    assert not out.exists()


def test_merge_prints_the_scene_warnings_and_exits_3(tmp_path, capsys):
    from scenefiles import SMALL_CAL, write_image

    root, out = write_scene(tmp_path / "s", 2), tmp_path / "out"
    write_image(root / "images" / "LOOSE.jpg", SMALL_CAL.width, SMALL_CAL.height)   # no orientation: a warning
    for k in (1, 2):
        rc, _, err = run(capsys, "bake", root, "-o", out, "--texel-size", "0.5", "--no-balance", "--chunk", f"{k}/2")
        assert rc == 3 and "LOOSE.jpg" in err, err
    for _ in range(2):      # the merge, then a merge that finds OUT up to date: the same warning, once
        rc, _, err = run(capsys, "merge", out)
        assert rc == 3, err
        warnings = [x for x in err.splitlines() if x.startswith("fxtex: warning: ")]
        assert len(warnings) == 1 and "LOOSE.jpg" in warnings[0] and "no orientation" in warnings[0], err
    assert (out / "model.obj").exists()
