"""Agisoft Metashape camera calibration XML (spec: shared/conventions.md §3).

Reads one sensor's interior orientation into a :class:`fxtex.camera.Calibration`:

- the current ``<calibration>`` file (Tools > Camera Calibration > Save): ``projection``, ``width``,
  ``height``, ``f``, ``cx``, ``cy``, ``b1``, ``b2``, ``k1..k4``, ``p1..p4``. Terms that were not fitted are
  left out by Metashape and default to 0; element order is not relied on.
- a cameras.xml (Export Cameras > Agisoft XML): the ``<sensor><calibration type="frame" class=...>``
  block, ``class="adjusted"`` preferred over ``"initial"``, width/height from ``<resolution>``.
- the old PhotoScan (<= 1.2) file, ``<fx>`` without ``<f>``: refused unless ``allow_old_format=True``,
  then converted (f = fy, b1 = fx - fy, b2 = skew, cx/cy absolute -> offsets from the centre,
  p1/p2 swapped from the Lens/OpenCV order to Metashape's).

Hostile input is refused early (_parse_xml): any DTD entity declaration, element text over
MAX_ELEMENT_TEXT, more than MAX_ELEMENTS kept elements or MAX_DEPTH nesting, a file over MAX_XML_BYTES.

Units: f, cx, cy, b1, b2 in pixels (cx, cy offsets from the image centre); k*, p* dimensionless.
Every error is a SceneError ``"<file>:<line>: <what>"``.
"""
from __future__ import annotations

import logging
import math
import xml.parsers.expat
from dataclasses import dataclass, field
from pathlib import Path

from ...camera import Calibration
from ...errors import SceneError

log = logging.getLogger(__name__)

#: Distortion / affinity terms of the frame model that default to 0 when absent.
OPTIONAL_TERMS = ("cx", "cy", "b1", "b2", "k1", "k2", "k3", "k4", "p1", "p2", "p3", "p4")
#: Elements Metashape writes that carry nothing for the projection model.
IGNORED_ELEMENTS = {"date", "resolution", "projection"}
#: The only camera model fxtex implements; Metashape's others need different projection formulas.
SUPPORTED_PROJECTION = "frame"
OLD_FORMAT_TERMS = ("fx", "fy", "cx", "cy", "skew", "k1", "k2", "k3", "k4", "p1", "p2")


@dataclass
class _Node:
    """One XML element with the line it starts on (xml.etree keeps no line numbers)."""

    tag: str
    attrib: dict[str, str]
    line: int
    text: str = ""
    children: list["_Node"] = field(default_factory=list)

    def find_all(self, tag: str) -> list["_Node"]:
        return [c for c in self.children if c.tag == tag]


#: Largest calibration / cameras.xml file read, bytes (a cameras.xml of 10,000 cameras is ~20 MB;
#: a sensor's own calibration file is ~1 KB).
MAX_XML_BYTES = 64 * 1024 * 1024
#: Longest text of one element, characters: numbers and dates are a few dozen.
MAX_ELEMENT_TEXT = 64 * 1024
#: Most elements kept in memory (those under SKIPPED_SUBTREES are not kept).
MAX_ELEMENTS = 100_000
#: Most elements parsed, kept or not (a cameras.xml has ~10 per camera): bounds the parse time.
MAX_ELEMENTS_SEEN = 4_000_000
#: Deepest element nesting (a cameras.xml nests about 6 deep).
MAX_DEPTH = 64
#: cameras.xml sections that hold no sensor calibration: their elements are parsed but not kept
#: (a project's <cameras>/<markers>/<frames> can be most of the file).
SKIPPED_SUBTREES = {"cameras", "markers", "frames", "shapes", "scalebars", "components"}


#: Longest file text quoted in a message, characters.
QUOTE_LIMIT = 40


def _quote(value: str) -> str:
    """repr of file text for a message, cut to QUOTE_LIMIT characters."""
    return repr(value) if len(value) <= QUOTE_LIMIT else repr(value[:QUOTE_LIMIT]) + f"... ({len(value)} characters)"


class _Refused(Exception):
    """Raised inside an expat handler to stop the parse; carries the SceneError's message."""


def _parse_xml(path: Path) -> _Node:
    """Parse ``path`` with expat into _Node's; SceneError with the parser's line on bad XML.

    Hostile input is bounded: a DTD that declares entities is refused when expat reports the
    declaration (Metashape never writes one; entity expansion is how a few hundred bytes become
    gigabytes), element text is collected in a list and joined once, capped at MAX_ELEMENT_TEXT
    characters, and at most MAX_ELEMENTS elements are kept; time and memory stay linear in the
    file's size (<= MAX_XML_BYTES)."""
    try:
        size = path.stat().st_size
        if size > MAX_XML_BYTES:
            raise SceneError(f"{path}: calibration file is {size} bytes, more than {MAX_XML_BYTES}: save the sensor's "
                             "calibration alone (Metashape: Tools > Camera Calibration > Save) and name that file")
        data = path.read_bytes()
    except OSError as exc:
        raise SceneError(f"{path}: cannot read calibration: {exc.strerror or exc}") from None
    parser = xml.parsers.expat.ParserCreate()
    stack: list[_Node] = []
    parts: list[list[str]] = []                  # text pieces of each open element
    sizes: list[int] = []
    root: list[_Node] = []
    count = [0]                                  # elements kept
    skip = [0]                                   # nesting depth inside a skipped subtree
    seen = [0]                                   # elements inside skipped subtrees

    def refuse(what: str):
        raise _Refused(f"{path}:{parser.CurrentLineNumber}: {what}")

    def start(tag, attrib):
        parent = stack[-1] if stack else None
        count[0] += 1
        if count[0] > MAX_ELEMENTS:
            refuse(f"more than {MAX_ELEMENTS} elements: not a Metashape calibration or cameras.xml")
        if len(stack) >= MAX_DEPTH:
            refuse(f"elements nested more than {MAX_DEPTH} deep: not a Metashape calibration or cameras.xml")
        node = _Node(tag, dict(attrib), parser.CurrentLineNumber)
        if parent is not None:
            parent.children.append(node)
        else:
            root.append(node)
        stack.append(node)
        parts.append([])
        sizes.append(0)
        if tag in SKIPPED_SUBTREES:
            # its content is not kept: until its end tag, count nesting only, with the handlers
            # that cost the least per element (swapped once per subtree: swapping is not cheap)
            skip[0] = 0
            parser.StartElementHandler, parser.EndElementHandler = skip_start, skip_end
            parser.CharacterDataHandler = None

    def end(tag):
        node = stack.pop()
        pieces = parts.pop()
        sizes.pop()
        if pieces:
            node.text = "".join(pieces)

    def skip_start(tag, attrib):
        skip[0] += 1
        seen[0] += 1
        if seen[0] > MAX_ELEMENTS_SEEN:
            refuse(f"more than {MAX_ELEMENTS_SEEN} elements: save the sensor's calibration alone "
                   "(Metashape: Tools > Camera Calibration > Save) and name that file")

    def skip_end(tag):
        if skip[0]:
            skip[0] -= 1
            return
        parser.StartElementHandler, parser.EndElementHandler = start, end
        parser.CharacterDataHandler = text
        end(tag)                                 # the skipped subtree's own element

    def text(chars):
        if not stack:
            return
        sizes[-1] += len(chars)
        if sizes[-1] > MAX_ELEMENT_TEXT:
            node = stack[-1]
            raise _Refused(f"{path}:{node.line}: <{node.tag}> text is longer than {MAX_ELEMENT_TEXT} characters "
                           "(a calibration term is a number): not a Metashape calibration file")
        parts[-1].append(chars)

    def entity_decl(name, is_parameter_entity, *_):
        kind = "parameter entity" if is_parameter_entity else "entity"
        refuse(f"the DTD declares the {kind} {name!r}: entity declarations are refused "
               "(Metashape never writes them; they can expand to gigabytes)")

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = text
    parser.EntityDeclHandler = entity_decl
    try:
        parser.Parse(data, True)
    except _Refused as exc:
        raise SceneError(str(exc)) from None
    except xml.parsers.expat.ExpatError as exc:
        raise SceneError(f"{path}:{exc.lineno}: not well-formed XML: "
                         f"{xml.parsers.expat.ErrorString(exc.code)} (column {exc.offset + 1})") from None
    if not root:
        raise SceneError(f"{path}:1: empty XML document")
    return root[0]


def _number(path: Path, node: _Node, name: str, integer: bool = False) -> float | int:
    """Finite number from an element's text (or ``int`` for width/height)."""
    raw = node.text.strip()
    try:
        value = float(raw)
    except ValueError:
        raise SceneError(f"{path}:{node.line}: <{name}> is not a number: {_quote(raw)}") from None
    if not math.isfinite(value):
        raise SceneError(f"{path}:{node.line}: <{name}> must be finite, got {_quote(raw)}")
    if integer:
        if value != int(value) or value <= 0:
            raise SceneError(f"{path}:{node.line}: <{name}> must be a positive whole number of pixels, got {_quote(raw)}")
        return int(value)
    return value


def _attr_int(path: Path, node: _Node, attr: str) -> int:
    raw = node.attrib.get(attr)
    if raw is None:
        raise SceneError(f"{path}:{node.line}: <{node.tag}> has no {attr}= attribute")
    try:
        value = int(raw.strip())
    except ValueError:
        raise SceneError(f"{path}:{node.line}: <{node.tag} {attr}=> is not a whole number: {_quote(raw)}") from None
    if value <= 0:
        raise SceneError(f"{path}:{node.line}: <{node.tag} {attr}=> must be positive, got {value}")
    return value


def _check_projection(path: Path, name: str | None, line: int) -> None:
    if name is None:
        return
    name = name.strip()
    if name != SUPPORTED_PROJECTION:
        hint = (" (fisheye and spherical cameras use different projection models, which fxtex does not implement)"
                if name in ("fisheye", "spherical", "equirectangular", "cylindrical", "rpc") else "")
        raise SceneError(f"{path}:{line}: unsupported camera projection {_quote(name)}; only 'frame' is supported{hint}")


def _terms(path: Path, calib: _Node) -> dict[str, _Node]:
    """Child elements by tag; a repeated term is an error (which one would Metashape mean?)."""
    terms: dict[str, _Node] = {}
    for child in calib.children:
        if child.tag in terms and child.tag not in ("resolution",):
            raise SceneError(f"{path}:{child.line}: <{child.tag}> given twice (first on line {terms[child.tag].line})")
        terms.setdefault(child.tag, child)
    return terms


def _size(path: Path, calib: _Node, terms: dict[str, _Node], fallback: _Node | None) -> tuple[int, int]:
    """(width, height) in pixels from <width>/<height>, else <resolution width= height=> of the block
    or of its enclosing <sensor>."""
    if "width" in terms or "height" in terms:
        for name in ("width", "height"):
            if name not in terms:
                raise SceneError(f"{path}:{calib.line}: <{calib.tag}> has no <{name}>")
        return _number(path, terms["width"], "width", True), _number(path, terms["height"], "height", True)
    for holder in (calib, fallback):
        if holder is None:
            continue
        res = holder.find_all("resolution")
        if res:
            return _attr_int(path, res[0], "width"), _attr_int(path, res[0], "height")
    raise SceneError(f"{path}:{calib.line}: <{calib.tag}> has no <width>/<height> (or <resolution>)")


def _calibration_from_block(path: Path, calib: _Node, *, allow_old_format: bool,
                            sensor: _Node | None = None) -> Calibration:
    terms = _terms(path, calib)
    if "projection" in terms:
        _check_projection(path, terms["projection"].text, terms["projection"].line)
    width, height = _size(path, calib, terms, sensor)

    if "f" not in terms and "fx" in terms:
        return _old_format(path, calib, terms, width, height, allow_old_format)
    if "f" not in terms:
        raise SceneError(f"{path}:{calib.line}: <{calib.tag}> has no <f> (focal length in pixels)")

    values = {name: _number(path, terms[name], name) for name in OPTIONAL_TERMS if name in terms}
    f = _number(path, terms["f"], "f")
    if f <= 0:
        raise SceneError(f"{path}:{terms['f'].line}: <f> must be > 0 pixels, got {f!r}")
    if f + values.get("b1", 0.0) <= 0:
        raise SceneError(f"{path}:{terms['b1'].line}: f + b1 must be > 0 pixels, got {f + values['b1']!r}")
    unknown = sorted(set(terms) - set(OPTIONAL_TERMS) - IGNORED_ELEMENTS - {"f", "width", "height"})
    if unknown:
        log.debug("%s: ignoring calibration elements %s", path, ", ".join(unknown))
    return Calibration(width=width, height=height, f=f, **values)


def _old_format(path: Path, calib: _Node, terms: dict[str, _Node], width: int, height: int,
                allow: bool) -> Calibration:
    """PhotoScan <= 1.2: fx, fy, absolute cx, cy, skew, p1/p2 in Lens/OpenCV order (conventions.md §3)."""
    if not allow:
        raise SceneError(
            f"{path}:{terms['fx'].line}: old PhotoScan calibration format (<fx>/<fy>, absolute <cx>/<cy>); "
            "its pixel origin is not confirmed, so it is refused: re-save the calibration from Metashape "
            "(Tools > Camera Calibration > Save), or allow the old format explicitly")
    if "fy" not in terms:
        raise SceneError(f"{path}:{calib.line}: old-format calibration has <fx> but no <fy>")
    v = {name: _number(path, terms[name], name) for name in OLD_FORMAT_TERMS if name in terms}
    if v["fy"] <= 0 or v["fx"] <= 0:
        raise SceneError(f"{path}:{terms['fx'].line}: <fx>, <fy> must be > 0 pixels, got {v['fx']!r}, {v['fy']!r}")
    log.info("%s: converting an old PhotoScan calibration (fx/fy/skew, absolute cx/cy)", path)
    return Calibration(
        width=width, height=height, f=v["fy"], b1=v["fx"] - v["fy"], b2=v.get("skew", 0.0),
        cx=v.get("cx", 0.5 * width) - 0.5 * width, cy=v.get("cy", 0.5 * height) - 0.5 * height,
        k1=v.get("k1", 0.0), k2=v.get("k2", 0.0), k3=v.get("k3", 0.0), k4=v.get("k4", 0.0),
        p1=v.get("p2", 0.0), p2=v.get("p1", 0.0))


def _from_cameras_xml(path: Path, root: _Node, *, allow_old_format: bool, sensor: str | None) -> Calibration:
    """The <sensor> calibration of a Metashape cameras.xml (<document><chunk><sensors><sensor>)."""
    sensors: list[_Node] = []

    def walk(node: _Node) -> None:
        for child in node.children:
            if child.tag == "sensor":
                sensors.append(child)
            else:
                walk(child)

    walk(root)
    if not sensors:
        raise SceneError(f"{path}:{root.line}: <{root.tag}> is neither a <calibration> file nor a cameras.xml with <sensor>s")
    if sensor is not None:
        chosen = [s for s in sensors if sensor in (s.attrib.get("id"), s.attrib.get("label"))]
        if not chosen:
            names = ", ".join(repr(s.attrib.get("label", s.attrib.get("id", "?"))) for s in sensors)
            raise SceneError(f"{path}:{root.line}: no sensor with id or label {sensor!r} (sensors: {names})")
        sensors = chosen[:1]
    if len(sensors) > 1:
        names = ", ".join(f"{s.attrib.get('label', '?')!r} (id {s.attrib.get('id', '?')}, line {s.line})" for s in sensors)
        raise SceneError(f"{path}:{sensors[1].line}: the file holds {len(sensors)} sensors ({names}); choose one by id or label")
    node = sensors[0]
    blocks = node.find_all("calibration")
    if not blocks:
        raise SceneError(f"{path}:{node.line}: <sensor> {node.attrib.get('label', '')!r} has no <calibration> (not calibrated?)")
    by_class = {b.attrib.get("class", ""): b for b in blocks}
    block = by_class.get("adjusted") or by_class.get("initial") or blocks[0]
    _check_projection(path, block.attrib.get("type", node.attrib.get("type")), block.line)
    return _calibration_from_block(path, block, allow_old_format=allow_old_format, sensor=node)


def read_calibration(path: str | Path, *, allow_old_format: bool = False, sensor: str | None = None) -> Calibration:
    """Read a Metashape calibration XML (or a cameras.xml's sensor calibration).

    path : a ``<calibration>`` file, or a cameras.xml whose ``<sensor>`` holds ``<calibration>``.
    allow_old_format : accept and convert the PhotoScan <= 1.2 ``<fx>/<fy>/<skew>`` file.
    sensor : for a cameras.xml with several sensors, the sensor's ``id`` or ``label``.
    Returns the frame-model Calibration (pixels; cx, cy offsets from the image centre).
    Raises SceneError ``"<file>:<line>: ..."`` on unreadable or invalid input."""
    path = Path(path)
    root = _parse_xml(path)
    if root.tag == "calibration":
        _check_projection(path, root.attrib.get("type"), root.line)
        return _calibration_from_block(path, root, allow_old_format=allow_old_format)
    return _from_cameras_xml(path, root, allow_old_format=allow_old_format, sensor=sensor)
