"""Loading a scene: ``load_scene`` and ``make_scene`` -> ``Scene`` (fxtex.scene.model): buildings, sensors,
photos with exterior orientations, and the local origin.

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
import tomllib
from dataclasses import fields
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from ..camera import Calibration, ExteriorOrientation
from ..errors import SceneError
from ..settings import BakeSettings, validate_settings
from .building import Building
from .checks import WARNING_NAME_LIMIT, distortion_warnings, far_building_warning
from .images import _check_image_size
from .model import Photo, Scene, Sensor, local_origin

log = logging.getLogger(__name__)


SCENE_FILE = "scene.toml"
#: max |M M^T - I| for an orientation given to make_scene to count as a rotation.
ROTATION_TOLERANCE = 1e-6
#: Largest scene.toml read, bytes (a real one is well under 10 KB; tomllib is slow on huge arrays).
MAX_TOML_BYTES = 64 * 1024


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
    doc.check_keys(None, doc.data, ("buildings", "sensors", "exterior", "bake", "crs"))
    crs = _crs_of(doc)

    buildings_t = doc.table("buildings")
    doc.check_keys("buildings", buildings_t, ("path", "lod"))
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
    from .formats.mesh import read_model

    buildings_path = doc.existing_file(root, "buildings", buildings_t, "path")
    lod = buildings_t.get("lod")              # city models: which LOD ("2.2"); default the highest LOD2
    if lod is not None and (not isinstance(lod, (str, int, float)) or isinstance(lod, bool)):
        raise doc.error("buildings", "lod", f"lod must be a string such as \"2.2\", got {lod!r}")
    buildings, city_model = read_model(buildings_path, None if lod is None else str(lod))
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
                 skipped=skipped_photos, crs=crs or getattr(city_model, "crs", None), source_model=city_model)


def _crs_of(doc: _Toml) -> str | None:
    """scene.toml's [crs] (``epsg = 25832`` or ``definition = "EPSG:25832"``, any string pyproj
    reads: EPSG code, WKT, PROJ) as the string Scene.crs keeps; None without [crs]. SceneError
    naming the line for an unknown CRS or one in degrees (the buildings are in projected metres)."""
    crs_t = doc.table("crs", required=False)
    if not crs_t:
        return None
    doc.check_keys("crs", crs_t, ("epsg", "definition"))
    if len(crs_t) != 1:
        raise doc.error(None, "crs", "[crs] takes one of epsg = CODE or definition = \"...\", not both")
    key, value = next(iter(crs_t.items()))
    if key == "epsg":
        if not isinstance(value, int) or isinstance(value, bool) or value <= 0:
            raise doc.error("crs", key, f"[crs] epsg must be a positive whole number (25832), got {value!r}")
        text = f"EPSG:{value}"
    else:
        text = doc.string("crs", crs_t, key).strip()
    import pyproj     # here: only scenes with a [crs] pay for importing it

    try:
        parsed = pyproj.CRS.from_user_input(text)
    except pyproj.exceptions.CRSError as exc:
        raise doc.error("crs", key, f"unknown coordinate reference system {text!r} ({exc})") from None
    if parsed.is_geographic:
        raise doc.error("crs", key, f"{text!r} is geographic (degrees); the buildings are in projected metres: "
                                    "give their projected CRS (e.g. a UTM zone)")
    return text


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
    from .topology import check_degenerate  # the mesh reader's rule (area < DEGENERATE_AREA_M2)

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
    origin : (3,) world metres; default the buildings' bounding-box centre rounded to whole metres.
    Warnings (``Scene.warnings``) as load_scene's: distortion that folds a frame, buildings far from
    every photo."""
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
    warnings: list[str] = []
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
            # load_scene's checks, once per calibration, named by the first photo that has it
            warnings.extend(distortion_warnings(cal, f"{where} calibration"))
        out.append(Photo(pid, sensor_of[cal], eo, image, cal))
    out.sort(key=lambda p: p.id)
    far = far_building_warning(blds, out, "buildings")
    if far:
        log.info(far)
        warnings.append(far)

    if origin is None:
        org = local_origin(blds)
    else:
        org = np.asarray(origin, dtype=np.float64).reshape(-1)
        if org.shape != (3,) or not np.all(np.isfinite(org)):
            raise SceneError(f"origin: expected 3 finite numbers (world metres), got {origin!r}")
    return Scene(buildings=blds, sensors=sensors, photos=out, origin=org, settings=settings, warnings=warnings)
