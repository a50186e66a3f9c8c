"""The fxtex command: info, project, and one-line errors (exit 2, no traceback) for bad input."""
import numpy as np
import pytest

from fxtex.cli import main

from camera_vectors import CAL, CAMERA, NOT_PROJECTABLE, POINTS, UV
from scenefiles import TEST_CAMERA_OPK_LINE, box, image_bytes, obj_text, write_calibration, write_opk, write_scene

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
