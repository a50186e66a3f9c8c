"""Hole policies against the truth (issue 15): hide 30 % of well-seen synthetic facades, fill the
hidden texels by each policy, compare them with the true texture.

    .venv/bin/python benchmarks/holes.py [--seeds 3,4] [--buildings 9] [--width 1000] [--hide 0.3]
                                         [--min-coverage 0.9] [--cache DIR] [-v]

Per scene (fxtex.synth, generated once into the cache folder, default $TMPDIR/fxtex-bench): a bake
with the default settings; every wall and roof with coverage >= --min-coverage and >= 2000 polygon
texels gets one seeded rectangle of its seen texels hidden (a sqrt(hide) share of its polygon's
width and height: ~30 % of its seen texels, one contiguous hole as a neighbour or a tree makes).
fill (the atlas's pull-push), colour (mean seen colour) and complete (fxtex.stages.holes) then
fill the hidden texels from the rest; error = RMS difference (sRGB levels, 0-255) from the true
texture (fxtex.synth Truth.sample at the texel centres). Prints per facade (-v) and the share of
facades where complete beats both (the issue's target: >= 80 %), the median errors and the
seconds complete takes."""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from common import cached_scene

from fxtex.gl import GLContext
from fxtex.pipeline import bake
from fxtex.scene.load import load_scene
from fxtex.stages.atlas import fill_chart
from fxtex.stages.holes import apply_policy
from fxtex.synth import SynthSpec, load_truth

MIN_TEXELS = 2000


def hide_rectangle(seen: np.ndarray, mask: np.ndarray, share: float, rng: np.random.Generator) -> np.ndarray:
    """(h, w) bool: seen texels inside a random rectangle sqrt(share) of the polygon's box a side."""
    rows, cols = np.nonzero(mask)
    r0, r1, c0, c1 = rows.min(), rows.max() + 1, cols.min(), cols.max() + 1
    hh, ww = max(1, round((r1 - r0) * share ** 0.5)), max(1, round((c1 - c0) * share ** 0.5))
    y = int(rng.integers(r0, r1 - hh + 1))
    x = int(rng.integers(c0, c1 - ww + 1))
    hide = np.zeros(mask.shape, bool)
    hide[y:y + hh, x:x + ww] = True
    return hide & seen


def rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((a.astype(np.float64) - b) ** 2)))


def run_scene(root: Path, share: float, min_coverage: float, seed: int, verbose: bool, gl) -> list[dict]:
    scene = load_scene(root)
    truth = load_truth(root)
    result = bake(scene, gl=gl)
    rng = np.random.default_rng(seed)
    rows = []
    for f in result.facades:
        tex = result.textures.get(f.id)
        if tex is None or tex.mask.sum() < MIN_TEXELS or tex.coverage < min_coverage:
            continue
        seen = tex.rgba[..., 3] > 0
        hide = hide_rectangle(seen, tex.mask, share, rng)
        if hide.sum() < 100:
            continue
        pts = f.texel_centres()[hide]
        want = truth.sample(pts, f.normal)
        ok = np.isfinite(want).all(axis=1)
        if ok.sum() < 50:
            continue
        damaged = tex.rgba.copy()
        damaged[hide] = 0
        err = {}
        secs = 0.0
        for policy in ("fill", "colour", "complete"):
            t = time.perf_counter()
            filled = apply_policy(damaged, tex.mask, policy)
            rgb = fill_chart(filled.rgba) if policy == "fill" else filled.rgba[..., :3]
            if policy == "complete":
                secs = time.perf_counter() - t
            err[policy] = rms(rgb[hide][ok], want[ok])
        row = dict(scene=root.name, facade=f.id, kind=f.kind, texels=int(tex.mask.sum()),
                   hidden=int(hide.sum()), seconds=secs, **err)
        rows.append(row)
        if verbose:
            print(f"{root.name} facade {f.id:4d} {f.kind:5s} {row['texels']:7d} texels, {row['hidden']:6d} hidden: "
                  f"fill {err['fill']:6.1f}  colour {err['colour']:6.1f}  complete {err['complete']:6.1f}  "
                  f"({secs * 1e3:.0f} ms)")
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", default="3,4")
    ap.add_argument("--buildings", type=int, default=9)
    ap.add_argument("--width", type=int, default=1000)
    ap.add_argument("--hide", type=float, default=0.3)
    ap.add_argument("--min-coverage", type=float, default=0.9)
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "fxtex-bench"))
    ap.add_argument("-v", "--verbose", action="store_true")
    a = ap.parse_args()
    gl = GLContext.shared()
    rows = []
    for seed in (int(s) for s in a.seeds.split(",")):
        spec = SynthSpec(n_buildings=a.buildings, width=a.width, height=a.width * 3 // 4, photos_per_direction=3,
                         supersample=1, seed=seed)
        root = cached_scene(Path(a.cache) / f"holes-b{a.buildings}-w{a.width}-s{seed}", spec)
        rows += run_scene(root, a.hide, a.min_coverage, seed, a.verbose, gl)
    if not rows:
        print("no facade qualified")
        return
    e = {p: np.array([r[p] for r in rows]) for p in ("fill", "colour", "complete")}
    wins = (e["complete"] < e["fill"]) & (e["complete"] < e["colour"])
    walls = np.array([r["kind"] == "wall" for r in rows])
    print(f"facades: {len(rows)} ({walls.sum()} walls), hidden {a.hide:.0%} of their seen texels as one rectangle")
    print(f"RMS error vs truth (sRGB levels), median: fill {np.median(e['fill']):.1f}, "
          f"colour {np.median(e['colour']):.1f}, complete {np.median(e['complete']):.1f}")
    print(f"complete below fill and colour: {wins.sum()}/{len(rows)} facades ({wins.mean():.0%}); "
          f"walls {wins[walls].sum()}/{walls.sum()}, roofs {wins[~walls].sum()}/{(~walls).sum()}")
    for kind, sel in (("walls", walls), ("roofs", ~walls)):
        if sel.any():
            print(f"{kind}: median fill {np.median(e['fill'][sel]):.1f}, colour {np.median(e['colour'][sel]):.1f}, "
                  f"complete {np.median(e['complete'][sel]):.1f}; complete = fill (a tie, not a win) on "
                  f"{(e['complete'][sel] == e['fill'][sel]).sum()}, worse than fill on "
                  f"{(e['complete'][sel] > e['fill'][sel]).sum()} of {sel.sum()}")
    print(f"complete below fill: {(e['complete'] < e['fill']).mean():.0%}, below colour: "
          f"{(e['complete'] < e['colour']).mean():.0%}; fill below colour: {(e['fill'] < e['colour']).mean():.0%}")
    secs = np.array([r["seconds"] for r in rows])
    tex = np.array([r["texels"] for r in rows])
    print(f"complete: {secs.sum():.2f} s for {tex.sum()} polygon texels ({tex.sum() / max(secs.sum(), 1e-9) / 1e6:.2f} M texels/s)")


if __name__ == "__main__":
    main()
