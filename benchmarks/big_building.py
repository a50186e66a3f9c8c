"""Benchmark: one building of ~200,000 triangles (issue 9, point 7): facades, ``fxtex info``, layout.

The building is a domed rotunda, as real LOD2 models of cathedrals and stations have: a
``--sides``-sided drum whose walls are each tessellated into a grid of small coplanar triangles
(region growing must merge them into one facade per side), and a latitude-longitude dome whose
quads are planar (two triangles each, one facade per quad: tens of thousands of small facades).

Timed, each the best of ``--repeat``:
  orient       facades.orient_faces (consistent outward winding)
  facades      facades.extract_facades (orientation + planar regions + texture frames)
  estimate     fxtex.estimate.estimate_bake (texels, atlas pages and bytes, memory)
  layout       atlas.pack_charts of the facades' charts
  bake layout stage  what pipeline.bake times as "layout": packing, outward faces, texel masks,
               facade corners and texel centres; the masks as pipeline.bake makes them today
               (pipeline.texel_mask, a loop over each facade's triangles) and by
               facades.texel_masks (all triangles at once, the same masks)
  load_scene   reading the scene folder (the OBJ of the building, one photo header)
  info         ``fxtex info`` in-process on a scene folder holding the building (load + facades + estimate);
               also its CPU time (time.process_time: on a shared machine, nearer an idle run's wall time)

Run: PYTHONPATH=. .venv/bin/python benchmarks/big_building.py [--triangles 200000] [--repeat 3]
"""
from __future__ import annotations

import argparse
import contextlib
import io
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from common import best  # noqa: E402  (benchmarks/common.py)
from fxtex.scene.load import Building  # noqa: E402

#: world offset of the building (projected coordinates, as real exports have)
ORIGIN = np.array([500_000.0, 4_400_000.0, 30.0])
#: meridians of the dome (360 / 240 = 1.5 degrees apart: more than the 1 degree plane tolerance)
DOME_SEGMENTS = 240


def rotunda(triangles: int = 200_000, sides: int = 64, radius: float = 30.0, height: float = 25.0):
    """(vertices (n, 3) float64 world metres, faces (m, 3) int64) of a domed rotunda of about
    ``triangles`` triangles: half in the drum's walls (and a floor fan), the rest in a dome set
    on the drum. Outward winding."""
    # drum: `sides` walls, each a grid of gu x gv quads (2 triangles each)
    per_wall = max(2, triangles // 2 // sides)
    gv = max(1, int(math.sqrt(per_wall / 2)))
    gu = max(1, per_wall // (2 * gv))
    ang = 2 * math.pi * np.arange(sides + 1) / sides
    corner = np.column_stack([radius * np.cos(ang), radius * np.sin(ang)])           # (sides+1, 2)
    s = np.arange(gu + 1) / gu
    t = np.arange(gv + 1) / gv
    # vertex (side k, i along, j up); the last column of side k is the first of side k+1 (shared)
    xy = (corner[:-1, None, :] * (1 - s)[None, :, None] + corner[1:, None, :] * s[None, :, None])  # (sides, gu+1, 2)
    xy = xy[:, :-1]                                                                  # drop duplicate column
    ring = xy.reshape(-1, 2)                                                         # (sides*gu, 2) around
    nr = len(ring)
    drum = np.concatenate([np.column_stack([ring, np.full(nr, z)]) for z in t * height])  # row j: j*nr + i
    i = np.arange(nr)
    i2 = (i + 1) % nr
    j = np.arange(gv)
    a = (j[:, None] * nr + i[None, :]).ravel()
    b = (j[:, None] * nr + i2[None, :]).ravel()
    c = b + nr
    d = a + nr
    faces = [np.column_stack([a, b, c]), np.column_stack([a, c, d])]
    # floor: a fan under the drum, facing down
    faces.append(np.column_stack([i2, i, np.full(nr, len(drum))]))
    drum = np.concatenate([drum, [[0.0, 0.0, 0.0]]])
    # dome: its own piece on the drum (not welded, as LOD2 exports often are): DOME_SEGMENTS
    # meridians 1.5 degrees apart (each quad column is its own facade), rings up to the apex
    seg = DOME_SEGMENTS
    rings = max(2, (triangles - sum(len(f) for f in faces)) // (2 * seg))
    phi = (np.arange(rings) / rings) * (math.pi / 2)          # elevation of rings 0 .. rings-1
    th = 2 * math.pi * np.arange(seg) / seg
    dome = np.column_stack([(radius * np.cos(phi)[:, None] * np.cos(th)[None, :]).ravel(),
                            (radius * np.cos(phi)[:, None] * np.sin(th)[None, :]).ravel(),
                            (height + radius * 0.6 * np.sin(phi)[:, None] * np.ones(seg)).ravel()])
    base = len(drum)
    k = np.arange(seg)
    k2 = (k + 1) % seg
    r = np.arange(rings - 1)
    a = (base + r[:, None] * seg + k[None, :]).ravel()
    b = (base + r[:, None] * seg + k2[None, :]).ravel()
    faces += [np.column_stack([a, b, b + seg]), np.column_stack([a, b + seg, a + seg])]
    apex_i = base + len(dome)
    last = base + (rings - 1) * seg
    faces.append(np.column_stack([last + k, last + k2, np.full(seg, apex_i)]))
    apex = np.array([[0.0, 0.0, height + radius * 0.6]])
    vertices = np.concatenate([drum, dome, apex]) + ORIGIN
    return vertices, np.concatenate(faces).astype(np.int64)


def _cpu(fn) -> float:
    """CPU seconds of this process spent in fn()."""
    t = time.process_time()
    fn()
    return time.process_time() - t


def write_info_scene(folder: Path, vertices, faces, texel_size: float) -> Path:
    """A scene folder (tests/scenefiles.write_scene: one small photo) whose buildings.obj is the
    given building, at ``texel_size``."""
    from scenefiles import write_scene

    write_scene(folder, 1, bake={"texel_size": texel_size})
    with open(folder / "buildings.obj", "w") as fh:
        fh.write("o rotunda\n")
        np.savetxt(fh, vertices, fmt="v %.17g %.17g %.17g")
        np.savetxt(fh, faces + 1, fmt="f %d %d %d")
    return folder


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--triangles", type=int, default=200_000)
    ap.add_argument("--sides", type=int, default=64)
    ap.add_argument("--texel-size", type=float, default=0.1)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--skip-info", action="store_true", help="time only the in-memory stages")
    args = ap.parse_args(argv)

    from fxtex.scene.facades import extract_facades, orient_faces
    from fxtex.stages.atlas import pack_charts

    vertices, faces = rotunda(args.triangles, args.sides)
    b = Building("rotunda", vertices, faces, "rotunda")
    print(f"building: {len(faces):,} triangles, {len(vertices):,} vertices, texel {args.texel_size:g} m")
    t_orient, _ = best(lambda: orient_faces(b), args.repeat)
    t_fac, facades = best(lambda: extract_facades([b], args.texel_size), args.repeat)
    kinds = {k: sum(f.kind == k for f in facades) for k in ("wall", "roof", "floor")}
    print(f"facades: {len(facades):,} (walls {kinds['wall']:,}, roofs {kinds['roof']:,}, floors {kinds['floor']:,})")
    sizes = np.array([f.size for f in facades if f.kind != "floor"], np.int64).reshape(-1, 2)
    t_layout, layout = best(lambda: pack_charts(sizes), args.repeat)
    rows = [("orient_faces", t_orient), ("extract_facades", t_fac), ("pack_charts (layout)", t_layout)]
    try:
        from fxtex.estimate import estimate_bake
        from fxtex.settings import BakeSettings
        t_est, est = best(lambda: estimate_bake(facades, BakeSettings(texel_size=args.texel_size)), args.repeat)
        rows.append(("estimate_bake", t_est))
        print(f"estimate: {est.line()}")
    except ImportError:
        pass
    print(f"atlas: {len(layout.page_sizes)} pages")
    # the bake's "layout" stage (pipeline.bake): packing, outward faces, per-facade texel masks,
    # corners and texel centres, as pipeline.bake computes them
    from fxtex.pipeline import texel_mask
    from fxtex.stages.visibility import facade_corners

    baked = [f for f in facades if f.kind != "floor"]

    def layout_stage():
        pack_charts(sizes)
        oriented = orient_faces(b)
        masks = [texel_mask(f, b.vertices, oriented) for f in baked]
        corners = np.stack([facade_corners(f) for f in baked])
        centres = [f.texel_centres(ORIGIN).reshape(-1, 3) for f in baked]
        return masks, corners, centres
    def layout_stage_vectorised():
        from fxtex.scene.facades import texel_masks

        pack_charts(sizes)
        oriented = orient_faces(b)
        masks = texel_masks(baked, [b.vertices], [oriented])
        corners = np.stack([facade_corners(f) for f in baked])
        centres = [f.texel_centres(ORIGIN).reshape(-1, 3) for f in baked]
        return masks, corners, centres
    t_stage, _ = best(layout_stage, args.repeat)
    rows.append(("bake layout stage (pipeline.texel_mask per facade)", t_stage))
    t_stage2, _ = best(layout_stage_vectorised, args.repeat)
    rows.append(("bake layout stage (facades.texel_masks)", t_stage2))
    if not args.skip_info:
        with tempfile.TemporaryDirectory() as tmp:
            folder = write_info_scene(Path(tmp) / "scene", vertices, faces, args.texel_size)
            from fxtex.cli.main import main as fxtex_main

            def info():
                with contextlib.redirect_stdout(io.StringIO()) as buf:
                    rc = fxtex_main(["info", str(folder)])
                assert rc == 0, buf.getvalue()
                return buf.getvalue()
            from fxtex.scene.load import load_scene
            t_load, _ = best(lambda: load_scene(folder), args.repeat)
            rows.append(("load_scene (OBJ read)", t_load))
            t_info, text = best(info, args.repeat)
            rows.append(("fxtex info (in-process)", t_info))
            # the process's own CPU time: on a shared machine, nearer an idle run's wall time
            cpu = min(_cpu(info) for _ in range(args.repeat))
            rows.append(("fxtex info (in-process), CPU time of the process", cpu))
    print(f"{'stage':<52} {'best of ' + str(args.repeat) + ' (s)':>16}")
    for name, t in rows:
        print(f"{name:<52} {t:16.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
