"""The scene: buildings, sensors, photos with exterior orientations, and the local origin.

``load_scene(path)`` reads a scene folder (shared/scene-format.md); ``make_scene(...)`` builds the
same ``Scene`` in Python from arrays, meshes and images, for users baking inside their own code.

Both validate the same way: every photo has an orientation, finite and a proper rotation; every
image's pixel grid equals its sensor's calibration (header only, no decode; EXIF-rotated photos
are refused, pitfall P14). Errors are SceneError ``"<file>:<line>: <what>"``.
"""
from __future__ import annotations

import codecs
import difflib
import glob
import logging
import math
import os
import re
import threading
import tomllib
import warnings as _pywarnings
from contextlib import contextmanager
from dataclasses import dataclass, field, fields
from functools import cached_property
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from .camera import Calibration, Camera, ExteriorOrientation
from .errors import SceneError
from .settings import BakeSettings, validate_settings

log = logging.getLogger(__name__)

SCENE_FILE = "scene.toml"
#: EXIF tag 0x0112: 1 = the stored pixel grid is upright. Anything else means viewers rotate or
#: mirror the photo, and its grid may not match the calibration (conventions.md P14).
EXIF_ORIENTATION_TAG = 0x0112
#: max |M M^T - I| for an orientation given to make_scene to count as a rotation.
ROTATION_TOLERANCE = 1e-6
#: How many file names a warning about skipped images lists before "...".
WARNING_NAME_LIMIT = 5
#: Largest photo accepted, pixels. Aerial frames exceed PIL's decompression-bomb default (89 MP
#: warning, 179 MP error): e.g. 280 MP and 450 MP nadir heads. A header claiming more is refused.
MAX_PHOTO_PIXELS = 1_000_000_000
_PIL_OPEN_LOCK = threading.Lock()
#: Most PNG chunks / JPEG markers before the image data (real photos: a few dozen).
MAX_HEADER_SEGMENTS = 10_000
#: Largest scene.toml read, bytes (a real one is well under 10 KB; tomllib is slow on huge arrays).
MAX_TOML_BYTES = 64 * 1024

@dataclass(frozen=True)
class Building:
    """One building model.

    vertices : (n, 3) float64, world metres (E, N, H), exactly as read.
    faces : (m, 3) int64 triangle vertex indices (the input's polygons fan-triangulated).
    source : where it came from, for messages ("buildings.obj: object b07").
    face_lines : (m,) int64 input line of each triangle's polygon (0 where unknown)."""

    name: str
    vertices: np.ndarray
    faces: np.ndarray
    source: str = ""
    face_lines: np.ndarray | None = None


@dataclass(frozen=True)
class Sensor:
    """One physical camera: its calibration and where it came from (the calibration file)."""

    label: str
    calibration: Calibration
    source: str = ""


@dataclass
class Photo:
    """One oriented photo. ``image`` is a path (decoded only on ``load()``) or an (h, w, 3) uint8 array.

    id : the PhotoID of the orientation file (camera label).
    sensor : index into Scene.sensors."""

    id: str
    sensor: int
    exterior: ExteriorOrientation
    image: Path | np.ndarray
    calibration: Calibration

    @property
    def camera(self) -> Camera:
        return Camera(self.calibration, self.exterior)

    @property
    def name(self) -> str:
        """The image's file name, or the id for an in-memory image."""
        return self.image.name if isinstance(self.image, Path) else self.id

    def load(self) -> np.ndarray:
        """Decode the photo: (h, w, 3) uint8 RGB, row 0 at the top, the stored pixel grid (no EXIF
        rotation). An in-memory image is returned as is (not copied)."""
        if isinstance(self.image, np.ndarray):
            return self.image
        pixels = decode_image(self.image)
        cal = self.calibration
        if pixels.shape[:2] != (cal.height, cal.width):
            raise SceneError(f"{self.image}: decoded image is {pixels.shape[1]} x {pixels.shape[0]} px, "
                             f"its calibration says {cal.width} x {cal.height} px")
        return pixels


@dataclass
class Scene:
    """Everything a bake reads. ``origin`` (3,) float64 world metres is the local origin that every
    float32/GPU stage subtracts first (the buildings' bounding-box centre rounded to whole metres).

    photos are sorted by id; ``files`` names the inputs ("scene", "buildings", "exterior") when
    the scene was loaded from a folder."""

    buildings: list[Building]
    sensors: list[Sensor]
    photos: list[Photo]
    origin: np.ndarray
    settings: BakeSettings = field(default_factory=BakeSettings)
    root: Path | None = None
    warnings: list[str] = field(default_factory=list)
    files: dict[str, Path] = field(default_factory=dict)
    #: photos left out by load_scene(skip_unusable_photos=True): {"photo", "file", "reason"}
    skipped: list[dict] = field(default_factory=list)

    @cached_property
    def facades(self) -> list:
        """The planar facades (walls, roofs, floors) of all buildings at ``settings.texel_size``
        (fxtex.facades.extract_facades; computed once)."""
        from .facades import extract_facades

        return extract_facades(self.buildings, self.settings.texel_size)

    @property
    def bounds(self) -> np.ndarray:
        """(2, 3) float64 world metres: min and max corner of all building vertices."""
        return _bounds(self.buildings)

    def find_photo(self, name: str) -> Photo | None:
        """The photo whose id, or image file name, equals ``name`` with or without its extension."""
        for key in (lambda p: p.id, lambda p: p.name, lambda p: Path(p.id).stem, lambda p: Path(p.name).stem):
            for candidate in (name, Path(name).stem):
                hits = [p for p in self.photos if key(p) == candidate]
                if len(hits) == 1:
                    return hits[0]
        return None


# ---------------------------------------------------------------------------------------------
# images


def _check_header_segments(path: Path) -> None:
    """Refuse a PNG or JPEG with more than MAX_HEADER_SEGMENTS chunks / markers before its
    image data: PIL walks them in Python (~10 us each), so a few MB of empty chunks would make
    one header read take seconds. Real photos have a few dozen. Other formats pass unchecked."""
    with open(path, "rb") as f:
        head = f.read(8)
        n = 0
        if head == b"\x89PNG\r\n\x1a\n":
            while n <= MAX_HEADER_SEGMENTS:
                rec = f.read(8)
                if len(rec) < 8 or rec[4:8] == b"IDAT":
                    return
                f.seek(int.from_bytes(rec[:4], "big") + 4, os.SEEK_CUR)
                n += 1
        elif head[:2] == b"\xff\xd8":
            f.seek(2)
            while n <= MAX_HEADER_SEGMENTS:
                rec = f.read(2)
                if len(rec) < 2 or rec[0] != 0xFF:
                    return                                   # PIL names what is wrong
                if rec[1] == 0xFF:                           # fill byte
                    f.seek(-1, os.SEEK_CUR)
                    continue
                if rec[1] == 0xDA:                           # start of scan: the header ends
                    return
                if not (0xD0 <= rec[1] <= 0xD7 or rec[1] == 0x01):
                    size = f.read(2)
                    if len(size) < 2:
                        return
                    f.seek(int.from_bytes(size, "big") - 2, os.SEEK_CUR)
                n += 1
        else:
            return
    what = "chunks" if head.startswith(b"\x89PNG") else "markers"
    raise SceneError(f"{path}: more than {MAX_HEADER_SEGMENTS} {what} before the image data: not a photo from a camera")


def _open_image(path: Path):
    """PIL.Image.open with PIL's decompression-bomb limit replaced by MAX_PHOTO_PIXELS for this
    call (PIL's module-global limit is lifted under a lock, only while the header is parsed).
    A PNG / JPEG header of more than MAX_HEADER_SEGMENTS segments is refused first."""
    from PIL import Image

    _check_header_segments(path)
    with _PIL_OPEN_LOCK:
        saved = Image.MAX_IMAGE_PIXELS
        Image.MAX_IMAGE_PIXELS = None
        try:
            im = Image.open(path)
        finally:
            Image.MAX_IMAGE_PIXELS = saved
    w, h = im.size
    if w * h > MAX_PHOTO_PIXELS:
        im.close()
        raise SceneError(f"{path}: image header claims {w} x {h} px, more than MAX_PHOTO_PIXELS = {MAX_PHOTO_PIXELS}")
    return im


def read_image_size(path: Path) -> tuple[int, int]:
    """(width, height) in pixels from the image header only (no decode); SceneError on an
    unreadable header or an EXIF orientation other than 1 (pitfall P14)."""
    from PIL import Image

    with _image_errors(path, "cannot read image header"), _pywarnings.catch_warnings():
        # PIL warns (to stderr) on damaged EXIF and TIFF tags it skips; the size is what matters here
        _pywarnings.simplefilter("ignore")
        with _open_image(path) as im:
            size = im.size
            # The base-class getexif reads the header's EXIF only: PNG's override decodes the whole
            # image to look for an eXIf chunk after the pixels (the PNG spec puts it before them).
            orientation = Image.Image.getexif(im).get(EXIF_ORIENTATION_TAG, 1)
    if orientation != 1:
        raise SceneError(f"{path}: EXIF orientation is {orientation}, not 1: viewers show this photo rotated or "
                         "mirrored while Metashape calibrates the stored pixel grid; re-save it upright without "
                         "the orientation tag")
    return int(size[0]), int(size[1])


def decode_image(path: Path) -> np.ndarray:
    """Decode an image file to (h, w, 3) uint8 RGB, row 0 at the top, the stored pixel grid.

    The one place photos are decoded (a later byte-budget cache wraps this function). 16-bit
    grey images keep their 8 high bits (mode "I" is taken as 16-bit, as older PIL reads 16-bit
    PNGs); grey, palette, CMYK and alpha images are converted to RGB."""
    with _image_errors(path, "cannot decode image"), _open_image(path) as im:
        if im.mode in ("I;16", "I;16B", "I;16L", "I"):
            grey = np.clip(np.asarray(im, dtype=np.int64), 0, 65535) >> 8
            return np.repeat(grey.astype(np.uint8)[:, :, None], 3, axis=2)
        if im.mode != "RGB":
            im = im.convert("RGB")
        pixels = np.asarray(im, dtype=np.uint8)
    return np.ascontiguousarray(pixels)


@contextmanager
def _image_errors(path: Path, doing: str):
    """Any error reading ``path`` as one SceneError "<path>: <doing>: <why>" (a missing file:
    "<path>: image not found"); PIL raises assorted errors (SyntaxError, struct.error, ...) on
    broken files."""
    try:
        yield
    except SceneError:
        raise
    except FileNotFoundError:
        raise SceneError(f"{path}: image not found") from None
    except OSError as exc:
        raise SceneError(f"{path}: {doing}: {exc.strerror or exc}") from None
    except Exception as exc:
        raise SceneError(f"{path}: {doing}: {type(exc).__name__}: {exc}") from None


def _check_image_size(path: Path, cal: Calibration, cal_source: str) -> None:
    w, h = read_image_size(path)
    if (w, h) != (cal.width, cal.height):
        raise SceneError(f"{path}: image is {w} x {h} px but its calibration {cal_source} says "
                         f"{cal.width} x {cal.height} px")


# ---------------------------------------------------------------------------------------------
# scene.toml


def _toml_key_line(text: str, table: str | None, key: str, index: int | None = None) -> int | None:
    """Best-effort line of ``key`` in ``[table]`` (the ``index``-th ``[[table]]``); None if not found.
    tomllib keeps no positions, and a message must still name the line."""
    current: str | None = None
    counts: dict[str, int] = {}
    key_re = re.compile(r"""^\s*["']?%s["']?\s*=""" % re.escape(key))
    for lineno, line in enumerate(text.splitlines(), start=1):
        header = re.match(r"^\s*\[\[\s*([^\]]+?)\s*\]\]", line) or re.match(r"^\s*\[\s*([^\]]+?)\s*\]", line)
        if header:
            current = header.group(1).strip("\"' ")
            counts[current] = counts.get(current, -1) + (1 if line.lstrip().startswith("[[") else 0)
            if table is None and current.split(".")[0] == key:
                return lineno
            continue
        if current == table and key_re.match(line) and (index is None or counts.get(table, 0) == index):
            return lineno
    return None


class _Toml:
    """scene.toml's text and parsed content, for messages that name file and line."""

    def __init__(self, path: Path):
        self.path = path
        try:
            data = path.read_bytes()
        except FileNotFoundError:
            raise SceneError(f"{path}: scene file not found") from None
        except OSError as exc:
            raise SceneError(f"{path}: cannot read scene file: {exc.strerror or exc}") from None
        if len(data) > MAX_TOML_BYTES:
            raise SceneError(f"{path}: scene file is {len(data)} bytes, more than {MAX_TOML_BYTES}: "
                             "not a scene.toml (it names a few files and settings)")
        if data.startswith(codecs.BOM_UTF8):          # Notepad writes one; TOML does not allow it
            data = data[len(codecs.BOM_UTF8):]
        try:
            self.text = data.decode("utf-8")
        except UnicodeDecodeError as exc:
            line = data.count(b"\n", 0, exc.start) + 1
            utf16 = data.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE))
            raise SceneError(f"{path}:{line}: not UTF-8 text" + ("; it is UTF-16 (Notepad's 'Unicode'): save it as "
                                                                  "UTF-8" if utf16 else "")) from None
        try:
            self.data = tomllib.loads(self.text)
        except RecursionError:
            raise SceneError(f"{path}: TOML syntax error: arrays or tables nested too deeply") from None
        except tomllib.TOMLDecodeError as exc:
            msg = str(exc)
            m = re.search(r"\(at line (\d+), column (\d+)\)", msg)
            where = f"{path}:{m.group(1)}" if m else f"{path}"
            msg = re.sub(r"\s*\(at line \d+, column \d+\)", "", msg) + (f" (column {m.group(2)})" if m else "")
            raise SceneError(f"{where}: TOML syntax error: {msg}") from None

    def where(self, table: str | None, key: str, index: int | None = None) -> str:
        line = _toml_key_line(self.text, table, key, index)
        return f"{self.path}:{line}" if line else f"{self.path}"

    def error(self, table: str | None, key: str, what: str, index: int | None = None) -> SceneError:
        return SceneError(f"{self.where(table, key, index)}: {what}")

    def check_keys(self, table: str | None, values: Mapping[str, Any], known: Iterable[str],
                   index: int | None = None) -> None:
        known = sorted(known)
        for key in values:
            if key not in known:
                close = difflib.get_close_matches(key, known, n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                name = f"[{table}]" if table else "the top level"
                raise self.error(table, key, f"unknown key {key!r} in {name} (known: {', '.join(known)}){hint}", index)

    def table(self, name: str, required: bool = True) -> dict:
        value = self.data.get(name)
        if value is None:
            if required:
                raise SceneError(f"{self.path}: missing [{name}] table")
            return {}
        if not isinstance(value, dict):
            raise self.error(None, name, f"{name!r} must be a table ([{name}])")
        return value

    def string(self, table: str, values: Mapping[str, Any], key: str, index: int | None = None,
               required: bool = True) -> str | None:
        value = values.get(key)
        if value is None:
            if required:
                label = f"[[{table}]] #{index + 1}" if index is not None else f"[{table}]"
                line = _toml_key_line(self.text, None, table) if index is None else None
                raise SceneError(f"{self.path}{':' + str(line) if line else ''}: {label} has no {key!r}")
            return None
        if not isinstance(value, str) or not value.strip():
            raise self.error(table, key, f"[{table}] {key} must be a non-empty string, got {value!r}", index)
        return value

    def existing_file(self, root: Path, table: str, values: Mapping[str, Any], key: str,
                      index: int | None = None) -> Path:
        """``root / values[key]``, which must be an existing file (else the message names both the
        missing file and the scene.toml line that names it)."""
        path = root / self.string(table, values, key, index)
        if not path.is_file():
            what = "is a folder, not a file" if path.is_dir() else "not found"
            raise SceneError(f"{path}: {what} (named by {self.where(table, key, index)})")
        return path


def _validate_settings(values: Mapping[str, Any], where) -> BakeSettings:
    """BakeSettings from [bake] values, by the one validator of every source (settings.validate_settings).
    ``where(key)`` gives the "file:line" prefix for a message."""
    return validate_settings(values, where)


_SENSOR_KEYS = {"calibration", "images", "label", "allow_old_format"}


def load_scene(path: str | Path, *, skip_unusable_photos: bool = False) -> Scene:
    """Read a scene folder (or its scene.toml) into a Scene.

    Reads the buildings, each sensor's calibration, the exterior orientations, and every matched
    image's header (size and EXIF orientation; nothing is decoded). Images with no orientation
    are skipped with a warning (``Scene.warnings``). Raises SceneError naming file and line.

    skip_unusable_photos : a photo whose image is missing or whose header cannot be read is left
    out (listed in ``Scene.skipped`` and the warnings) instead of failing the load, as a render
    farm run wants; an image whose size contradicts its calibration still fails."""
    path = Path(path)
    toml_path = path / SCENE_FILE if path.is_dir() else path
    root = toml_path.parent
    doc = _Toml(toml_path)
    doc.check_keys(None, doc.data, ("buildings", "sensors", "exterior", "bake"))

    buildings_t = doc.table("buildings")
    doc.check_keys("buildings", buildings_t, ("path",))
    exterior_t = doc.table("exterior")
    doc.check_keys("exterior", exterior_t, ("path",))
    bake_t = doc.table("bake", required=False)
    settings = _validate_settings(bake_t, lambda key: doc.where("bake", key))
    sensors_t = doc.data.get("sensors")
    if not sensors_t:
        raise SceneError(f"{toml_path}: no [[sensors]] table (each gives a calibration and an images glob)")
    if not isinstance(sensors_t, list) or not all(isinstance(s, dict) for s in sensors_t):
        raise doc.error(None, "sensors", "sensors must be an array of tables ([[sensors]])")

    warnings: list[str] = []

    # Buildings: fxtex.formats.mesh validates them (file:line on degenerate faces etc.).
    from .formats.mesh import read_buildings

    buildings_path = doc.existing_file(root, "buildings", buildings_t, "path")
    buildings = read_buildings(buildings_path)
    if not buildings:
        raise SceneError(f"{buildings_path}: no buildings")

    # Sensors and their images.
    from .formats.metashape_xml import read_calibration

    sensors: list[Sensor] = []
    images: list[tuple[Path, int]] = []          # (image path, sensor index)
    owner: dict[str, int] = {}                   # absolute path -> sensor index
    for i, st in enumerate(sensors_t):
        doc.check_keys("sensors", st, _SENSOR_KEYS, index=i)
        pattern = doc.string("sensors", st, "images", index=i)
        label = doc.string("sensors", st, "label", index=i, required=False)
        allow_old = st.get("allow_old_format", False)
        if not isinstance(allow_old, bool):
            raise doc.error("sensors", "allow_old_format", f"allow_old_format must be true or false, got {allow_old!r}", i)
        cal_path = doc.existing_file(root, "sensors", st, "calibration", index=i)
        cal = read_calibration(cal_path, allow_old_format=allow_old)
        warnings.extend(distortion_warnings(cal, str(cal_path)))
        sensors.append(Sensor(label or "", cal, str(cal_path)))
        matches = sorted(glob.glob(os.path.join(glob.escape(str(root)), pattern), recursive=True))
        matches = [m for m in matches if os.path.isfile(m)]
        if not matches:
            raise doc.error("sensors", "images", f"sensor {i + 1}: images glob {pattern!r} matches no file in {root}", i)
        for m in matches:
            key = os.path.abspath(m)
            if key in owner:
                raise doc.error("sensors", "images", f"{m} matches the images globs of sensor {owner[key] + 1} and "
                                f"sensor {i + 1}; each photo must belong to exactly one sensor", i)
            owner[key] = i
            images.append((Path(m), i))
    sensors = _label_sensors(sensors)

    # Orientations, matched to images by file name with or without extension.
    from .formats.opk import read_opk

    exterior_path = doc.existing_file(root, "exterior", exterior_t, "path")
    records = read_opk(exterior_path, warnings=warnings)
    by_name: dict[str, list[int]] = {}
    by_stem: dict[str, list[int]] = {}
    for k, (img, _) in enumerate(images):
        by_name.setdefault(img.name, []).append(k)
        by_stem.setdefault(img.stem, []).append(k)
    used: dict[int, int] = {}                     # image index -> OPK line
    photos: list[Photo] = []
    skipped_photos: list[dict] = []
    for rec in records:
        hits = by_name.get(rec.photo_id) or by_stem.get(rec.photo_id) or []
        if not hits:
            why = (f"photo {rec.photo_id!r} has no image "
                   f"(no file named {rec.photo_id!r} or {rec.photo_id!r} + extension in the sensors' images globs)")
            if not skip_unusable_photos:
                raise SceneError(f"{exterior_path}:{rec.line}: {why}")
            skipped_photos.append({"photo": rec.photo_id, "file": _expected_image(root, sensors_t, rec.photo_id),
                                   "reason": "image not found", "line": rec.line})
            warnings.append(f"{exterior_path}:{rec.line}: {why}; skipped")
            continue
        if len(hits) > 1:
            names = ", ".join(str(images[k][0]) for k in hits)
            raise SceneError(f"{exterior_path}:{rec.line}: photo {rec.photo_id!r} matches {len(hits)} images: {names}")
        k = hits[0]
        if k in used:
            raise SceneError(f"{exterior_path}:{rec.line}: photo {rec.photo_id!r} names the same image "
                             f"{images[k][0]} as line {used[k]}")
        used[k] = rec.line
        img, s = images[k]
        sensor = sensors[s]
        try:
            _check_image_size(img, sensor.calibration, sensor.source)
        except SceneError as exc:
            # an unreadable header (corrupt or truncated file) can be skipped; a size that
            # contradicts the calibration is a configuration error and always stops the load
            if not skip_unusable_photos or "calibration" in str(exc):
                raise
            reason = str(exc)
            skipped_photos.append({"photo": rec.photo_id, "file": str(img), "line": rec.line,
                                   "reason": reason[len(str(img)) + 2:] if reason.startswith(f"{img}: ") else reason})
            warnings.append(f"{reason}; photo {rec.photo_id!r} skipped")
            continue
        photos.append(Photo(rec.photo_id, s, rec.exterior, img, sensor.calibration))

    for s, sensor in enumerate(sensors):
        skipped = [img.name for k, (img, si) in enumerate(images) if si == s and k not in used]
        if skipped:
            listed = ", ".join(skipped[:WARNING_NAME_LIMIT]) + (", ..." if len(skipped) > WARNING_NAME_LIMIT else "")
            msg = (f"{exterior_path}: no PhotoID names {len(skipped)} image(s) of sensor {sensor.label!r} "
                   f"({listed}): they have no orientation and are skipped; add their lines to the exterior "
                   "file or move them out of the images glob")
            log.info(msg)
            warnings.append(msg)

    photos.sort(key=lambda p: p.id)
    far = far_building_warning(buildings, photos, str(buildings_path))
    if far:
        log.info(far)
        warnings.append(far)
    return Scene(buildings=buildings, sensors=sensors, photos=photos, origin=local_origin(buildings),
                 settings=settings, root=root, warnings=warnings,
                 files={"scene": toml_path, "buildings": buildings_path, "exterior": exterior_path},
                 skipped=skipped_photos)


#: Warn when more than this fraction of a frame cannot be projected onto (distortion_warnings).
FOLDED_FRAME_FRACTION = 0.01
#: Warn when the distortion scales the frame's border by more than this factor (or 1 / it).
DISTORTION_SCALE_LIMIT = 4.0
#: A building is far from the photos when its nearest camera is more than FAR_FACTOR times the
#: photos' typical distance to the model and more than FAR_MIN_M away (far_building_warning).
FAR_FACTOR = 20.0
FAR_MIN_M = 5000.0
#: No aerial photo sees a model farther than this from every camera centre (metres).
FAR_MODEL_M = 50_000.0
#: Cameras sampled (strided) for the photos' typical distance to the model.
FAR_SAMPLE_CAMERAS = 16


def distortion_warnings(cal: Calibration, source: str) -> list[str]:
    """Warnings for a calibration whose distortion leaves part of the frame unusable.

    By camera.frame_projectability (a 33 x 33 grid over the frame, inverted at once): more than
    FOLDED_FRAME_FRACTION of the frame past the radial fold-back or not invertible (no world
    point lands there: e.g. k1 = 1e30, 0 % coverage), or the frame's border scaled by more than
    DISTORTION_SCALE_LIMIT (the photo sees a field of view that many times too small or large).
    ``source`` names the calibration file in the message."""
    from .camera import frame_projectability

    fp = frame_projectability(cal)
    terms = ", ".join(f"{n} = {getattr(cal, n):g}" for n in ("k1", "k2", "k3", "k4", "p1", "p2", "p3", "p4")
                      if getattr(cal, n) != 0.0) or "no radial terms"
    out = []
    if fp.not_projectable > FOLDED_FRAME_FRACTION:
        where = ("everywhere but the principal point" if fp.from_radius < 0.05 else
                 f"beyond {100 * fp.from_radius:.0f}% of the half-diagonal from the principal point")
        out.append(f"{source}: the lens distortion ({terms}) folds the frame: {100 * fp.not_projectable:.1f}% of it "
                   f"({where}) is past the radial fold-back or cannot be inverted, so no world point lands there "
                   "and those pixels give no texture; check k1..k4 and p1..p4 (sign, units, a value in the wrong term)")
    elif math.isfinite(fp.border_scale) and not (1 / DISTORTION_SCALE_LIMIT <= fp.border_scale <= DISTORTION_SCALE_LIMIT):
        out.append(f"{source}: the lens distortion ({terms}) scales the frame's border by {fp.border_scale:.3g}x "
                   "(undistorted / distorted radius; a real frame lens stays near 1): check k1..k4 and p1..p4")
    for msg in out:
        log.info(msg)
    return out


def far_building_warning(buildings: Sequence[Building], photos: Sequence[Photo], source: str) -> str | None:
    """A warning naming the buildings that lie far from every photo (another coordinate system?).

    Rule: d_ref = the median, over at most FAR_SAMPLE_CAMERAS strided cameras, of the distance from
    the camera to the nearest building centre (bounding-box centre): the photos' typical distance
    to the model. A building is far when the distance from its centre to the box around all
    camera centres exceeds max(FAR_FACTOR * d_ref, FAR_MIN_M) (a lower bound of its distance to
    the nearest camera). If every building is more than FAR_MODEL_M from that box (the whole model
    off, so d_ref is no reference), it says so instead. All in world
    metres, 3D. ``source`` names the buildings file. None when nothing is far or there are no photos."""
    if not photos or not buildings:
        return None
    sizes = np.array([len(b.vertices) for b in buildings])
    starts = np.r_[0, np.cumsum(sizes)[:-1]]
    every = np.concatenate([b.vertices for b in buildings])
    centres = 0.5 * (np.minimum.reduceat(every, starts, axis=0) + np.maximum.reduceat(every, starts, axis=0))
    cams = np.array([p.exterior.position for p in photos])
    sample = cams[:: max(1, len(cams) // FAR_SAMPLE_CAMERAS)]
    with np.errstate(over="ignore", invalid="ignore"):       # 1e300 m coordinates: inf is far enough
        # squared distances sample x buildings as |s|^2 - 2 s.c + |c|^2, relative to a camera (precision)
        c = centres - cams[0]
        q = sample - cams[0]
        d2 = (q * q).sum(axis=1)[:, None] - 2.0 * (q @ c.T) + (c * c).sum(axis=1)[None, :]
        d_ref = float(np.median(np.sqrt(np.maximum(d2.min(axis=1), 0.0))))
        lo, hi = cams.min(axis=0), cams.max(axis=0)
        d_box = np.linalg.norm(np.maximum(0.0, np.maximum(lo - centres, centres - hi)), axis=1)
    limit = max(FAR_FACTOR * d_ref, FAR_MIN_M)
    far = np.flatnonzero(d_box > limit)
    if d_box.min() > FAR_MODEL_M:
        return (f"{source}: every building is more than {d_box.min():.3g} m from the box around the cameras "
                "(another coordinate system or unit than the exterior file?): no photo can texture the model")
    if not len(far):
        return None
    names = ", ".join(buildings[i].source or buildings[i].name for i in far[:WARNING_NAME_LIMIT])
    more = ", ..." if len(far) > WARNING_NAME_LIMIT else ""
    return (f"{source}: {len(far)} of {len(buildings)} building(s) lie far from every photo ({d_box[far].min():.3g} m "
            f"or more from the cameras, which are typically {d_ref:.3g} m from the model): {names}{more}. Another "
            "coordinate system? They get no texture, widen the model's extent and move the local origin, which costs "
            "the other buildings precision and the bake time")


def _expected_image(root: Path, sensors_t: list, photo_id: str) -> str:
    """Where a missing photo was looked for: the first images glob with its '*' as the PhotoID."""
    pattern = str(sensors_t[0].get("images", "*")) if sensors_t else "*"
    if Path(photo_id).suffix or "*" not in pattern:
        return str(root / Path(pattern).parent / photo_id)
    return str(root / pattern.replace("*", photo_id, 1))


def _label_sensors(sensors: list[Sensor]) -> list[Sensor]:
    """Give unlabelled sensors their calibration file's stem; make labels unique with #n."""
    out, seen = [], set()
    for i, s in enumerate(sensors):
        label = s.label or (Path(s.source).stem if s.source else f"sensor{i + 1}")
        if label in seen:
            label = f"{label}#{i + 1}"
        seen.add(label)
        out.append(Sensor(label, s.calibration, s.source))
    return out


# ---------------------------------------------------------------------------------------------
# local origin


def _bounds(buildings: Sequence[Building]) -> np.ndarray:
    if not buildings:
        raise SceneError("no buildings: the local origin is the buildings' bounding-box centre")
    lo = np.min([b.vertices.min(axis=0) for b in buildings], axis=0)
    hi = np.max([b.vertices.max(axis=0) for b in buildings], axis=0)
    return np.stack([lo, hi]).astype(np.float64)


def local_origin(buildings: Sequence[Building]) -> np.ndarray:
    """(3,) float64 world metres: the centre of the buildings' bounding box, rounded to whole metres
    (photos are not included). Float32/GPU stages work in ``world - origin``."""
    lo, hi = _bounds(buildings)
    return np.round(0.5 * (lo + hi)).astype(np.float64)


# ---------------------------------------------------------------------------------------------
# make_scene


def _as_building(i: int, item) -> Building:
    if isinstance(item, Building):
        b = item
    elif isinstance(item, tuple) and len(item) == 2:
        b = Building(f"building{i + 1}", item[0], item[1], source=f"make_scene buildings[{i}]")
    elif hasattr(item, "vertices") and hasattr(item, "faces"):   # trimesh.Trimesh (no import needed)
        name = (getattr(item, "metadata", None) or {}).get("name") or f"building{i + 1}"
        b = Building(str(name), item.vertices, item.faces, source=f"make_scene buildings[{i}] (trimesh)")
    else:
        raise SceneError(f"buildings[{i}]: expected a Building, trimesh.Trimesh or (vertices, faces), got {type(item).__name__}")
    where = b.source or f"buildings[{i}]"
    vertices = np.asarray(b.vertices)
    faces = np.asarray(b.faces)
    if vertices.ndim != 2 or vertices.shape[1] != 3 or len(vertices) == 0:
        raise SceneError(f"{where}: vertices must be (n, 3), got shape {vertices.shape}")
    if not np.issubdtype(vertices.dtype, np.floating) and not np.issubdtype(vertices.dtype, np.integer):
        raise SceneError(f"{where}: vertices must be numbers, got dtype {vertices.dtype}")
    if vertices.dtype == np.float32 or vertices.dtype == np.float16:
        log.warning("%s: vertices are %s; world coordinates need float64 (pitfall P8)", where, vertices.dtype)
    vertices = vertices.astype(np.float64)
    if not np.all(np.isfinite(vertices)):
        raise SceneError(f"{where}: non-finite vertex coordinate (vertex {int(np.argmin(np.isfinite(vertices).all(axis=1)))})")
    if faces.ndim != 2 or faces.shape[1] != 3 or len(faces) == 0 or not np.issubdtype(faces.dtype, np.integer):
        raise SceneError(f"{where}: faces must be (m, 3) integer vertex indices, got shape {faces.shape}, dtype {faces.dtype}")
    faces = faces.astype(np.int64)
    if faces.min() < 0 or faces.max() >= len(vertices):
        raise SceneError(f"{where}: face index out of range 0..{len(vertices) - 1}")
    face_lines = None if b.face_lines is None else np.asarray(b.face_lines, dtype=np.int64)
    from .facades import check_degenerate   # the mesh reader's rule (area < DEGENERATE_AREA_M2)

    check_degenerate(vertices, faces, where, face_lines)
    return Building(b.name, vertices, faces, b.source, face_lines)


def _check_exterior(where: str, eo: ExteriorOrientation) -> None:
    if not np.all(np.isfinite(eo.position)) or not np.all(np.isfinite(eo.rotation)):
        raise SceneError(f"{where}: non-finite value in the exterior orientation "
                         f"(position {eo.position.tolist()}, rotation {eo.rotation.tolist()})")
    err = np.abs(eo.rotation @ eo.rotation.T - np.eye(3)).max()
    if err > ROTATION_TOLERANCE or np.linalg.det(eo.rotation) < 0:
        raise SceneError(f"{where}: rotation is not a proper rotation (max |M M^T - I| = {err:.3g}, "
                         f"det = {np.linalg.det(eo.rotation):.6f})")


def make_scene(buildings: Sequence, photos: Sequence, settings: BakeSettings | Mapping[str, Any] | None = None,
               origin: Sequence[float] | np.ndarray | None = None) -> Scene:
    """Build a Scene in Python, validated like ``load_scene``.

    buildings : Building, trimesh.Trimesh, or (vertices (n, 3) float64 world metres, faces (m, 3) int)
        per building.
    photos : per photo ``(id, Calibration, ExteriorOrientation, image)`` (or a Photo), image being a
        path (header checked now, decoded on load) or an (h, w, 3) uint8 RGB array whose size
        equals the calibration. Photos sharing an equal Calibration share one Sensor.
    settings : BakeSettings, or a mapping of its fields (checked like scene.toml's [bake]).
    origin : (3,) world metres; default the buildings' bounding-box centre rounded to whole metres."""
    blds = [_as_building(i, b) for i, b in enumerate(buildings)]
    if settings is None:
        settings = BakeSettings()
    elif isinstance(settings, Mapping):
        settings = _validate_settings(settings, lambda key: f"settings[{key!r}]")
    elif isinstance(settings, BakeSettings):
        settings = _validate_settings({f.name: getattr(settings, f.name) for f in fields(BakeSettings)},
                                      lambda key: f"settings.{key}")
    else:
        raise SceneError(f"settings: expected BakeSettings or a mapping, got {type(settings).__name__}")

    sensors: list[Sensor] = []
    sensor_of: dict[Calibration, int] = {}
    out: list[Photo] = []
    seen: set[str] = set()
    for i, item in enumerate(photos):
        if isinstance(item, Photo):
            pid, cal, eo, image = item.id, item.calibration, item.exterior, item.image
        else:
            try:
                pid, cal, eo, image = item
            except (TypeError, ValueError):
                raise SceneError(f"photos[{i}]: expected (id, Calibration, ExteriorOrientation, image)") from None
        where = f"photos[{i}] ({pid!r})"
        if not isinstance(pid, str) or not pid:
            raise SceneError(f"photos[{i}]: id must be a non-empty string, got {pid!r}")
        if pid in seen:
            raise SceneError(f"{where}: duplicate photo id")
        seen.add(pid)
        if not isinstance(cal, Calibration):
            raise SceneError(f"{where}: expected a Calibration, got {type(cal).__name__}")
        if not (cal.width > 0 and cal.height > 0 and math.isfinite(cal.f) and cal.f > 0):
            raise SceneError(f"{where}: calibration needs width, height, f > 0, got {cal.width}, {cal.height}, {cal.f}")
        bad = [f.name for f in fields(Calibration) if not math.isfinite(getattr(cal, f.name))]
        if bad:
            raise SceneError(f"{where}: non-finite calibration term(s) {', '.join(bad)}")
        if not isinstance(eo, ExteriorOrientation):
            raise SceneError(f"{where}: expected an ExteriorOrientation, got {type(eo).__name__}")
        _check_exterior(where, eo)
        if isinstance(image, np.ndarray):
            if image.dtype != np.uint8 or image.ndim != 3 or image.shape[2] != 3:
                raise SceneError(f"{where}: image array must be (h, w, 3) uint8, got shape {image.shape}, dtype {image.dtype}")
            if image.shape[:2] != (cal.height, cal.width):
                raise SceneError(f"{where}: image is {image.shape[1]} x {image.shape[0]} px but its calibration says "
                                 f"{cal.width} x {cal.height} px")
        elif isinstance(image, (str, os.PathLike)):
            image = Path(image)
            _check_image_size(image, cal, f"of photo {pid!r}")
        else:
            raise SceneError(f"{where}: image must be a path or an (h, w, 3) uint8 array, got {type(image).__name__}")
        if cal not in sensor_of:
            sensor_of[cal] = len(sensors)
            sensors.append(Sensor(f"sensor{len(sensors) + 1}", cal, "make_scene"))
        out.append(Photo(pid, sensor_of[cal], eo, image, cal))
    out.sort(key=lambda p: p.id)

    if origin is None:
        org = local_origin(blds)
    else:
        org = np.asarray(origin, dtype=np.float64).reshape(-1)
        if org.shape != (3,) or not np.all(np.isfinite(org)):
            raise SceneError(f"origin: expected 3 finite numbers (world metres), got {origin!r}")
    return Scene(buildings=blds, sensors=sensors, photos=out, origin=org, settings=settings)
