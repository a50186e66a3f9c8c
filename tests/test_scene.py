"""load_scene / make_scene: matching, validation, local origin, lazy images (scene-format.md)."""
from pathlib import Path

import numpy as np
import pytest
from scenefiles import (
    SMALL_CAL,
    image_bytes,
    opk_line,
    scene_toml,
    write_calibration,
    write_image,
    write_scene,
)

from fxtex.camera import Calibration, ExteriorOrientation
from fxtex.errors import SceneError
from fxtex.scene.load import Building, load_scene, local_origin, make_scene
from fxtex.settings import BakeSettings


def error_of(fn, *args, **kw) -> str:
    with pytest.raises(SceneError) as info:
        fn(*args, **kw)
    return str(info.value)


def test_scene_loads_sensors_photos_and_origin(tmp_path):
    scene = load_scene(write_scene(tmp_path, 4))
    assert [p.id for p in scene.photos] == ["IMG_0000", "IMG_0001", "IMG_0002", "IMG_0003"]
    assert len(scene.sensors) == 1 and scene.sensors[0].calibration == SMALL_CAL
    assert all(p.calibration == SMALL_CAL and p.sensor == 0 for p in scene.photos)
    assert len(scene.buildings) == 2 and scene.warnings == []
    # bounding box E 499990..500030, N 4399990..4400015, H 0..12 -> centre rounded to whole metres
    assert scene.origin.dtype == np.float64
    np.testing.assert_array_equal(scene.origin, [500010.0, 4400002.0, 6.0])
    assert scene.settings == BakeSettings()


def test_scene_path_may_be_the_toml_file(tmp_path):
    assert len(load_scene(write_scene(tmp_path, 2) / "scene.toml").photos) == 2


def test_photos_are_sorted_by_id(tmp_path):
    write_scene(tmp_path, 3)
    lines = (tmp_path / "exterior.txt").read_text().splitlines()
    (tmp_path / "exterior.txt").write_text("\n".join(lines[:2] + lines[2:][::-1]) + "\n")
    assert [p.id for p in load_scene(tmp_path).photos] == ["IMG_0000", "IMG_0001", "IMG_0002"]


def test_photo_ids_match_with_or_without_extension(tmp_path):
    scene = load_scene(write_scene(tmp_path, 2, ids_with_extension=True))
    assert [p.id for p in scene.photos] == ["IMG_0000.jpg", "IMG_0001.jpg"]
    assert scene.find_photo("IMG_0001") is scene.photos[1]
    assert scene.find_photo("IMG_0001.jpg") is scene.photos[1]
    assert scene.find_photo("IMG_9") is None


def test_image_without_orientation_is_skipped_with_a_warning(tmp_path):
    write_scene(tmp_path, 2)
    write_image(tmp_path / "images" / "EXTRA.jpg", SMALL_CAL.width, SMALL_CAL.height)
    scene = load_scene(tmp_path)
    assert len(scene.photos) == 2
    assert len(scene.warnings) == 1 and "EXTRA.jpg" in scene.warnings[0] and "skipped" in scene.warnings[0]


def test_photo_id_without_image_names_the_exterior_line(tmp_path):
    write_scene(tmp_path, 3)
    (tmp_path / "images" / "IMG_0001.jpg").unlink()
    msg = error_of(load_scene, tmp_path)
    assert msg.startswith(f"{tmp_path / 'exterior.txt'}:4: ") and "'IMG_0001' has no image" in msg


def test_image_size_must_equal_the_calibration(tmp_path):
    write_scene(tmp_path, 2)
    bad = write_image(tmp_path / "images" / "IMG_0001.jpg", 48, 64)
    msg = error_of(load_scene, tmp_path)
    assert msg.startswith(f"{bad}: ") and "48 x 64" in msg and "64 x 48" in msg
    assert str(tmp_path / "calibration.xml") in msg


def test_exif_rotated_jpeg_is_refused(tmp_path):
    write_scene(tmp_path, 2)
    bad = write_image(tmp_path / "images" / "IMG_0000.jpg", 64, 48, exif_orientation=6)
    msg = error_of(load_scene, tmp_path)
    assert msg.startswith(f"{bad}: ") and "EXIF orientation is 6" in msg


def test_exif_orientation_one_is_fine(tmp_path):
    write_scene(tmp_path, 1, image_data=image_bytes(64, 48, exif_orientation=1))
    assert len(load_scene(tmp_path).photos) == 1


def test_broken_image_header_is_a_scene_error(tmp_path):
    write_scene(tmp_path, 2)
    bad = tmp_path / "images" / "IMG_0001.jpg"
    bad.write_bytes(b"\xff\xd8\xff\xe0garbage")
    assert error_of(load_scene, tmp_path).startswith(f"{bad}: ")


def test_a_file_matched_by_two_sensor_globs_is_rejected(tmp_path):
    write_scene(tmp_path, 2)
    (tmp_path / "scene.toml").write_text(scene_toml([
        {"calibration": "calibration.xml", "images": "images/*.jpg"},
        {"calibration": "calibration.xml", "images": "images/IMG_0001.*"}]))
    msg = error_of(load_scene, tmp_path)
    assert msg.startswith(f"{tmp_path / 'scene.toml'}:") and "exactly one sensor" in msg


def test_two_sensors_each_with_their_own_calibration(tmp_path):
    write_scene(tmp_path, 2)
    big = Calibration(width=80, height=60, f=90.0)
    write_calibration(tmp_path / "oblique.xml", big)
    write_image(tmp_path / "obl" / "OBL_1.png", 80, 60)
    lines = (tmp_path / "exterior.txt").read_text().splitlines()
    lines.append(opk_line("OBL_1", (500000.0, 4399900.0, 150.0), 45.0, 0.0, 0.0))
    (tmp_path / "exterior.txt").write_text("\n".join(lines) + "\n")
    (tmp_path / "scene.toml").write_text(scene_toml([
        {"calibration": "calibration.xml", "images": "images/*.jpg", "label": "nadir"},
        {"calibration": "oblique.xml", "images": "obl/*.png", "label": "forward"}]))
    scene = load_scene(tmp_path)
    assert [s.label for s in scene.sensors] == ["nadir", "forward"]
    obl = scene.find_photo("OBL_1")
    assert obl.sensor == 1 and obl.calibration == big


@pytest.mark.parametrize("extra,table_line,key", [
    ("[bake]\ntexel_sise = 0.2\n", 12, "texel_sise"),
    ("colour = 1\n", None, "colour"),
])
def test_unknown_scene_toml_keys_are_errors(tmp_path, extra, table_line, key):
    write_scene(tmp_path, 1)
    text = (tmp_path / "scene.toml").read_text()
    if extra.startswith("["):
        text += extra
    else:
        text = extra + text
    (tmp_path / "scene.toml").write_text(text)
    msg = error_of(load_scene, tmp_path)
    line = table_line if table_line else 1
    assert msg.startswith(f"{tmp_path / 'scene.toml'}:{line}: ") and repr(key) in msg


def test_unknown_sensor_key_names_its_line(tmp_path):
    write_scene(tmp_path, 1)
    text = (tmp_path / "scene.toml").read_text().replace('images = "images/*.jpg"', 'images = "images/*.jpg"\nlabl = "x"')
    (tmp_path / "scene.toml").write_text(text)
    msg = error_of(load_scene, tmp_path)
    assert msg.startswith(f"{tmp_path / 'scene.toml'}:7: ") and "'labl'" in msg and "did you mean 'label'" in msg


@pytest.mark.parametrize("bake,expect", [
    ({"texel_size": 0.0}, "texel_size = 0.0 is outside"),
    ({"texel_size": -1}, "outside"),
    ({"texel_size": "0.1"}, "must be a float"),
    ({"max_incidence_deg": 95.0}, "outside (0, 90]"),
    ({"max_incidence_deg": True}, "must be a float"),
])
def test_bake_settings_are_validated(tmp_path, bake, expect):
    write_scene(tmp_path, 1, bake=bake)
    msg = error_of(load_scene, tmp_path)
    assert msg.startswith(f"{tmp_path / 'scene.toml'}:") and expect in msg


def test_bake_settings_are_read(tmp_path):
    scene = load_scene(write_scene(tmp_path, 1, bake={"texel_size": 0.25, "max_incidence_deg": 70}))
    assert scene.settings == BakeSettings(texel_size=0.25, max_incidence_deg=70.0)


def test_toml_syntax_error_names_the_line(tmp_path):
    write_scene(tmp_path, 1)
    (tmp_path / "scene.toml").write_text('[buildings]\npath = "buildings.obj\n')
    msg = error_of(load_scene, tmp_path)
    assert msg.startswith(f"{tmp_path / 'scene.toml'}:2: TOML syntax error")


def test_missing_scene_folder_is_a_scene_error(tmp_path):
    assert "not found" in error_of(load_scene, tmp_path / "nowhere")


def test_images_glob_matching_nothing_is_an_error(tmp_path):
    write_scene(tmp_path, 1)
    (tmp_path / "scene.toml").write_text(scene_toml([{"calibration": "calibration.xml", "images": "imgs/*.jpg"}]))
    assert "matches no file" in error_of(load_scene, tmp_path)


def test_photo_load_decodes_rgb_uint8_lazily(tmp_path):
    write_scene(tmp_path, 1, image_ext=".png", image_data=image_bytes(64, 48, fmt="PNG", color=(10, 20, 30)))
    photo = load_scene(tmp_path).photos[0]
    assert isinstance(photo.image, type(tmp_path))
    pixels = photo.load()
    assert pixels.shape == (48, 64, 3) and pixels.dtype == np.uint8
    assert tuple(pixels[0, 0]) == (10, 20, 30)


@pytest.mark.parametrize("mode,value,expect", [("L", 77, 77), ("RGBA", (1, 2, 3, 4), (1, 2, 3)), ("I;16", 0xAB12, 0xAB)])
def test_photo_load_converts_modes_to_rgb(tmp_path, mode, value, expect):
    from PIL import Image

    path = tmp_path / "img.png"
    Image.new(mode, (64, 48), value).save(path)
    scene = make_scene([_square()], [("p", SMALL_CAL, _eo(), path)])
    pixels = scene.photos[0].load()
    assert pixels.shape == (48, 64, 3) and pixels.dtype == np.uint8
    assert tuple(pixels[5, 5]) == (expect if isinstance(expect, tuple) else (expect,) * 3)


def test_facades_come_from_extract_facades(tmp_path):
    scene = load_scene(write_scene(tmp_path, 1))
    kinds = sorted(f.kind for f in scene.facades)
    assert kinds.count("wall") == 8 and kinds.count("roof") == 2 and kinds.count("floor") == 2
    assert scene.facades is scene.facades   # computed once


# ---------------------------------------------------------------------------------- make_scene


def _eo(z=100.0):
    return ExteriorOrientation.from_opk((500000.0, 4400000.0, z), 0.0, 0.0, 0.0)


def _square():
    v = np.array([[499990.0, 4399990.0, 0.0], [500010.0, 4399990.0, 0.0], [500010.0, 4400010.0, 4.0],
                  [499990.0, 4400010.0, 4.0]])
    return v, np.array([[0, 1, 2], [0, 2, 3]])


def test_make_scene_takes_tuples_trimesh_and_buildings():
    trimesh = pytest.importorskip("trimesh")
    v, f = _square()
    mesh = trimesh.Trimesh(v + [100.0, 0, 0], f, process=False)
    bld = Building("given", v + [0, 100.0, 0], f)
    img = np.zeros((48, 64, 3), np.uint8)
    scene = make_scene([(v, f), mesh, bld], [("b", SMALL_CAL, _eo(), img), ("a", SMALL_CAL, _eo(120), img)])
    assert [b.name for b in scene.buildings] == ["building1", "building2", "given"]
    assert all(b.vertices.dtype == np.float64 and b.faces.dtype == np.int64 for b in scene.buildings)
    assert [p.id for p in scene.photos] == ["a", "b"] and len(scene.sensors) == 1
    np.testing.assert_array_equal(scene.origin, local_origin(scene.buildings))
    np.testing.assert_array_equal(scene.origin, [500050.0, 4400050.0, 2.0])
    assert scene.photos[0].load() is img


def test_make_scene_origin_and_settings_can_be_given():
    v, f = _square()
    scene = make_scene([(v, f)], [], settings={"texel_size": 0.5}, origin=(1, 2, 3))
    assert scene.settings.texel_size == 0.5
    np.testing.assert_array_equal(scene.origin, [1.0, 2.0, 3.0])


def test_make_scene_rejects_array_of_the_wrong_size():
    msg = error_of(make_scene, [_square()], [("p", SMALL_CAL, _eo(), np.zeros((64, 48, 3), np.uint8))])
    assert "'p'" in msg and "48 x 64" in msg and "64 x 48" in msg


def test_make_scene_rejects_nan_in_the_orientation():
    eo = ExteriorOrientation((500000.0, np.nan, 100.0), np.eye(3))
    msg = error_of(make_scene, [_square()], [("p", SMALL_CAL, eo, np.zeros((48, 64, 3), np.uint8))])
    assert "'p'" in msg and "non-finite" in msg


def test_make_scene_rejects_a_non_rotation():
    eo = ExteriorOrientation((500000.0, 4400000.0, 100.0), np.eye(3) * 2)
    assert "not a proper rotation" in error_of(make_scene, [_square()], [("p", SMALL_CAL, eo, np.zeros((48, 64, 3), np.uint8))])


def test_make_scene_checks_image_file_headers(tmp_path):
    path = write_image(tmp_path / "p.jpg", 40, 30)
    msg = error_of(make_scene, [_square()], [("p", SMALL_CAL, _eo(), path)])
    assert msg.startswith(f"{path}: ") and "40 x 30" in msg


def test_make_scene_rejects_degenerate_faces():
    v, _ = _square()
    assert "degenerate" in error_of(make_scene, [(v, np.array([[0, 1, 1]]))], [])


def test_make_scene_rejects_duplicate_ids():
    img = np.zeros((48, 64, 3), np.uint8)
    assert "duplicate" in error_of(make_scene, [_square()], [("p", SMALL_CAL, _eo(), img), ("p", SMALL_CAL, _eo(), img)])


# ---------------------------------------------------------------------------------- laziness
# (the speed itself is measured by benchmarks/info.py, not asserted here)


def test_loading_a_thousand_photos_decodes_none_of_them(tmp_path, monkeypatch):
    write_scene(tmp_path, 1000)
    import fxtex.scene as scene_module

    def no_decode(*a, **k):
        raise AssertionError("load_scene decoded a photo")

    monkeypatch.setattr(scene_module, "decode_image", no_decode)
    scene = load_scene(tmp_path)
    assert len(scene.photos) == 1000
    assert all(isinstance(p.image, Path) for p in scene.photos)


def _png_header_only(path, width, height):
    """A PNG whose IHDR claims width x height (the pixel data is not there: header reads only)."""
    import struct
    import zlib

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
                     + chunk(b"IDAT", b""))
    return path


def test_aerial_frames_beyond_pils_bomb_limit_are_read(tmp_path, recwarn):
    from fxtex.scene.images import read_image_size

    assert read_image_size(_png_header_only(tmp_path / "big.png", 26460, 17004)) == (26460, 17004)  # 450 MP
    assert not [w for w in recwarn if "decompression" in str(w.message).lower()]


def test_absurd_image_header_is_refused(tmp_path):
    from fxtex.scene.images import read_image_size

    path = _png_header_only(tmp_path / "huge.png", 100000, 100000)
    msg = error_of(read_image_size, path)
    assert msg.startswith(f"{path}: ") and "MAX_PHOTO_PIXELS" in msg


def test_unreadable_files_are_scene_errors(tmp_path, monkeypatch):
    import pathlib

    write_scene(tmp_path, 1)
    real = pathlib.Path.read_bytes
    target = tmp_path / "exterior.txt"

    def read_bytes(self):
        if self == target:
            raise PermissionError(13, "Permission denied", str(self))
        return real(self)

    monkeypatch.setattr(pathlib.Path, "read_bytes", read_bytes)
    msg = error_of(load_scene, tmp_path)
    assert msg.startswith(f"{target}: ") and "Permission denied" in msg


def test_unusable_photos_can_be_skipped_instead_of_failing(tmp_path):
    """A render farm loads a scene with a missing and an unreadable photo, and goes on without them."""
    from scenefiles import write_scene

    root = write_scene(tmp_path, n_photos=4)
    (root / "images" / "IMG_0001.jpg").unlink()
    (root / "images" / "IMG_0002.jpg").write_bytes(b"not a jpeg at all")
    with pytest.raises(SceneError):
        load_scene(root)
    scene = load_scene(root, skip_unusable_photos=True)
    assert [p.id for p in scene.photos] == ["IMG_0000", "IMG_0003"]
    files = {s["photo"]: s for s in scene.skipped}
    assert files["IMG_0001"]["file"].endswith("IMG_0001.jpg") and files["IMG_0001"]["reason"] == "image not found"
    assert files["IMG_0002"]["file"].endswith("IMG_0002.jpg") and files["IMG_0002"]["reason"]
    assert sum("skipped" in w for w in scene.warnings) == 2


def test_skipping_never_hides_a_size_that_contradicts_the_calibration(tmp_path):
    from scenefiles import image_bytes, write_scene

    root = write_scene(tmp_path, n_photos=2)
    (root / "images" / "IMG_0001.jpg").write_bytes(image_bytes(10, 10))
    with pytest.raises(SceneError, match="calibration"):
        load_scene(root, skip_unusable_photos=True)


def test_make_scene_warns_as_load_scene_does():
    from dataclasses import replace

    v, f = _square()
    img = np.zeros((48, 64, 3), np.uint8)
    assert make_scene([(v, f)], [("p", SMALL_CAL, _eo(), img)]).warnings == []
    folding = replace(SMALL_CAL, k1=1e30)
    scene = make_scene([(v, f), (v + [1e7, 0.0, 0.0], f)],
                       [("p", SMALL_CAL, _eo(), img), ("q", folding, _eo(), img), ("r", folding, _eo(110), img)])
    fold, far = scene.warnings           # one per calibration, then the far building
    assert fold.startswith("photos[1] ('q') calibration: the lens distortion (k1 = 1e+30) folds the frame: ")
    assert far.startswith("buildings: 1 of 2 building(s) lie far from every photo (")
    assert far.endswith("the other buildings precision and the bake time") and "): make_scene buildings[1]. Another" in far
