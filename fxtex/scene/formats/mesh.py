"""Building meshes: OBJ through our own reader, PLY/GLB/glTF through trimesh; city models
(CityJSON, CityJSONSeq, CityGML) through cityjson.py / citygml.py, chosen by ``sniff_format``
from the file's content (read_model).

``read_buildings(path)`` returns one ``Building`` per OBJ ``o`` statement (per ``g`` statement
where the file has no ``o``; a repeated name starts another building), per scene geometry instance (GLB/glTF), or per connected component of faces sharing
vertices (an OBJ without o/g, a single PLY mesh). Each building holds only the vertices it uses,
reindexed in input order, with coordinates copied bit-exactly as float64.

OBJ specifics: ``v x y z [w | r g b]``, ``f`` with ``i``, ``i/t``, ``i/t/n``, ``i//n`` and negative
(relative) indices; vt, vn, vp, mtllib, usemtl, s, l, comments and other statements are ignored.
Polygons are triangulated as a fan when strictly convex, else by ear clipping in their plane (a
fan of a concave roof outline would fold over itself); zero-area triangles from collinear
polygon corners are dropped. ``Building.face_lines`` keeps the 1-based line of each triangle's
polygon. Every error is a SceneError "path:line: message".
"""
from __future__ import annotations

import gzip
import math
import re
import zlib
import warnings
from pathlib import Path

import numpy as np
import trimesh

from ...errors import SceneError
from ..building import Building
from ..topology import DEGENERATE_AREA_M2, check_degenerate, vertex_components, weld_vertices
# the polygon code the city-model readers share (polygons.py imports nothing of this module)
from .polygons import CONVEX_CORNER_FRACTION, MAX_COORDINATE_M, MAX_EAR_CLIP_CORNERS, _ear_clip  # noqa: F401

OBJ_SUFFIXES = {".obj"}
TRIMESH_SUFFIXES = {".ply", ".glb", ".gltf"}


def read_buildings(path: Path, lod: str | None = None) -> list[Building]:
    """Read building models from an OBJ, PLY, GLB or glTF mesh or a CityJSON / CityJSONSeq /
    CityGML city model (``read_model``; the format from the file's content).

    Returns buildings in file order; vertices (n, 3) float64 world metres (E, N, H) as written,
    faces (m, 3) int64 triangles (winding as in the file; ``facades.orient_faces`` makes it
    outward). lod : city models only ("2.2"; None: the highest LOD2 per object). Raises
    SceneError naming the file (and line for OBJ) for anything unreadable."""
    return read_model(path, lod)[0]


#: bytes looked at to tell a file's format (a CityGML namespace or "type": "CityJSON" sit near the start)
SNIFF_BYTES = 1 << 16


def sniff_format(path: Path) -> str:
    """The building file's format from its content, else its extension: "cityjson", "cityjsonseq",
    "citygml", "obj" or "trimesh" (PLY/GLB/glTF). Gzip files (.gml.gz, .city.json.gz) are looked
    into. SceneError for a file that is none of these."""
    path = Path(path)
    if not path.is_file():
        raise SceneError(f"{path}: building file not found")
    try:
        with open(path, "rb") as fh:
            head = fh.read(SNIFF_BYTES)
        if head[:2] == b"\x1f\x8b":
            try:
                with gzip.open(path, "rb") as fh:
                    head = fh.read(SNIFF_BYTES)
            except (OSError, EOFError, zlib.error) as e:
                raise SceneError(f"{path}: broken gzip file: {e}") from e
    except OSError as e:
        raise SceneError(f"{path}: cannot read: {e.strerror or e}") from e
    suffix = path.suffix.lower()
    if head[:4] == b"glTF" or head[:3] == b"ply":
        return "trimesh"
    text = head.lstrip(b"\xef\xbb\xbf").lstrip()
    if text[:1] == b"{":
        first = text.split(b"\n", 1)
        if re.search(rb'"type"\s*:\s*"CityJSON"', head):
            # CityJSONSeq: a one-line CityJSON header, then one CityJSONFeature a line
            if len(first) == 2 and re.search(rb'"type"\s*:\s*"CityJSONFeature"', first[1]):
                return "cityjsonseq"
            return "cityjsonseq" if path.name.lower().endswith((".jsonl", ".jsonl.gz")) else "cityjson"
        if suffix == ".gltf" or b'"asset"' in head:
            return "trimesh"
        return "cityjson"          # a JSON file that is not a glTF: the reader says what is wrong
    if text[:1] == b"<":
        if re.search(rb"http://www\.opengis\.net/citygml", head):
            return "citygml"
        raise SceneError(f"{path}: an XML file without a CityGML namespace (http://www.opengis.net/citygml/...): "
                         "not a city model fxtex reads")
    if suffix in OBJ_SUFFIXES:
        return "obj"
    if suffix in TRIMESH_SUFFIXES:
        return "trimesh"
    raise SceneError(f"{path}: unknown building file format {path.suffix!r} (expected OBJ, PLY, GLB, glTF, "
                     "CityJSON (.city.json), CityJSONSeq (.city.jsonl) or CityGML (.gml, .xml, .gz))")


def read_model(path: Path, lod: str | None = None):
    """(buildings, city model) of a building file: the CityModel (fxtex.scene.formats.citymodel)
    for CityJSON, CityJSONSeq and CityGML, None for mesh formats. ``sniff_format`` chooses the
    reader: CityJSON -> cityjson.read_cityjson(path, lod=lod), CityGML ->
    citygml.read_citygml(path, lod=lod); both return a CityModel. lod : see read_buildings."""
    path = Path(path)
    kind = sniff_format(path)
    if kind in ("cityjson", "cityjsonseq"):
        from .cityjson import read_cityjson     # on use: a mesh scene never loads the city-model readers
        model = read_cityjson(path, lod=lod)
        return model.buildings, model
    if kind == "citygml":
        try:
            from .citygml import read_citygml   # on use: lxml only for CityGML scenes
        except ImportError as e:
            raise SceneError(f"{path}: CityGML is not supported by this fxtex yet (no CityGML reader: {e})") from e
        model = read_citygml(path, lod=lod)
        return model.buildings, model
    if lod is not None:
        raise SceneError(f"{path}: [buildings] lod = {lod!r} is for city models (CityJSON, CityGML), "
                         "not for a mesh file")
    if kind == "obj":
        return _read_obj(path), None
    return _read_trimesh(path), None


# --------------------------------------------------------------------------- OBJ

def _read_obj(path: Path) -> list[Building]:
    try:
        text = path.read_text(encoding="utf-8-sig", errors="replace")   # a BOM would hide the first statement
    except OSError as e:
        raise SceneError(f"{path}: cannot read: {e.strerror or e}") from e

    scan = _scan_obj_fast(path, text)
    if scan is None:
        scan = _scan_obj(path, text)
    V, raw, counts, lines, fnv, fo, fg, o_starts, g_starts = scan
    nv = len(V)

    start = np.r_[0, np.cumsum(counts)[:-1]]
    poly_of = np.repeat(np.arange(len(counts)), counts)
    nvp = fnv[poly_of]
    idx = np.where(raw < 0, raw + nvp, raw - 1)
    invalid = (raw == 0) | (idx < 0) | (idx >= nv)
    if invalid.any():
        j = int(np.flatnonzero(invalid)[0])
        p = int(poly_of[j])
        have = f"{int(nvp[j])} defined so far" if raw[j] < 0 else f"{nv} in file"
        raise SceneError(f"{path}:{lines[p]}: vertex index {int(raw[j])} out of range ({have})")

    tri, tri_poly = _triangulate(path, V, idx, start, counts, lines)

    # buildings: 'o' statements, else 'g' statements, else connected components
    if o_starts or g_starts:
        starts = o_starts if o_starts else g_starts
        group = (fo if o_starts else fg)[tri_poly]

        def label(gid: int) -> tuple[str, str]:
            if gid < 0:
                return path.stem, f"{path.name}: faces before the first object"
            line, name = starts[gid]
            return name, f"{path.name}:{line}: object {name}"
    else:
        group = vertex_components(tri, nv, weld_vertices(V))

        def label(gid: int) -> tuple[str, str]:
            return f"{path.stem}_{gid}", f"{path.name}: component {gid}"
    return _subsets(group, label, V, tri, lines[tri_poly])


def _scan_obj(path: Path, text: str):
    """Line-by-line scan of an OBJ (any layout _scan_obj_fast leaves): (V (n, 3) float64, raw
    OBJ indices (k,) int64 of all polygons' corners, corners per polygon, 1-based line per
    polygon, vertices defined before each polygon, current 'o' and 'g' statement per polygon
    (-1 before any), [(line, name)] of the 'o' and of the 'g' statements). SceneError
    "path:line: ..." for a malformed statement."""
    # One pass collects tokens as strings; numbers are converted in bulk afterwards (3x faster).
    # Anything the bulk conversion rejects is located by _strict_scan, which names the line.
    coords: list[str] = []        # x y z of every vertex, flat
    fidx: list[str] = []          # raw OBJ vertex indices, all polygons concatenated
    fcount: list[int] = []        # corners per polygon
    fline: list[int] = []         # 1-based line per polygon
    fnv: list[int] = []           # vertices defined before the polygon (for relative indices)
    fo: list[int] = []            # current 'o' statement per polygon (-1 before any)
    fg: list[int] = []            # current 'g' statement per polygon
    o_starts: list[tuple[int, str]] = []   # (line, name) of each 'o' statement
    g_starts: list[tuple[int, str]] = []
    cur_o = cur_g = -1
    nv = 0
    lineno = 0
    for lineno, line in enumerate(text.splitlines(), 1):
        if "#" in line:
            line = line.split("#", 1)[0]
        parts = line.split()
        if not parts:
            continue
        key = parts[0]
        if key == "v":
            if len(parts) < 4:
                raise SceneError(f"{path}:{lineno}: malformed vertex {line.strip()!r} (expected 'v x y z')")
            coords += parts[1:4]
            nv += 1
        elif key == "f":
            n = len(parts) - 1
            if n < 3:
                raise SceneError(f"{path}:{lineno}: face with {n} vertices (need at least 3)")
            if "/" in line:
                fidx += [t.split("/", 1)[0] for t in parts[1:]]
            else:
                fidx += parts[1:]
            fcount.append(n)
            fline.append(lineno)
            fnv.append(nv)
            fo.append(cur_o)
            fg.append(cur_g)
        elif key == "o" or key == "g":
            name = " ".join(parts[1:]) or f"{path.stem}_{lineno}"
            if key == "o":
                cur_o = len(o_starts)
                o_starts.append((lineno, name))
            else:
                cur_g = len(g_starts)
                g_starts.append((lineno, name))
        # everything else (vt, vn, vp, mtllib, usemtl, s, l, ...) carries no geometry we use

    try:
        V = np.fromiter(map(float, coords), dtype=np.float64, count=len(coords)).reshape(-1, 3)
        raw = np.fromiter(map(int, fidx), dtype=np.int64, count=len(fidx))
    except (ValueError, OverflowError):     # OverflowError: an index past int64
        _strict_scan(path, text)
        raise
    # float()/int() also take "1_000", "nan" and "inf": not numbers in an OBJ
    if not np.isfinite(V).all() or "_" in "".join(coords) or "_" in "".join(fidx) or (
            V.size and np.abs(V).max() > MAX_COORDINATE_M):
        _strict_scan(path, text)
    if not fcount:
        raise SceneError(f"{path}:{lineno}: no faces in file")
    return (V, raw, np.array(fcount, np.int64), np.array(fline, np.int64), np.array(fnv, np.int64),
            np.array(fo, np.int64), np.array(fg, np.int64), o_starts, g_starts)


#: whitespace other than space, tab, \n and \r: str.split() and str.splitlines() (the line-by-line
#: scan) treat some as separators or line breaks, so a file holding any is left to that scan
_ODD_WHITESPACE = re.compile(r"[^\S \t\n\r]")


def _scan_obj_fast(path: Path, text: str):
    """``_scan_obj``'s result, the v and f statements parsed in bulk (numpy over the file's
    bytes, no Python step per line), for the usual layout: every statement at the start of its
    line, 'v x y z' with three coordinates, no comment after a statement. None for anything else
    (other layouts, and every malformed file: _scan_obj then reads it and names the line).
    Numbers are parsed by numpy's correctly rounded text parser: the float64 values as written,
    bit for bit the same as float()."""
    if text.count("\r") != text.count("\r\n"):
        return None
    b = np.frombuffer(text.encode("utf-8"), np.uint8)
    if ((b == 11) | (b == 12) | ((b >= 28) & (b <= 31))).any() or ((b >= 128).any() and _ODD_WHITESPACE.search(text)):
        return None
    pad = np.concatenate([b, np.array([10, 10], np.uint8)])
    nl = np.flatnonzero(b == 10)
    starts = np.r_[0, nl + 1]
    ends = np.r_[nl, len(b)]                          # each line's \n (or the end of the text)
    if len(b) and b[-1] == 10:                        # no line after the last \n (as splitlines)
        starts, ends = starts[:-1], ends[:-1]
    c0 = pad[starts]
    c1 = np.where(ends - starts >= 2, pad[starts + 1], 10)
    gap = (c1 == 32) | (c1 == 9)
    bare = (c1 == 10) | (c1 == 13)                    # the key alone on its line
    if ((c0 == 32) | (c0 == 9)).any() or (np.isin(c0, (ord("v"), ord("f"))) & bare).any():
        return None                                   # indented statements; 'v' or 'f' with nothing
    isv = (c0 == ord("v")) & gap
    isf = (c0 == ord("f")) & gap
    iso = (c0 == ord("o")) & (gap | bare)
    isg = (c0 == ord("g")) & (gap | bare)
    hashes = np.flatnonzero(b == ord("#"))
    if len(hashes):
        in_line = np.searchsorted(starts, hashes, side="right") - 1
        if (isv | isf | iso | isg)[in_line].any():
            return None                               # a comment after a statement
    fl = np.flatnonzero(isf)
    if not len(fl):
        return None

    # the lines cover the text (with pad's \n after an unterminated last line) one after another
    span = ends - starts + 1
    kind_of_byte = np.repeat((isv + 2 * isf).astype(np.uint8), span)
    text_bytes = pad[:int(ends[-1]) + 1]

    def block(code: int) -> tuple[np.ndarray, np.ndarray]:
        """The bytes of the lines of kind ``code`` (1 v, 2 f; from the key on, with their \n),
        one after the other, and where each line starts in them."""
        lens = span[(isv + 2 * isf) == code]
        return text_bytes[kind_of_byte == code], np.cumsum(lens) - lens

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")            # older numpy warns on unparsed text
            vb, vfirst = block(1)
            vb[vfirst] = 32                           # the key 'v'
            if (vb == ord("_")).any():
                return None
            # three numbers on every v line ('v x y z w' and 'v x y z r g b' take the other scan)
            blank = (vb == 32) | (vb == 9) | (vb == 10) | (vb == 13)
            word = np.flatnonzero(~blank[1:] & blank[:-1]) + 1
            if not (np.bincount(np.searchsorted(vfirst, word, side="right") - 1, minlength=len(vfirst)) == 3).all():
                return None
            V = np.fromstring(vb.tobytes(), dtype=np.float64, sep=" ") if len(vb) else np.zeros(0)
            fb, ffirst = block(2)
            # the key 'f' becomes index 0 (no OBJ index is 0): the zeros mark where polygons start
            fb[ffirst] = ord("0")
            if (fb == ord("_")).any():
                return None
            slash = fb == ord("/")
            if slash.any():                           # i/t/n: keep i
                space = (fb == 32) | (fb == 9) | (fb == 10) | (fb == 13)
                if (slash[1:] & space[:-1]).any():
                    return None                       # a corner with no vertex index ('/2')
                at = np.arange(len(fb))
                token_start = np.maximum.accumulate(np.where(space, at, 0))
                last_slash = np.maximum.accumulate(np.where(slash, at, -1))
                fb = fb[~(last_slash > token_start)]
            raw = np.fromstring(fb.tobytes(), dtype=np.int64, sep=" ")
    except (ValueError, Warning):
        return None
    nv = int(isv.sum())
    if len(V) != 3 * nv or not np.isfinite(V).all() or (V.size and np.abs(V).max() > MAX_COORDINATE_M):
        return None
    V = V.reshape(-1, 3)
    zero = np.flatnonzero(raw == 0)
    if len(zero) != len(fl) or (len(raw) and (raw.max() == np.iinfo(np.int64).max or raw.min() == np.iinfo(np.int64).min)):
        return None                                   # an index 0, or past int64
    counts = np.diff(np.r_[zero, len(raw)]) - 1
    if counts.min() < 3:
        return None
    raw = np.delete(raw, zero)

    def named(sel: np.ndarray) -> list[tuple[int, str]]:
        out = []
        for i in sel.tolist():
            name = " ".join(text_of(i).split()[1:])
            out.append((i + 1, name or f"{path.stem}_{i + 1}"))
        return out

    def text_of(i: int) -> str:
        return b[starts[i]:ends[i]].tobytes().decode("utf-8")

    o_starts, g_starts = named(np.flatnonzero(iso)), named(np.flatnonzero(isg))
    return (V, raw, counts.astype(np.int64), fl + 1, np.cumsum(isv)[fl], np.cumsum(iso)[fl] - 1,
            np.cumsum(isg)[fl] - 1, o_starts, g_starts)

def _strict_scan(path: Path, text: str) -> None:
    """Slow, line-by-line check of every v and f statement: raises SceneError at the first line
    whose numbers do not parse or are not finite (only called once bulk parsing has failed)."""
    for lineno, line in enumerate(text.splitlines(), 1):
        parts = line.split("#", 1)[0].split()
        if not parts or parts[0] not in ("v", "f"):
            continue
        toks = parts[1:4] if parts[0] == "v" else [t.split("/", 1)[0] for t in parts[1:]]
        for t in toks:
            try:
                x = float(t) if parts[0] == "v" else int(t)
            except ValueError:
                x = None
            if x is None or "_" in t or not math.isfinite(x) or (parts[0] == "f" and abs(x) >= 1 << 63):
                what = "vertex coordinate" if parts[0] == "v" else "face index"
                raise SceneError(f"{path}:{lineno}: malformed {what} {_quote(t)} in {_quote(line.strip())}")
            if parts[0] == "v" and abs(x) > MAX_COORDINATE_M:
                raise SceneError(f"{path}:{lineno}: vertex coordinate {t} is beyond +-{MAX_COORDINATE_M:g} m "
                                 "(projected metres expected)")


def _quote(value: str, limit: int = 40) -> str:
    """repr of file text for a message, cut to ``limit`` characters."""
    return repr(value) if len(value) <= limit else repr(value[:limit]) + f"... ({len(value)} characters)"


def _split(group: np.ndarray) -> list[tuple[int, np.ndarray]]:
    """(label, ascending indices) per distinct label, in order of each label's first index."""
    order = np.argsort(group, kind="stable")
    g = group[order]
    cut = np.flatnonzero(np.r_[True, g[1:] != g[:-1]])
    chunks = np.split(order, cut[1:])
    chunks.sort(key=lambda c: c[0])
    return [(int(group[c[0]]), c) for c in chunks]


def _subsets(group: np.ndarray, label, V: np.ndarray, tri: np.ndarray,
             tri_lines: np.ndarray) -> list[Building]:
    """One building per distinct ``group`` value (per triangle), in order of first triangle, named
    ``label(group value) -> (name, source)``, each with only the vertices its triangles use,
    reindexed in input order (vectorised over all buildings)."""
    chunks = _split(group)
    order = np.concatenate([c for _, c in chunks])
    sizes = np.array([len(c) for _, c in chunks])
    rank = np.repeat(np.arange(len(chunks)), sizes)               # building of each ordered triangle
    nv = len(V)
    key = (rank[:, None] * nv + tri[order]).ravel()               # (building, vertex) per corner
    ukey, inverse = np.unique(key, return_inverse=True)
    ub = ukey // nv                                               # building of each used vertex
    vstart = np.searchsorted(ub, np.arange(len(chunks) + 1))
    local = (inverse.ravel() - vstart[np.repeat(rank, 3)]).reshape(-1, 3)
    used = ukey % nv
    tstart = np.r_[0, np.cumsum(sizes)]
    out = []
    for b, (gval, _) in enumerate(chunks):
        name, source = label(gval)
        t0, t1 = tstart[b], tstart[b + 1]
        out.append(Building(name=name, vertices=V[used[vstart[b]:vstart[b + 1]]],
                            faces=local[t0:t1].copy(), source=source,
                            face_lines=np.asarray(tri_lines[order[t0:t1]], dtype=np.int64)))
    return out


def _triangulate(path: Path, V: np.ndarray, idx: np.ndarray, start: np.ndarray, counts: np.ndarray,
                 lines: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Triangles (T, 3) int64 and their polygon (T,) int64, in polygon order; raises SceneError
    for a polygon with area < DEGENERATE_AREA_M2."""
    npoly = len(counts)
    ntri = counts - 2
    tri_poly = np.repeat(np.arange(npoly), ntri)
    k = np.arange(len(tri_poly)) - np.repeat(np.cumsum(ntri) - ntri, ntri) + 1   # 1..n-2
    s = start[tri_poly]
    fan = np.column_stack([idx[s], idx[s + k], idx[s + k + 1]])
    a = V[fan[:, 0]]
    cross = np.cross(V[fan[:, 1]] - a, V[fan[:, 2]] - a)                      # 2 x vector area
    newell = np.column_stack([np.bincount(tri_poly, cross[:, i], npoly) for i in range(3)])
    parea = 0.5 * np.linalg.norm(newell, axis=1)
    bad = ~(parea >= DEGENERATE_AREA_M2)
    if bad.any():
        p = int(np.flatnonzero(bad)[0])
        raise SceneError(f"{path}:{lines[p]}: degenerate (zero-area) face (area {parea[p]:.3g} m²)")

    # strict convexity of polygons with more than 3 corners, vectorised over all corners;
    # the others are ear-clipped (a fan of a concave outline folds over itself)
    tri, poly = fan, tri_poly
    big = counts > 3
    if big.any():
        corner_poly = np.repeat(np.arange(npoly), counts)
        pos = np.arange(len(idx)) - start[corner_poly]
        n = counts[corner_poly]
        prev = idx[start[corner_poly] + (pos - 1) % n]
        nxt = idx[start[corner_poly] + (pos + 1) % n]
        e1 = V[idx] - V[prev]
        e2 = V[nxt] - V[idx]
        N = newell[corner_poly] / np.linalg.norm(newell[corner_poly], axis=1)[:, None]
        turn = np.einsum("ij,ij->i", np.cross(e1, e2), N)
        strict = turn > CONVEX_CORNER_FRACTION * np.linalg.norm(e1, axis=1) * np.linalg.norm(e2, axis=1)
        convex = np.ones(npoly, bool)
        np.logical_and.at(convex, corner_poly, strict)
        redo = np.flatnonzero(big & ~convex)
        huge = redo[counts[redo] > MAX_EAR_CLIP_CORNERS]
        if len(huge):
            p = int(huge[0])
            raise SceneError(f"{path}:{lines[p]}: concave polygon with {int(counts[p])} corners, more than "
                             f"{MAX_EAR_CLIP_CORNERS}: split it into smaller polygons")
        if len(redo):
            keep = ~np.isin(tri_poly, redo)
            new_tris, new_poly = [fan[keep]], [tri_poly[keep]]
            for p in redo.tolist():
                corners = idx[start[p]:start[p] + counts[p]]
                tris = _ear_clip(V[corners], newell[p])
                new_tris.append(corners[tris].reshape(-1, 3))
                new_poly.append(np.full(len(tris), p, np.int64))
            tri = np.concatenate(new_tris)
            poly = np.concatenate(new_poly)
            order = np.argsort(poly, kind="stable")
            tri, poly = tri[order], poly[order]
    # drop zero-area slivers (collinear corners) of otherwise good polygons
    a = V[tri[:, 0]]
    area = 0.5 * np.linalg.norm(np.cross(V[tri[:, 1]] - a, V[tri[:, 2]] - a), axis=1)
    ok = area >= DEGENERATE_AREA_M2
    if not ok.all():
        tri, poly = tri[ok], poly[ok]
    return tri, poly


# --------------------------------------------------------------------------- PLY / GLB / glTF

def _read_trimesh(path: Path) -> list[Building]:
    try:
        loaded = trimesh.load(path, process=False, maintain_order=True, force=None)
    except Exception as e:  # trimesh raises many types for bad files
        raise SceneError(f"{path}: cannot read {path.suffix.lstrip('.').upper()}: {e}") from e
    pieces: list[tuple[str, str, np.ndarray, np.ndarray]] = []
    if isinstance(loaded, trimesh.Scene):
        geometry_nodes = loaded.graph.geometry_nodes
        for gname, geom in loaded.geometry.items():
            if not isinstance(geom, trimesh.Trimesh) or len(geom.faces) == 0:
                continue
            for node in sorted(geometry_nodes.get(gname, [])):
                transform, _ = loaded.graph[node]
                v = np.asarray(geom.vertices, dtype=np.float64)
                T = np.asarray(transform, dtype=np.float64)
                if not np.array_equal(T, np.eye(4)):
                    v = v @ T[:3, :3].T + T[:3, 3]
                pieces.append((str(node), f"{path.name}: node {node}", v, np.asarray(geom.faces, np.int64)))
    elif isinstance(loaded, trimesh.Trimesh) and len(loaded.faces):
        v = np.asarray(loaded.vertices, dtype=np.float64)
        f = np.asarray(loaded.faces, dtype=np.int64)
        check_degenerate(v, f, str(path))
        comp = vertex_components(f, len(v), weld_vertices(v))
        for k, t in _split(comp):
            pieces.append((f"{path.stem}_{k}", f"{path.name}: component {k}", v, f[t]))
    if not pieces:
        raise SceneError(f"{path}: no faces in file")
    out = []
    for name, source, v, f in pieces:
        if not np.isfinite(v).all():
            raise SceneError(f"{path}: {name}: non-finite vertex coordinate")
        if v.size and np.abs(v).max() > MAX_COORDINATE_M:
            raise SceneError(f"{path}: {name}: vertex coordinate {np.abs(v).max():g} is beyond +-{MAX_COORDINATE_M:g} m "
                             "(projected metres expected)")
        check_degenerate(v, f, f"{path}: {name}")
        out += _subsets(np.zeros(len(f), np.int64), lambda _, n=name, s=source: (n, s), v, f, np.zeros(len(f), np.int64))
    return out
