"""The real city models of shared/data/citymodels through fxtex (issue 13, done-when): each one
photographed by the synthetic photographer (fxtex.synth.citymodel_files.photograph_city_model:
procedural textures, cameras per cluster of buildings), baked with ``fxtex bake``, and its
OUT/model.city.json checked: valid against the CityJSON 2.0 schemas (tests/test_cityjson.py's
schema_errors), every CityObject id, attribute and semantic surface kept, vertices and transform
as read, textured; Rotterdam's own theme still there. Prints one line of figures per model.

    .venv/bin/python benchmarks/citymodels.py [WORKDIR] [--only zurich|rotterdam|denhaag]
    .venv/bin/python benchmarks/citymodels.py --read-copies N   # reader speed only: Zurich N times over

--read-copies N writes a CityJSON of N shifted copies of the Zurich sample (N x 2039 polygons) and
prints the time of fxtex's reader (read_model: parse, transform, triangulation, non-planarity,
Buildings) and of extract_facades at 0.1 m, best of 3.
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

DATA = ROOT.parent / "shared" / "data" / "citymodels"
MODELS = {"denhaag": "denhaag_solids.city.json", "rotterdam": "rotterdam_textured.city.json",
          "zurich": "zurich_lod2.city.json"}


def check(src: dict, out: dict) -> list[str]:
    """What the written model lost or changed of the input (empty: nothing)."""
    problems = []
    if out["vertices"] != src["vertices"] or out["transform"] != src["transform"]:
        problems.append("vertices or transform changed")
    if list(out["CityObjects"]) != list(src["CityObjects"]):
        problems.append("CityObject ids differ")
    for oid, o in src["CityObjects"].items():
        w = out["CityObjects"].get(oid, {})
        if w.get("attributes") != o.get("attributes"):
            problems.append(f"{oid}: attributes differ")
        for g, h in zip(o.get("geometry", []), w.get("geometry", [])):
            if g["boundaries"] != h["boundaries"] or g.get("semantics") != h.get("semantics"):
                problems.append(f"{oid}: geometry or semantics differ")
            for theme, t in (g.get("texture") or {}).items():
                if h.get("texture", {}).get(theme) != t:
                    problems.append(f"{oid}: theme {theme} changed")
    return problems


def read_speed(copies: int, work: Path) -> None:
    """Reader and facade timings on ``copies`` shifted copies of the Zurich sample."""
    from common import best

    from fxtex.scene.facades import extract_facades
    from fxtex.scene.formats.mesh import read_model

    src = json.loads((DATA / MODELS["zurich"]).read_text())
    n = len(src["vertices"])
    objs, verts = {}, []
    for k in range(copies):
        shift = [k * 20000, 0, 0]          # 20 km apart in integer units of 1 mm
        verts += [[x + shift[0], y, z] for x, y, z in src["vertices"]]
        for oid, o in src["CityObjects"].items():
            o = json.loads(json.dumps(o))
            for g in o.get("geometry", []):
                g["boundaries"] = json.loads(json.dumps(g["boundaries"]), parse_int=lambda t, k=k: int(t) + k * n)
            o["children"] = [f"{c}_{k}" for c in o.get("children", [])]
            o["parents"] = [f"{c}_{k}" for c in o.get("parents", [])]
            objs[f"{oid}_{k}"] = {kk: v for kk, v in o.items() if v != []}
    doc = dict(src, CityObjects=objs, vertices=verts)
    path = work / f"zurich_x{copies}.city.json"
    work.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc))
    t_read, (buildings, model) = best(lambda: read_model(path), 3)
    t_fac, _ = best(lambda: extract_facades(buildings, 0.1), 3)
    s = model.summary()
    print(f"read_model: {path.stat().st_size / 1e6:.1f} MB, {s['polygons']} polygons, {len(buildings)} buildings, "
          f"{sum(len(b.faces) for b in buildings)} triangles: {t_read:.2f} s; extract_facades: {t_fac:.2f} s")


def main() -> int:
    from test_cityjson import schema_errors

    from fxtex.cli import main as fxtex
    from fxtex.synth.citymodel_files import photograph_city_model

    ap = argparse.ArgumentParser()
    ap.add_argument("work", nargs="?", default=None)
    ap.add_argument("--only", choices=sorted(MODELS), default=None)
    ap.add_argument("--read-copies", type=int, default=0, metavar="N")
    args = ap.parse_args()
    work = Path(args.work or tempfile.mkdtemp(prefix="fxtex-citymodels-"))
    if args.read_copies:
        read_speed(args.read_copies, work)
        return 0
    bad = 0
    for key, name in MODELS.items():
        if args.only and key != args.only:
            continue
        t0 = time.perf_counter()
        info = photograph_city_model(DATA / name, work / key)
        t1 = time.perf_counter()
        rc = fxtex(["bake", str(work / key), "-o", str(work / f"{key}-out"), "--overwrite"])
        t2 = time.perf_counter()
        out = json.loads((work / f"{key}-out" / "model.city.json").read_text())
        src = json.loads((DATA / name).read_text())
        errors = schema_errors(out)
        problems = check(src, out)
        report = json.loads((work / f"{key}-out" / "report.json").read_text())
        themes = sorted({t for o in out["CityObjects"].values() for g in o.get("geometry", []) for t in g.get("texture", {})})
        ok = rc in (0, 3) and not errors and not problems
        bad += not ok
        print(f"{key}: {info['photos']} photos of {info['clusters']} clusters ({t1 - t0:.1f} s), bake exit {rc} "
              f"({t2 - t1:.1f} s), coverage {report['totals']['coverage']:.1%} of {report['totals']['facades']} facades, "
              f"schema errors {len(errors)}, input changes {len(problems)}, themes {themes}: {'OK' if ok else 'FAILED'}")
        for line in (errors + problems)[:5]:
            print("   ", line)
    print(f"work folder: {work}")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
