"""Metashape / Pix4D "Omega Phi Kappa" camera export (spec: shared/conventions.md §1, pitfalls P11, P12).

One line per camera: ``PhotoID X Y Z Omega Phi Kappa [r11 r12 r13 r21 r22 r23 r31 r32 r33]``.
Fields are split on TAB; only a line without any TAB is split on whitespace (a label may contain
spaces). ``#`` lines and blank lines are skipped, and so is a Pix4D column-name line
(``imageName X Y Z Omega Phi Kappa``). A comma-, semicolon- or pipe-separated file is refused
with a hint naming the delimiter (not guessed at: labels may hold commas, decimal commas make ';'
ambiguous). Lines of 7 and of 16 fields may be mixed; each line stands alone.

- X, Y, Z: perspective centre C, projected metres (E, N, H). A geographic export (lon/lat degrees) is refused.
- Omega, Phi, Kappa: degrees; M = (Rx(omega) Ry(phi) Rz(kappa))^T.
- r11..r33: M row-major, world -> camera(PATB) (``X_patb = M (X_world - C)``); when present it must
  be orthonormal and agree with the angles to ``MATRIX_ANGLE_TOLERANCE``.

Every error is a SceneError ``"<file>:<line>: <what>"``.

``write_opk`` writes the same format back (refined orientations, ``fxtex register``): the input
file's lines and columns kept, atomically.
"""
from __future__ import annotations

import logging
import os
import re
import socket
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...camera import ExteriorOrientation, opk_from_rotation
from ...errors import SceneError, write_error

log = logging.getLogger(__name__)

#: max |M_file - M(angles)| allowed between r11..r33 and the angles (conventions.md §1).
MATRIX_ANGLE_TOLERANCE = 1e-6
#: max |M M^T - I| for r11..r33 to count as a rotation (the export prints ~16 decimals).
ORTHONORMAL_TOLERANCE = 1e-6
#: |X| <= 180 and |Y| <= 90 for every camera: the export is in lon/lat degrees (pitfall P11).
GEOGRAPHIC_LIMITS_DEG = (180.0, 90.0)

FIELDS_ANGLES = ("PhotoID", "X", "Y", "Z", "Omega", "Phi", "Kappa")
FIELDS_FULL = FIELDS_ANGLES + ("r11", "r12", "r13", "r21", "r22", "r23", "r31", "r32", "r33")
#: Largest exterior file read, bytes (100,000 cameras with r11..r33 are ~35 MB).
MAX_OPK_BYTES = 256 * 1024 * 1024
#: Largest |X|, |Y|, |Z| of a camera, metres (as formats.mesh.MAX_COORDINATE_M).
MAX_COORDINATE_M = 1e9
#: Most camera lines read (each costs ~0.5 KB until the table is built).
MAX_CAMERAS = 1_000_000
#: Longest file text quoted in a message, characters.
QUOTE_LIMIT = 40
#: Longest PhotoID, characters (file names stop at 255 bytes on common file systems).
MAX_PHOTO_ID = 1024
_PIX4D_HEADER = re.compile(r"^\s*image\s*name\s+x\s+y\s+z\s+omega\s+phi\s+kappa\b", re.IGNORECASE)


@dataclass(frozen=True)
class OPKRecord:
    """One camera line.

    photo_id : the PhotoID (camera label) as written.
    position : (3,) float64, projected metres (E, N, H): the perspective centre C.
    rotation : (3, 3) float64, M = world -> camera(PATB); the file's r11..r33 when present, else
        built from the angles.
    omega, phi, kappa : degrees, as written.
    line : 1-based line number in the file."""

    photo_id: str
    position: np.ndarray
    rotation: np.ndarray
    omega: float
    phi: float
    kappa: float
    line: int

    @property
    def exterior(self) -> ExteriorOrientation:
        return ExteriorOrientation(self.position, self.rotation)


def _read_text(path: Path) -> str:
    try:
        size = path.stat().st_size
        if size > MAX_OPK_BYTES:
            raise SceneError(f"{path}: orientation file is {size} bytes, more than {MAX_OPK_BYTES}: "
                             "not an Omega Phi Kappa export")
        data = path.read_bytes()
    except OSError as exc:
        raise SceneError(f"{path}: cannot read orientation file: {exc.strerror or exc}") from None
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        utf16 = " (it is UTF-16)" if data.startswith((b"\xff\xfe", b"\xfe\xff")) else ""
        raise SceneError(f"{path}:{line}: not UTF-8 text (byte {data[exc.start]:#04x}){utf16}; re-export as UTF-8") from None


def _split(line: str) -> list[str]:
    if "\t" in line:
        return [f.strip() for f in line.split("\t")]
    return line.split()


_CANDIDATE_LINE = re.compile(r"^[^\S\n]*[^#\s].*$", re.MULTILINE)


def _lines(text: str):
    """(1-based line number, line) of each line that is neither blank nor a ``#`` comment, for
    \n, \r\n and \r line ends, found by one regular expression: a file of millions of empty or
    comment lines costs no Python step per line, and no list of every line (str.splitlines)."""
    text = text.replace("\r\n", "\n").replace("\r", "\n")
    lineno, pos = 1, 0
    for m in _CANDIDATE_LINE.finditer(text):
        lineno += text.count("\n", pos, m.start())
        pos = m.start()
        yield lineno, m.group()


def _quote(value: str) -> str:
    """repr of file text for a message, cut to QUOTE_LIMIT characters."""
    return repr(value) if len(value) <= QUOTE_LIMIT else repr(value[:QUOTE_LIMIT]) + f"... ({len(value)} characters)"


_DELIMITERS = ((",", "comma"), (";", "semicolon"), ("|", "pipe"))


def _delimiter_hint(line: str) -> str:
    """A hint when a line without TABs splits into a camera line's field count on another
    delimiter; "" otherwise. Such files are refused, not guessed at: the export is TAB-separated
    (conventions.md §1), a label may contain commas, and a decimal comma makes ';' files ambiguous."""
    if "\t" in line:
        return ""
    for char, name in _DELIMITERS:
        n = len(line.split(char))
        if n in (len(FIELDS_ANGLES), len(FIELDS_FULL)):
            return (f"; it looks {name}-separated ({n} fields split on {char!r}): Metashape's Omega Phi Kappa "
                    f"export is TAB- or whitespace-separated; export it again or replace each {char!r} by a TAB")
    return ""


def read_opk(path: str | Path, *, warnings: list[str] | None = None) -> list[OPKRecord]:
    """Read an Omega-Phi-Kappa export.

    path : the text file.
    warnings : if given, plausibility warnings (an optical axis that does not point down, P12)
        are appended to it as ``"<file>:<line>: ..."`` strings; they are logged either way.
    Returns the records in file order. Raises SceneError ``"<file>:<line>: ..."`` on a malformed
    line, a non-finite value, r11..r33 that is not a rotation or contradicts the angles, a
    duplicate PhotoID, no cameras at all, or a geographic (lon/lat) export."""
    path = Path(path)
    text = _read_text(path)
    ids: list[str] = []
    lines: list[int] = []
    numbers: list[list[float]] = []
    has_matrix: list[bool] = []
    first_line: dict[str, int] = {}
    seen_data = False
    for lineno, raw in _lines(text):
        stripped = raw.strip()
        if not stripped or stripped.startswith("#"):
            continue
        if not seen_data and _PIX4D_HEADER.match(stripped):
            continue
        seen_data = True
        fields = _split(raw.rstrip("\r\n").rstrip())
        if len(fields) not in (len(FIELDS_ANGLES), len(FIELDS_FULL)):
            raise SceneError(f"{path}:{lineno}: expected {len(FIELDS_ANGLES)} fields (PhotoID X Y Z Omega Phi Kappa) "
                             f"or {len(FIELDS_FULL)} (with r11..r33), got {len(fields)}{_delimiter_hint(stripped)}")
        photo_id = fields[0]
        if not photo_id:
            raise SceneError(f"{path}:{lineno}: empty PhotoID")
        if len(photo_id) > MAX_PHOTO_ID:
            raise SceneError(f"{path}:{lineno}: PhotoID {_quote(photo_id)} is longer than {MAX_PHOTO_ID} characters "
                             "(a camera label or file name)")
        if photo_id in first_line:
            raise SceneError(f"{path}:{lineno}: duplicate PhotoID {_quote(photo_id)} (first on line {first_line[photo_id]})")
        if len(ids) >= MAX_CAMERAS:
            raise SceneError(f"{path}:{lineno}: more than {MAX_CAMERAS} camera lines: not an Omega Phi Kappa export")
        first_line[photo_id] = lineno
        try:
            values = list(map(float, fields[1:]))
        except ValueError:
            for name, raw_value in zip(FIELDS_FULL[1:], fields[1:]):
                try:
                    float(raw_value)
                except ValueError:
                    raise SceneError(f"{path}:{lineno}: {name} is not a number: "
                                     f"{_quote(raw_value)}{_delimiter_hint(stripped)}") from None
            raise
        has_matrix.append(len(values) == 15)
        values.extend([np.nan] * (15 - len(values)))
        ids.append(photo_id)
        lines.append(lineno)
        numbers.append(values)
    if not ids:
        raise SceneError(f"{path}: no camera lines (expected PhotoID X Y Z Omega Phi Kappa [r11..r33] per line)")

    table = np.asarray(numbers, dtype=np.float64)            # (n, 15); NaN pads angle-only lines
    with_matrix = np.asarray(has_matrix)
    finite = np.isfinite(table) | ~with_matrix[:, None] & (np.arange(15) >= 6)
    if not finite.all():
        i = int(np.argmin(finite.all(axis=1)))
        bad = [FIELDS_FULL[1 + j] for j in np.flatnonzero(~finite[i])]
        raise SceneError(f"{path}:{lines[i]}: photo {_quote(ids[i])}: non-finite value in {', '.join(bad)}")
    positions = table[:, 0:3]
    angles = table[:, 3:6]
    from_angles = _rotations_from_opk(angles)                 # (n, 3, 3)
    file_m = table[:, 6:15].reshape(-1, 3, 3)
    rotations = np.where(with_matrix[:, None, None], file_m, from_angles)

    if with_matrix.any():
        # angle-only rows are NaN in file_m: checked on the matrix rows only (no numpy warning on NaN)
        file_m_rows = np.where(with_matrix[:, None, None], file_m, np.eye(3))
        eye_err = np.abs(np.einsum("nij,nkj->nik", file_m_rows, file_m_rows) - np.eye(3)).max(axis=(1, 2))
        det = np.linalg.det(file_m_rows)
        not_rot = with_matrix & ((eye_err > ORTHONORMAL_TOLERANCE) | (det < 0))
        if not_rot.any():
            i = int(np.argmax(not_rot))
            raise SceneError(f"{path}:{lines[i]}: photo {_quote(ids[i])}: r11..r33 is not a rotation "
                             f"(max |M M^T - I| = {eye_err[i]:.3g}, det = {det[i]:.6f})")
        delta = np.abs(file_m_rows - from_angles).max(axis=(1, 2))
        off = with_matrix & (delta > MATRIX_ANGLE_TOLERANCE)
        if off.any():
            i = int(np.argmax(off))
            o, p, k = angles[i]
            raise SceneError(
                f"{path}:{lines[i]}: photo {_quote(ids[i])}: r11..r33 contradicts the angles "
                f"(max |dM| = {delta[i]:.3g} > {MATRIX_ANGLE_TOLERANCE:g}): file M = {_fmt(file_m[i])}, "
                f"M from omega/phi/kappa = ({o:g}, {p:g}, {k:g}) deg = {_fmt(from_angles[i])}")

    too_far = np.abs(positions) > MAX_COORDINATE_M
    if too_far.any():
        i, j = np.argwhere(too_far)[0]
        raise SceneError(f"{path}:{lines[i]}: photo {_quote(ids[i])}: {'XYZ'[j]} = {positions[i, j]:g} is beyond "
                         f"+-{MAX_COORDINATE_M:g} m (projected metres expected)")

    lon_lim, lat_lim = GEOGRAPHIC_LIMITS_DEG
    if np.all(np.abs(positions[:, 0]) <= lon_lim) and np.all(np.abs(positions[:, 1]) <= lat_lim):
        raise SceneError(f"{path}:{lines[0]}: X, Y look like longitude/latitude degrees "
                         f"({positions[0, 0]:g}, {positions[0, 1]:g}): geographic (lon/lat) exports are not "
                         "supported; export the cameras in a projected CRS (e.g. UTM, metres)")

    axis_z = -rotations[:, 2, 2]  # optical axis in world = -M[2, :]; its z component
    for i in np.flatnonzero(axis_z >= 0.0):
        msg = (f"{path}:{lines[i]}: photo {_quote(ids[i])}: optical axis points up or level (z = {axis_z[i]:+.3f}); "
               "an aerial photo looks down: check the camera-axes setting of the export (conventions.md P12)")
        if warnings is None:
            log.warning(msg)
        else:
            log.info(msg)
            warnings.append(msg)

    return [OPKRecord(ids[i], positions[i].copy(), rotations[i].copy(), float(angles[i, 0]), float(angles[i, 1]),
                      float(angles[i, 2]), lines[i]) for i in range(len(ids))]


def _rotations_from_opk(angles_deg: np.ndarray) -> np.ndarray:
    """(n, 3) degrees (omega, phi, kappa) -> (n, 3, 3) M = (Rx Ry Rz)^T: the batched twin of
    camera.rotation_from_opk (tests keep the two equal to 1e-15)."""
    o, p, k = np.radians(angles_deg).T
    co, so, cp, sp, ck, sk = np.cos(o), np.sin(o), np.cos(p), np.sin(p), np.cos(k), np.sin(k)
    n = len(o)
    z, one = np.zeros(n), np.ones(n)
    rx = np.stack([one, z, z, z, co, -so, z, so, co], axis=1).reshape(n, 3, 3)
    ry = np.stack([cp, z, sp, z, one, z, -sp, z, cp], axis=1).reshape(n, 3, 3)
    rz = np.stack([ck, -sk, z, sk, ck, z, z, z, one], axis=1).reshape(n, 3, 3)
    return np.swapaxes(rx @ ry @ rz, 1, 2)


def _fmt(m: np.ndarray) -> str:
    return "[" + "; ".join(" ".join(f"{v:.10f}" for v in row) for row in m) + "]"


# --------------------------------------------------------------------------- writing

#: Decimal places written: X, Y, Z as Metashape prints them (1e-10 m), the angles and r11..r33 to 16
#: (as real exports and fxtex.synth do: about the last bit of a float64 angle or unit vector)
POSITION_DECIMALS = 10
ANGLE_DECIMALS = 16
MATRIX_DECIMALS = 16
_LINE = re.compile(r"[^\r\n]*(?:\r\n|\r|\n)|[^\r\n]+$")


def _camera_fields(eo: ExteriorOrientation, with_matrix: bool) -> list[str]:
    """X Y Z Omega Phi Kappa [r11..r33] of one orientation, as text (angles from the rotation,
    camera.opk_from_rotation: the atan2 formulas of conventions.md §1)."""
    o, p, k = opk_from_rotation(eo.rotation)
    fields = [f"{x:.{POSITION_DECIMALS}f}" for x in eo.position] + [f"{a:.{ANGLE_DECIMALS}f}" for a in (o, p, k)]
    if with_matrix:
        fields += [f"{m:.{MATRIX_DECIMALS}f}" for m in np.asarray(eo.rotation, np.float64).ravel()]
    return [f[1:] if f.startswith("-") and float(f) == 0.0 else f for f in fields]    # "-0.000..." as "0.000..."


def write_opk(path: str | Path, orientations, *, template: str | Path | None = None) -> Path:
    """Write an Omega-Phi-Kappa file (conventions.md §1) atomically; returns ``path``.

    orientations : {PhotoID: ExteriorOrientation} (a mapping or (id, orientation) pairs).
    template : the exterior file the orientations were read from. Its lines are kept as they are
        (comment and header lines, blank lines, line ends, a byte-order mark, the order of the
        cameras), each camera line of a PhotoID in ``orientations`` rewritten with that orientation
        in the columns it had (7 fields, or 16 with r11..r33) and its separator (TAB, else a space);
        a camera line of any other PhotoID is kept unchanged. Without a template: Metashape's two
        header lines and one TAB-separated 16-field line per camera, in the given order.

    Positions and angles are written to POSITION_DECIMALS / ANGLE_DECIMALS places, r11..r33 to
    MATRIX_DECIMALS; the angles come from the rotation. The file is written under a temporary name
    beside ``path`` and renamed over it: ``path`` is never half written. Raises SceneError for a
    PhotoID the template does not hold (or a malformed template), OutputError/WriteError when the
    file cannot be written."""
    path = Path(path)
    items = list(orientations.items()) if hasattr(orientations, "items") else list(orientations)
    wanted = {}
    for pid, eo in items:
        if not isinstance(eo, ExteriorOrientation):
            raise SceneError(f"{path}: photo {_quote(str(pid))}: expected an ExteriorOrientation, got {type(eo).__name__}")
        if not (np.all(np.isfinite(eo.position)) and np.all(np.isfinite(eo.rotation))):
            raise SceneError(f"{path}: photo {_quote(str(pid))}: non-finite orientation")
        wanted[str(pid)] = eo
    if template is None:
        lines = [f"# Cameras ({len(wanted)})\n", "# " + ", ".join(FIELDS_FULL) + "\n"]
        lines += ["\t".join([pid] + _camera_fields(eo, True)) + "\n" for pid, eo in wanted.items()]
        text = "".join(lines)
    else:
        template = Path(template)
        raw = _read_text(template)
        bom = "\ufeff" if template.read_bytes()[:3] == b"\xef\xbb\xbf" else ""
        out, seen, seen_data = [bom], set(), False
        for lineno, line in enumerate(_LINE.findall(raw), start=1):
            body = line.rstrip("\r\n")
            end = line[len(body):]
            stripped = body.strip()
            if not stripped or stripped.startswith("#") or (not seen_data and _PIX4D_HEADER.match(stripped)):
                out.append(line)
                continue
            seen_data = True
            fields = _split(body.rstrip())
            if len(fields) not in (len(FIELDS_ANGLES), len(FIELDS_FULL)):
                raise SceneError(f"{template}:{lineno}: expected {len(FIELDS_ANGLES)} or {len(FIELDS_FULL)} fields, "
                                 f"got {len(fields)}")
            eo = wanted.get(fields[0])
            if eo is None:
                out.append(line)
                continue
            seen.add(fields[0])
            sep = "\t" if "\t" in body else " "
            out.append(sep.join([fields[0]] + _camera_fields(eo, len(fields) == len(FIELDS_FULL))) + end)
        missing = [pid for pid in wanted if pid not in seen]
        if missing:
            raise SceneError(f"{template}: no camera line of photo {_quote(missing[0])}"
                             f"{f' (and {len(missing) - 1} more)' if len(missing) > 1 else ''} to write the refined "
                             "orientation into")
        text = "".join(out)
    _write_atomic(path, text)
    return path


def _write_atomic(path: Path, text: str) -> None:
    """``text`` (UTF-8) to ``path`` through a temporary file beside it, fsynced and renamed."""
    tmp = path.parent / f".{path.name}.tmp-{socket.gethostname()}-{os.getpid()}"
    try:
        with open(tmp, "w", encoding="utf-8", newline="") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise write_error(path, exc) from exc
