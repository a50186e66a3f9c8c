"""A 1 GB-class CityGML 2.0 file read in bounded memory (issue 13): peak RSS and time of read_citygml.

    .venv/bin/python benchmarks/citygml_big.py [--mb 1000] [--dir /tmp] [--keep] [--copy]

Writes a synthetic city (gabled houses on a grid at UTM-like coordinates: 5 walls with the gable
ends as pentagons, 2 roof planes, a ground polygon; polygons with gml:id, rings without; an
lod2Solid whose shell refers by xlink:href to the boundedBy polygons; generic attributes), streamed
to disk a thousand buildings at a time (never held in memory), then reads it with
fxtex.scene.formats.citygml.read_citygml in a child process and prints the child's peak RSS, the
reader's time and what it read. The buildings it returns (float64 vertices, triangles, one
SourceSurface per polygon) are what memory holds at the end; the XML tree never is (each building
is cleared once read).
"""
from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT)]

HEAD = """<?xml version="1.0" encoding="UTF-8"?>
<core:CityModel xmlns:core="http://www.opengis.net/citygml/2.0" xmlns:bldg="http://www.opengis.net/citygml/building/2.0"
 xmlns:gen="http://www.opengis.net/citygml/generics/2.0" xmlns:gml="http://www.opengis.net/gml"
 xmlns:xlink="http://www.w3.org/1999/xlink">
 <gml:boundedBy><gml:Envelope srsName="urn:ogc:def:crs:EPSG::25832" srsDimension="3"><gml:lowerCorner>500000 5400000 100</gml:lowerCorner><gml:upperCorner>520000 5420000 140</gml:upperCorner></gml:Envelope></gml:boundedBy>
"""
TAIL = "</core:CityModel>\n"


def _house(i: int) -> str:
    """One gabled house, 10 x 8 m, eaves 6 m, ridge 9 m, on a 14 m grid."""
    gx, gy = i % 1400, i // 1400
    x0, y0, z0 = 500000.0 + 14.0 * gx + 0.125, 5400000.0 + 14.0 * gy + 0.375, 100.0 + (i % 7) * 0.5
    x1, y1, ym, ze, zr = x0 + 10.0, y0 + 8.0, y0 + 4.0, z0 + 6.0, z0 + 9.0
    polys = {
        "GroundSurface": [[(x0, y0, z0), (x0, y1, z0), (x1, y1, z0), (x1, y0, z0)]],
        "WallSurface": [[(x0, y0, z0), (x1, y0, z0), (x1, y0, ze), (x0, y0, ze)],
                        [(x1, y1, z0), (x0, y1, z0), (x0, y1, ze), (x1, y1, ze)],
                        [(x1, y0, z0), (x1, y1, z0), (x1, y1, ze), (x1, ym, zr), (x1, y0, ze)],
                        [(x0, y1, z0), (x0, y0, z0), (x0, y0, ze), (x0, ym, zr), (x0, y1, ze)]],
        "RoofSurface": [[(x0, y0, ze), (x1, y0, ze), (x1, ym, zr), (x0, ym, zr)],
                        [(x1, y1, ze), (x0, y1, ze), (x0, ym, zr), (x1, ym, zr)]],
    }
    bid = f"DEBW_{i:08d}"
    refs, surfaces, k = [], [], 0
    for kind, rings in polys.items():
        for ring in rings:
            pid = f"{bid}_p{k}"
            k += 1
            refs.append(f'<gml:surfaceMember xlink:href="#{pid}"/>')
            pos = " ".join(f"{c:.3f}" for p in ring + ring[:1] for c in p)
            surfaces.append(
                f'  <bldg:boundedBy><bldg:{kind} gml:id="{pid}_s"><bldg:lod2MultiSurface><gml:MultiSurface>'
                f'<gml:surfaceMember><gml:Polygon gml:id="{pid}"><gml:exterior><gml:LinearRing>'
                f'<gml:posList srsDimension="3">{pos}</gml:posList></gml:LinearRing></gml:exterior></gml:Polygon>'
                f"</gml:surfaceMember></gml:MultiSurface></bldg:lod2MultiSurface></bldg:{kind}></bldg:boundedBy>\n")
    return (f' <core:cityObjectMember>\n  <bldg:Building gml:id="{bid}">\n'
            f'  <gen:stringAttribute name="Gemeindeschluessel"><gen:value>08{i % 1000:03d}000</gen:value></gen:stringAttribute>\n'
            f"  <bldg:function>31001_1000</bldg:function>\n  <bldg:roofType>3100</bldg:roofType>\n"
            f'  <bldg:measuredHeight uom="urn:adv:uom:m">9.0</bldg:measuredHeight>\n'
            f'  <bldg:lod2Solid><gml:Solid><gml:exterior><gml:CompositeSurface>{"".join(refs)}'
            "</gml:CompositeSurface></gml:exterior></gml:Solid></bldg:lod2Solid>\n"
            + "".join(surfaces) + "  </bldg:Building>\n </core:cityObjectMember>\n")


def write_city(path: Path, megabytes: float) -> int:
    """Write the city to ``path`` until it holds ``megabytes`` MB; returns the buildings written."""
    target = int(megabytes * 1e6)
    n = 0
    with open(path, "w", encoding="utf-8") as f:
        f.write(HEAD)
        size = len(HEAD)
        while size < target:
            block = "".join(_house(i) for i in range(n, n + 1000))
            f.write(block)
            size += len(block)
            n += 1000
        f.write(TAIL)
    return n


def _child(path: str, copy: bool) -> None:
    from fxtex.scene.formats.citygml import read_citygml

    t, c = time.perf_counter(), time.process_time()
    model = read_citygml(path)
    dt, dc = time.perf_counter() - t, time.process_time() - c
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    s = model.stats
    print(f"read_citygml: {len(model.buildings):,} buildings, {s['polygons']:,} polygons, "
          f"{s['vertices']:,} vertices in {dt:.1f} s (CPU {dc:.1f} s, load average {os.getloadavg()[0]:.1f}); "
          f"peak RSS {peak_mb:,.0f} MB ({peak_mb * 1024 / len(model.buildings):.1f} kB per building)")
    if copy:
        # the writer's stream copy of the whole file (every polygon named, no texture: no bake here)
        from fxtex.output.citygml import _Copier, appearance_text

        out = Path(path).with_suffix(".copy.gml")
        t, c = time.perf_counter(), time.process_time()
        with out.open("wb") as dst:
            _Copier(model.document, {}, appearance_text(model.version, "fxtex", [], {}), dst).run()
        dt, dc = time.perf_counter() - t, time.process_time() - c
        grew = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024 - peak_mb
        print(f"writer stream copy: {out.stat().st_size / 1e6:,.0f} MB in {dt:.1f} s (CPU {dc:.1f} s); "
              f"peak RSS grew by {grew:,.0f} MB")
        out.unlink()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mb", type=float, default=1000.0, help="file size in MB (default 1000)")
    ap.add_argument("--dir", default="/tmp", help="where the file is written (default /tmp)")
    ap.add_argument("--keep", action="store_true", help="keep the file")
    ap.add_argument("--copy", action="store_true", help="also time the writer's stream copy of the file")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        _child(args.child, args.copy)
        return
    path = Path(args.dir) / f"fxtex_citygml_big_{int(args.mb)}mb.gml"
    t = time.perf_counter()
    n = write_city(path, args.mb)
    print(f"wrote {path}: {path.stat().st_size / 1e6:,.0f} MB, {n:,} buildings in {time.perf_counter() - t:.0f} s")
    try:
        subprocess.run([sys.executable, __file__, "--child", str(path)] + (["--copy"] if args.copy else []),
                       check=True, env={**os.environ})
    finally:
        if not args.keep:
            path.unlink()


if __name__ == "__main__":
    main()
