"""The real city models of shared/data/citymodels through fxtex (issue 13, done-when): each one
photographed by the synthetic photographer (fxtex.synth.citymodel_files.photograph_city_model:
procedural textures, cameras per cluster of buildings), baked with ``fxtex bake``, and its
OUT/model.city.json checked: valid against the CityJSON 2.0 schemas (tests/test_cityjson.py's
schema_errors), every CityObject id, attribute and semantic surface kept, vertices and transform
as read, textured; Rotterdam's own theme still there. Prints one line of figures per model.

    .venv/bin/python benchmarks/citymodels.py [WORKDIR] [--only zurich|rotterdam|denhaag]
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


def main() -> int:
    from fxtex.cli import main as fxtex
    from fxtex.synth.citymodel_files import photograph_city_model
    from test_cityjson import schema_errors

    ap = argparse.ArgumentParser()
    ap.add_argument("work", nargs="?", default=None)
    ap.add_argument("--only", choices=sorted(MODELS), default=None)
    args = ap.parse_args()
    work = Path(args.work or tempfile.mkdtemp(prefix="fxtex-citymodels-"))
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
