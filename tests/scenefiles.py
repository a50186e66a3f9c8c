"""Writers for small scene folders (shared/scene-format.md) used by the tests and benchmarks.

Everything is written from scratch into a given folder: calibration XML (current, old PhotoScan
and cameras.xml forms), Omega-Phi-Kappa exports, tiny images, a box-building OBJ and scene.toml."""
from __future__ import annotations

import io
from dataclasses import fields
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from fxtex.camera import Calibration, rotation_from_opk

#: The conventions.md §1 OPK line of the §6 test camera, verbatim.
TEST_CAMERA_OPK_LINE = (
    "OBL_0001\t500100.0000000000\t4400200.0000000000\t800.0000000000\t32.0000000000\t-4.0000000000\t91.0000000000"
    "\t-0.0174098932523571\t0.8485640677502152\t0.5288061256643589\t-0.9974121164231596\t0.0221591891953833"
    "\t-0.0683962012576468\t-0.0697564737441253\t-0.5286284075391818\t0.8459822936169371")
OPK_HEADER = "# Cameras ({n})\n# PhotoID, X, Y, Z, Omega, Phi, Kappa, r11, r12, r13, r21, r22, r23, r31, r32, r33\n"

#: A small sensor for fast scenes: 64 x 48 px.
SMALL_CAL = Calibration(width=64, height=48, f=80.0, cx=0.5, cy=-0.25, k1=-0.01)

_TERMS = ("f", "cx", "cy", "b1", "b2", "k1", "k2", "k3", "k4", "p1", "p2", "p3", "p4")


def calibration_xml(cal: Calibration, *, projection: str = "frame", omit_zero: bool = True,
                    extra: str = "") -> str:
    """The current-format <calibration> text of ``cal`` (zero terms left out, as Metashape does)."""
    rows = [f"  <projection>{projection}</projection>", f"  <width>{cal.width}</width>", f"  <height>{cal.height}</height>"]
    for name in _TERMS:
        value = getattr(cal, name)
        if name == "f" or value != 0.0 or not omit_zero:
            rows.append(f"  <{name}>{value!r}</{name}>")
    rows.append("  <date>2024-01-01T00:00:00Z</date>")
    if extra:
        rows.append(extra)
    return '<?xml version="1.0" encoding="UTF-8"?>\n<calibration>\n' + "\n".join(rows) + "\n</calibration>\n"


def write_calibration(path: Path, cal: Calibration = SMALL_CAL, **kw) -> Path:
    path = Path(path)
    path.write_text(calibration_xml(cal, **kw), encoding="utf-8")
    return path


def old_calibration_xml(fx: float, fy: float, cx_abs: float, cy_abs: float, width: int, height: int,
                        skew: float = 0.0, k1: float = 0.0, p1: float = 0.0, p2: float = 0.0) -> str:
    """PhotoScan <= 1.2 form: fx/fy, absolute cx/cy, skew, p1/p2 in Lens/OpenCV order."""
    return ('<?xml version="1.0" encoding="UTF-8"?>\n<calibration>\n  <projection>frame</projection>\n'
            f"  <width>{width}</width>\n  <height>{height}</height>\n  <fx>{fx!r}</fx>\n  <fy>{fy!r}</fy>\n"
            f"  <cx>{cx_abs!r}</cx>\n  <cy>{cy_abs!r}</cy>\n  <skew>{skew!r}</skew>\n  <k1>{k1!r}</k1>\n"
            f"  <p1>{p1!r}</p1>\n  <p2>{p2!r}</p2>\n</calibration>\n")


def cameras_xml(cal: Calibration, *, initial: Calibration | None = None, sensor_type: str = "frame") -> str:
    """A Metashape cameras.xml with one sensor: an ``initial`` block (if given) before the ``adjusted`` one."""
    def block(c: Calibration, cls: str) -> str:
        terms = "".join(f"          <{n}>{getattr(c, n)!r}</{n}>\n" for n in _TERMS if n == "f" or getattr(c, n) != 0.0)
        return (f'        <calibration type="{sensor_type}" class="{cls}">\n'
                f'          <resolution width="{c.width}" height="{c.height}"/>\n{terms}        </calibration>\n')
    blocks = (block(initial, "initial") if initial else "") + block(cal, "adjusted")
    return ('<?xml version="1.0" encoding="UTF-8"?>\n<document version="1.4.0">\n  <chunk label="Chunk 1" enabled="true">\n'
            '    <sensors next_id="1">\n'
            f'      <sensor id="0" label="test camera" type="{sensor_type}">\n'
            f'        <resolution width="{cal.width}" height="{cal.height}"/>\n'
            '        <property name="pixel_width" value="0.0039"/>\n'
            f"{blocks}      </sensor>\n    </sensors>\n    <cameras next_id=\"0\"/>\n  </chunk>\n</document>\n")


def opk_line(photo_id: str, position: Sequence[float], omega: float, phi: float, kappa: float,
             matrix: bool = True, M: np.ndarray | None = None, sep: str = "\t") -> str:
    """One Omega-Phi-Kappa export line; r11..r33 from the angles unless ``M`` is given."""
    values = [*position, omega, phi, kappa]
    if matrix:
        values += list(np.asarray(rotation_from_opk(omega, phi, kappa) if M is None else M, dtype=float).ravel())
    return sep.join([photo_id] + [f"{float(v):.16f}" for v in values])


def write_opk(path: Path, lines: Iterable[str], header: bool = True) -> Path:
    lines = list(lines)
    path = Path(path)
    path.write_text((OPK_HEADER.format(n=len(lines)) if header else "") + "\n".join(lines) + "\n", encoding="utf-8")
    return path


def image_bytes(width: int, height: int, fmt: str = "JPEG", color=(128, 128, 128), exif_orientation: int | None = None,
                **save) -> bytes:
    """An encoded single-colour RGB image (JPEG, PNG, TIFF)."""
    from PIL import Image

    im = Image.new("RGB", (width, height), color)
    buf = io.BytesIO()
    if exif_orientation is not None:
        exif = Image.Exif()
        exif[0x0112] = exif_orientation
        save["exif"] = exif
    im.save(buf, format=fmt, **save)
    return buf.getvalue()


def write_image(path: Path, width: int, height: int, **kw) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fmt = {".png": "PNG", ".tif": "TIFF", ".tiff": "TIFF"}.get(path.suffix.lower(), "JPEG")
    path.write_bytes(image_bytes(width, height, fmt=fmt, **kw))
    return path


def box(x0: float, y0: float, z0: float, x1: float, y1: float, z1: float) -> tuple[np.ndarray, list[list[int]]]:
    """An axis-aligned box: 8 vertices (float64 world metres) and 6 outward quads (1-based for OBJ)."""
    v = np.array([[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0],
                  [x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]], dtype=np.float64)
    quads = [[1, 4, 3, 2], [5, 6, 7, 8], [1, 2, 6, 5], [2, 3, 7, 6], [3, 4, 8, 7], [4, 1, 5, 8]]
    return v, quads


def obj_text(buildings: Sequence[tuple[str, np.ndarray, Sequence[Sequence[int]]]]) -> str:
    """OBJ text: one ``o name`` per building, vertices at full precision, 1-based face indices per building."""
    rows, base = [], 0
    for name, vertices, faces in buildings:
        rows.append(f"o {name}")
        rows += [f"v {float(x)!r} {float(y)!r} {float(z)!r}" for x, y, z in np.asarray(vertices, dtype=float)]
        rows += ["f " + " ".join(str(base + i) for i in face) for face in faces]
        base += len(vertices)
    return "\n".join(rows) + "\n"


def write_obj(path: Path, buildings=None) -> Path:
    """Write buildings (default: two boxes around E 500000, N 4400000) as OBJ."""
    if buildings is None:
        buildings = [("b1", *box(499990.0, 4399990.0, 0.0, 500010.0, 4400000.0, 12.0)),
                     ("b2", *box(500020.0, 4399995.0, 0.0, 500030.0, 4400015.0, 8.0))]
    path = Path(path)
    path.write_text(obj_text(buildings), encoding="utf-8")
    return path


def scene_toml(sensors: Sequence[dict] | None = None, bake: dict | None = None, buildings: str = "buildings.obj",
               exterior: str = "exterior.txt", extra: str = "") -> str:
    sensors = sensors or [{"calibration": "calibration.xml", "images": "images/*.jpg"}]
    rows = ["[buildings]", f'path = "{buildings}"', ""]
    for s in sensors:
        rows.append("[[sensors]]")
        rows += [f"{k} = {_toml_value(v)}" for k, v in s.items()]
        rows.append("")
    rows += ["[exterior]", f'path = "{exterior}"', ""]
    if bake:
        rows.append("[bake]")
        rows += [f"{k} = {_toml_value(v)}" for k, v in bake.items()]
    return "\n".join(rows) + "\n" + extra


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return repr(v)


def nadir_positions(n: int, spacing: float = 15.0, height: float = 120.0) -> np.ndarray:
    """(n, 3) camera centres on a grid over the default buildings, ``height`` m up."""
    side = int(np.ceil(np.sqrt(n)))
    k = np.arange(n)
    return np.stack([499980.0 + spacing * (k % side), 4399980.0 + spacing * (k // side), np.full(n, height)], axis=1)


def write_scene(root: Path, n_photos: int = 3, cal: Calibration = SMALL_CAL, *, image_ext: str = ".jpg",
                ids_with_extension: bool = False, bake: dict | None = None, toml_extra: str = "",
                image_data: bytes | None = None) -> Path:
    """A complete, valid scene folder: ``n_photos`` nadir photos (omega = phi = 0, kappa = 5k deg)
    of ``cal``'s size named IMG_0000..., two box buildings. Returns ``root``."""
    root = Path(root)
    (root / "images").mkdir(parents=True, exist_ok=True)
    write_obj(root / "buildings.obj")
    write_calibration(root / "calibration.xml", cal)
    data = image_data if image_data is not None else image_bytes(cal.width, cal.height,
                                                                  fmt="PNG" if image_ext == ".png" else "JPEG")
    lines = []
    for k, pos in enumerate(nadir_positions(n_photos)):
        name = f"IMG_{k:04d}"
        (root / "images" / (name + image_ext)).write_bytes(data)
        lines.append(opk_line(name + (image_ext if ids_with_extension else ""), pos, 0.0, 0.0, 5.0 * (k % 72)))
    write_opk(root / "exterior.txt", lines)
    (root / "scene.toml").write_text(
        scene_toml([{"calibration": "calibration.xml", "images": f"images/*{image_ext}"}], bake=bake, extra=toml_extra),
        encoding="utf-8")
    return root


def calibration_terms(cal: Calibration) -> dict:
    return {f.name: getattr(cal, f.name) for f in fields(Calibration)}
