"""Hostile and careless scene files through the command line (issue 9 points 2, 6, 9): bad input
ends in one stderr line naming the file and exit 2, quickly; suspicious input loads with a
warning a user can act on (Scene.warnings, listed by ``fxtex info``)."""
import signal
import warnings
from contextlib import contextmanager

import numpy as np
import pytest
from scenefiles import (
    SMALL_CAL,
    box,
    calibration_xml,
    opk_line,
    write_calibration,
    write_image,
    write_obj,
    write_opk,
    write_scene,
)

from fxtex.camera import Calibration, frame_projectability
from fxtex.cli.main import main
from fxtex.scene.load import load_scene


@contextmanager
def hang_guard(seconds: float = 30.0):
    """Fail (instead of hanging the suite) if the block runs past ``seconds``; not a speed test:
    benchmarks/bad_input.py prints the times."""
    def alarm(*_):
        raise TimeoutError(f"still running after {seconds} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def run(capsys, *argv):
    with hang_guard():
        rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def assert_bad_input(rc, out, err, *words):
    assert rc == 2, (out, err)
    assert "Traceback" not in err and err.count("\n") == 1 and err.startswith("fxtex: error: "), err
    for w in words:
        assert w in err, err


def billion_laughs() -> str:
    ents = ['<!ENTITY lol "lol">'] + [f'<!ENTITY lol{i} "{("&lol;" if i == 1 else f"&lol{i - 1};") * 10}">'
                                      for i in range(1, 10)]
    body = calibration_xml(SMALL_CAL).split("\n", 1)[1].replace("<date>2024-01-01T00:00:00Z</date>", "<date>&lol9;</date>")
    return '<?xml version="1.0"?>\n<!DOCTYPE calibration [\n' + "\n".join(ents) + "\n]>\n" + body


# ---------------------------------------------------------------------------------- point 2: XML


@pytest.mark.parametrize("command", ["info", "bake"])
def test_billion_laughs_calibration_is_refused_at_its_entity_declaration(tmp_path, capsys, command):
    root = write_scene(tmp_path / "s", 2)
    (root / "calibration.xml").write_text(billion_laughs(), encoding="utf-8")
    extra = ["-o", tmp_path / "out"] if command == "bake" else []
    assert_bad_input(*run(capsys, command, root, *extra), f"{root / 'calibration.xml'}:3: ", "entity 'lol'")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("command", ["info", "bake"])
def test_eight_mib_of_element_text_is_refused_naming_the_element(tmp_path, capsys, command):
    root = write_scene(tmp_path / "s", 2)
    date = "2024-01-01T00:00:00Z " * 4 + "\n"
    text = calibration_xml(SMALL_CAL).replace("<date>2024-01-01T00:00:00Z</date>",
                                              "<date>" + date * (8 * 2 ** 20 // len(date)) + "</date>")
    (root / "calibration.xml").write_text(text, encoding="utf-8")
    extra = ["-o", tmp_path / "out"] if command == "bake" else []
    rc, out, err = run(capsys, command, root, *extra)
    line = 2 + text.split("<date>")[0].count("\n") - 1
    assert_bad_input(rc, out, err, f"{root / 'calibration.xml'}:{line}: <date> text is longer than 65536 characters")


@pytest.mark.parametrize("decl,what", [
    ('<!ENTITY % p "x">', "parameter entity 'p'"),
    ('<!ENTITY e SYSTEM "file:///etc/passwd">', "entity 'e'"),
])
def test_any_entity_declaration_is_refused(tmp_path, capsys, decl, what):
    root = write_scene(tmp_path / "s", 2)
    body = calibration_xml(SMALL_CAL).split("\n", 1)[1]
    (root / "calibration.xml").write_text(f'<?xml version="1.0"?>\n<!DOCTYPE calibration [{decl}]>\n{body}')
    assert_bad_input(*run(capsys, "info", root), "calibration.xml:2: ", what)


def test_doctype_without_entities_is_still_read(tmp_path):
    root = write_scene(tmp_path / "s", 2)
    body = calibration_xml(SMALL_CAL).split("\n", 1)[1]
    (root / "calibration.xml").write_text(f'<?xml version="1.0"?>\n<!DOCTYPE calibration [<!ELEMENT calibration ANY>]>\n{body}')
    assert load_scene(root).sensors[0].calibration == SMALL_CAL


def test_a_flood_of_elements_is_refused(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 2)
    text = calibration_xml(SMALL_CAL).replace("</calibration>", "<x/>" * 200_000 + "</calibration>")
    (root / "calibration.xml").write_text(text)
    assert_bad_input(*run(capsys, "info", root), "calibration.xml:", "more than 100000 elements")


def test_deeply_nested_elements_are_refused(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 2)
    (root / "calibration.xml").write_text("<document>" + "<a>" * 50_000 + "</a>" * 50_000 + "</document>")
    assert_bad_input(*run(capsys, "info", root), "calibration.xml:1: elements nested more than 64 deep")


def test_long_calibration_term_is_quoted_short(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 2)
    text = calibration_xml(SMALL_CAL).replace("<f>80.0</f>", "<f>" + "8" * 60_000 + "x</f>")
    (root / "calibration.xml").write_text(text)
    rc, out, err = run(capsys, "info", root)
    assert_bad_input(rc, out, err, "calibration.xml:6: <f> is not a number: '8888", "... (60001 characters)")
    assert len(err) < 300


# ---------------------------------------------------------------------------------- other readers


def test_scene_toml_nested_too_deeply_is_a_syntax_error(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 2)
    (root / "scene.toml").write_text((root / "scene.toml").read_text() + "x = " + "[" * 5000 + "\n")
    assert_bad_input(*run(capsys, "info", root), "scene.toml: TOML syntax error: ", "nested too deeply")


def test_huge_scene_toml_is_refused(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 2)
    (root / "scene.toml").write_text((root / "scene.toml").read_text() + "# " + "x" * 100_000 + "\n")
    assert_bad_input(*run(capsys, "info", root), "scene.toml: scene file is ")


def test_huge_field_in_the_exterior_file_is_quoted_short(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 2)
    text = (root / "exterior.txt").read_text().replace("\t120.0", "\t" + "1x" * 500_000, 1)
    (root / "exterior.txt").write_text(text)
    rc, out, err = run(capsys, "info", root)
    assert_bad_input(rc, out, err, "exterior.txt:3: Z is not a number: '1x1x", "'... (10000")
    assert len(err) < 300


def test_huge_photo_id_is_refused_quoted_short(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 2)
    text = (root / "exterior.txt").read_text().replace("IMG_0000", "IMG_" + "0" * 100_000, 1)
    (root / "exterior.txt").write_text(text)
    rc, out, err = run(capsys, "info", root)
    assert_bad_input(rc, out, err, "exterior.txt:3: PhotoID 'IMG_000", "is longer than 1024 characters")
    assert len(err) < 300


def test_exterior_file_of_empty_lines_is_read_lazily(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 2)
    (root / "exterior.txt").write_text("\n" * 4_000_000 + "#\n" * 2_000_000)
    assert_bad_input(*run(capsys, "info", root), "exterior.txt: no camera lines")


def test_concave_polygon_with_too_many_corners_is_refused(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 2)
    n = 600                                       # a comb: 1202 corners, every other one reflex
    pts = [(0.0, 0.0), (2.0 * n, 0.0)]
    for i in range(n, 0, -1):
        pts += [(2.0 * i - 0.5, 10.0), (2.0 * i - 1.0, 1.0)]
    obj = "".join(f"v {500000 + x!r} {4400000 + y!r} 5.0\n" for x, y in pts)
    (root / "buildings.obj").write_text(obj + "f " + " ".join(str(i + 1) for i in range(len(pts))) + "\n")
    assert_bad_input(*run(capsys, "info", root), f"buildings.obj:{len(pts) + 1}: concave polygon with 1202 corners")


def test_absurd_coordinates_are_refused_before_they_overflow(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 2)
    write_obj(root / "buildings.obj", [("b1", *box(499990.0, 4399990.0, 0.0, 500010.0, 4400000.0, 12.0)),
                                       ("huge", *box(1e300, 4400000.0, 0.0, 1.0000001e300, 4400010.0, 8.0))])
    with warnings.catch_warnings():
        warnings.simplefilter("error")                  # numpy's overflow warning fails the test
        assert_bad_input(*run(capsys, "info", root), "buildings.obj:17: vertex coordinate 1e+300 is beyond +-1e+09 m")
    root = write_scene(tmp_path / "t", 2)
    text = (root / "exterior.txt").read_text().replace("\t120.0000000000000000", "\t1e300", 1)
    (root / "exterior.txt").write_text(text)
    assert_bad_input(*run(capsys, "info", root), "exterior.txt:3: photo 'IMG_0000': Z = 1e+300 is beyond")


# ---------------------------------------------------------------------------------- point 6


def test_scene_toml_with_a_utf8_bom_is_read(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 2, bake={"texel_size": 0.5})
    (root / "scene.toml").write_bytes(b"\xef\xbb\xbf" + (root / "scene.toml").read_bytes())
    rc, out, err = run(capsys, "info", root)
    assert rc == 0 and err == "", err
    assert load_scene(root).settings.texel_size == 0.5


@pytest.mark.parametrize("name,words", [("scene.toml", "it is UTF-16 (Notepad's 'Unicode'): save it as UTF-8"),
                                        ("exterior.txt", "(it is UTF-16); re-export as UTF-8")])
def test_utf16_text_files_say_so(tmp_path, capsys, name, words):
    root = write_scene(tmp_path / "s", 2)
    (root / name).write_bytes((root / name).read_text().encode("utf-16"))
    assert_bad_input(*run(capsys, "info", root), f"{name}:1: not UTF-8 text", words)


# ---------------------------------------------------------------------------------- point 9


def _warnings_of(capsys, root) -> list[str]:
    rc, out, err = run(capsys, "info", root)
    assert rc == 0 and "Traceback" not in err, err
    return load_scene(root).warnings


@pytest.mark.parametrize("k1,share", [(1e30, "99.9% of it (everywhere but the principal point)"),
                                      (-1e30, "99.9% of it (everywhere but the principal point)"),
                                      (-30.0, "% of it (beyond ")])
def test_distortion_that_folds_the_frame_is_a_warning_naming_the_calibration(tmp_path, capsys, k1, share):
    root = write_scene(tmp_path / "s", 2)
    write_calibration(root / "calibration.xml", Calibration(64, 48, 80.0, k1=k1))
    (msg,) = _warnings_of(capsys, root)
    assert msg.startswith(f"{root / 'calibration.xml'}: the lens distortion (k1 = {k1:g}) folds the frame: ")
    assert share in msg and "no world point lands there" in msg


def test_bake_with_a_folding_distortion_warns_on_stderr_and_exits_3(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 2)
    write_calibration(root / "calibration.xml", Calibration(64, 48, 80.0, k1=1e30))
    rc, out, err = run(capsys, "bake", root, "-o", tmp_path / "out", "--texel-size", "0.5")
    assert rc == 3, err
    assert f"fxtex: warning: {root / 'calibration.xml'}: the lens distortion (k1 = 1e+30) folds the frame" in err


def test_distortion_that_shrinks_the_view_is_a_warning(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 2)
    write_calibration(root / "calibration.xml", Calibration(64, 48, 80.0, k1=1000.0))
    (msg,) = _warnings_of(capsys, root)
    assert "calibration.xml: the lens distortion (k1 = 1000) scales the frame's border by 0." in msg


def test_frame_projectability_of_plain_and_folding_lenses():
    assert frame_projectability(SMALL_CAL).not_projectable == 0.0
    cal = Calibration(6000, 4000, 8000.0, k1=-2.0)   # fold-back at r = 1/sqrt(6) = 0.408 < corner 0.451
    fp = frame_projectability(cal)
    # distorted radius peaks at r (1 + k1 r^2) = 0.272 at the fold-back: 0.272 / 0.451 of the half-diagonal
    assert fp.from_radius == pytest.approx(0.272 / 0.4507, abs=0.02) and 0.3 < fp.not_projectable < 0.5


def test_real_calibration_gives_no_distortion_warning(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 2)
    write_calibration(root / "calibration.xml", Calibration(64, 48, 80.0, k1=-0.08, k2=0.02, k3=-0.001, p1=4e-4))
    assert _warnings_of(capsys, root) == []


def test_building_far_from_every_photo_is_named_in_a_warning(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 3)
    write_obj(root / "buildings.obj", [("b1", *box(499990.0, 4399990.0, 0.0, 500010.0, 4400000.0, 12.0)),
                                       ("b2", *box(500020.0, 4399995.0, 0.0, 500030.0, 4400015.0, 8.0)),
                                       ("elsewhere", *box(1e7, 4400000.0, 0.0, 1e7 + 10.0, 4400010.0, 8.0))])
    (msg,) = _warnings_of(capsys, root)
    assert msg.startswith(f"{root / 'buildings.obj'}: 1 of 3 building(s) lie far from every photo (")
    assert "m from the model): buildings.obj:31: object elsewhere. Another coordinate system?" in msg


def test_model_far_from_every_photo_is_a_warning(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 3)
    write_obj(root / "buildings.obj", [("b1", *box(5e6, 4399990.0, 0.0, 5e6 + 20.0, 4400000.0, 12.0))])
    (msg,) = _warnings_of(capsys, root)
    assert "every building is more than" in msg and "no photo can texture the model" in msg


def test_buildings_near_the_photos_give_no_warning(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 3)
    write_obj(root / "buildings.obj", [("b1", *box(499990.0, 4399990.0, 0.0, 500010.0, 4400000.0, 12.0)),
                                       ("b2", *box(501500.0, 4399995.0, 0.0, 501510.0, 4400015.0, 8.0))])
    assert _warnings_of(capsys, root) == []


def test_image_no_photoid_names_is_a_warning_naming_it(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 2)
    for name in ("EXTRA_1.jpg", "EXTRA_2.jpg"):
        write_image(root / "images" / name, SMALL_CAL.width, SMALL_CAL.height)
    (msg,) = _warnings_of(capsys, root)
    assert msg.startswith(f"{root / 'exterior.txt'}: no PhotoID names 2 image(s) of sensor 'calibration' "
                          "(EXTRA_1.jpg, EXTRA_2.jpg)")


@pytest.mark.parametrize("sep,name", [(",", "comma"), (";", "semicolon"), (", ", "comma")])
def test_comma_separated_exterior_file_says_so(tmp_path, capsys, sep, name):
    root = write_scene(tmp_path / "s", 2)
    write_opk(root / "exterior.txt", [opk_line(f"IMG_{k:04d}", (500000.0, 4400000.0, 120.0), 0, 0, 0, sep=sep)
                                      for k in range(2)])
    assert_bad_input(*run(capsys, "info", root), "exterior.txt:3: ", f"it looks {name}-separated (16 fields",
                     "TAB- or whitespace-separated")


def test_mixed_7_and_16_column_exterior_file_loads_per_line_without_numpy_warnings(tmp_path, capsys):
    root = write_scene(tmp_path / "s", 3)
    pos = [(499990.0, 4399990.0, 120.0), (500005.0, 4399990.0, 120.0), (500020.0, 4399990.0, 120.0)]
    write_opk(root / "exterior.txt", [opk_line(f"IMG_{k:04d}", pos[k], 1.0, 2.0, 3.0, matrix=k != 1) for k in range(3)])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rc, out, err = run(capsys, "info", root)
        scene = load_scene(root)
    assert rc == 0 and err == "", err
    assert len(scene.photos) == 3 and scene.warnings == []
    np.testing.assert_allclose(scene.photos[1].exterior.rotation, scene.photos[0].exterior.rotation, atol=1e-15)


# ---------------------------------------------------------------------------------- image headers


def _png_chunk(kind: bytes, data: bytes) -> bytes:
    import struct
    import zlib

    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


@pytest.mark.parametrize("ext", [".png", ".jpg"])
def test_photo_header_flooded_with_segments_is_refused(tmp_path, capsys, ext):
    from scenefiles import image_bytes

    root = write_scene(tmp_path / "s", 2, image_ext=ext)
    good = image_bytes(SMALL_CAL.width, SMALL_CAL.height, fmt="PNG" if ext == ".png" else "JPEG")
    if ext == ".png":      # 20,001 empty text chunks before IDAT: PIL takes ~10 us each
        data = good[:33] + _png_chunk(b"tEXt", b"k\x00v") * 20_001 + good[33:]
    else:                  # 20,001 empty APP5 markers before the frame
        data = good[:2] + b"\xff\xe5\x00\x02" * 20_001 + good[2:]
    (root / "images" / f"IMG_0001{ext}").write_bytes(data)
    assert_bad_input(*run(capsys, "info", root), f"IMG_0001{ext}: more than 10000 ")


def test_photo_header_with_a_few_thousand_segments_is_read(tmp_path, capsys):
    from scenefiles import image_bytes

    root = write_scene(tmp_path / "s", 2, image_ext=".png")
    good = image_bytes(SMALL_CAL.width, SMALL_CAL.height, fmt="PNG")
    (root / "images" / "IMG_0001.png").write_bytes(good[:33] + _png_chunk(b"tEXt", b"k\x00v") * 2000 + good[33:])
    assert _warnings_of(capsys, root) == []


def test_damaged_tiff_tags_print_no_pil_warning(tmp_path, capsys):
    import struct

    root = write_scene(tmp_path / "s", 2, image_ext=".tif")
    w, h = SMALL_CAL.width, SMALL_CAL.height
    tags = [(256, 4, 1, w), (257, 4, 1, h), (258, 3, 1, 8), (262, 3, 1, 1), (273, 4, 1, 256), (277, 3, 1, 1),
            (279, 4, 1, w * h), (270, 2, 0x7FFFFFFF, 300)]           # 270: a description "larger than the file"
    head = b"II*\x00\x08\x00\x00\x00" + struct.pack("<H", len(tags)) + b"".join(struct.pack("<HHII", *t) for t in tags)
    data = head + b"\x00" * 4
    (root / "images" / "IMG_0001.tif").write_bytes(data + b"\x00" * (256 - len(data)) + b"\x80" * (w * h))
    with warnings.catch_warnings():
        warnings.simplefilter("error")       # a warning PIL printed to stderr would fail the load here
        rc, out, err = run(capsys, "info", root)
    assert rc == 0 and err == "", err
