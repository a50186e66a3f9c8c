"""Seam quality benchmark (issue 4): colour step across seams and PSNR against the true texture, for
direct fill, blend only, balance only and balance + blend, on a synthetic scene whose photos differ
by per-photo, per-channel gains (SynthSpec.gain_jitter, default 0.15 = +-15 %); and what the passes
cost.

    .venv/bin/python benchmarks/seam_quality.py [--jitter 0.15] [--seed 11] [--size small] [--cache DIR]

Seam step: mean |dL_bake - dL_truth| over 4-neighbour texel pairs whose source photos differ
(luminance, 8-bit levels; fxtex.stages.blend.seam_step), each variant at its own seams; and, so that all
variants are compared on the same pairs, at the seams of the direct fill. PSNR: fxtex.synth.evaluate.
Scenes are generated once into the cache folder (default: $TMPDIR/fxtex-bench) and reused."""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402
from common import cached_scene  # noqa: E402

from fxtex.gl import GLContext  # noqa: E402
from fxtex.pipeline import bake  # noqa: E402
from fxtex.scene.load import load_scene  # noqa: E402
from fxtex.stages.blend import seam_step  # noqa: E402
from fxtex.synth import SynthSpec, load_truth  # noqa: E402
from fxtex.synth.evaluate import evaluate_bake  # noqa: E402

VARIANTS = {"direct fill": (False, False), "blend only": (False, True),
            "balance only": (True, False), "balance + blend": (True, True)}


def scene_for(size: str, jitter: float, seed: int, cache: Path) -> Path:
    return cached_scene(cache / f"seams-{size}-j{jitter:g}-s{seed}", SynthSpec.preset(size, gain_jitter=jitter, seed=seed))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jitter", type=float, default=0.15)
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--size", default="small", help="SynthSpec preset: small, medium, large")
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "fxtex-bench"))
    args = ap.parse_args()
    root = scene_for(args.size, args.jitter, args.seed, Path(args.cache))
    gl = GLContext.shared()
    scene = load_scene(root)
    truth = load_truth(root / "truth")
    print(f"renderer: {gl.renderer}; {os.cpu_count()} CPUs; scene {root.name}: {len(scene.buildings)} buildings, "
          f"{len(scene.photos)} photos; blend band {scene.settings.blend_band_texels} texels")
    bake(scene, gl=gl, photo_ids=[scene.photos[0].id])  # warm-up: shader compiles
    results = {}
    for name, (balance, blend) in VARIANTS.items():
        settings = replace(scene.settings, balance=balance, blend=blend, trim=False, consensus=False)
        best = None
        for _ in range(2):  # best of two for the times
            r = bake(scene, settings, gl=gl)
            if best is None or r.timings["total"] < best.timings["total"]:
                best = r
        results[name] = best
    plain = results["direct fill"]
    head = ["variant", "seam pairs", "seam step", "cut", "at direct-fill seams", "cut", "|dL| bake", "|dL| truth",
            "PSNR (dB)", "coverage", "balance (s)", "mosaic (s)", "total (s)", "x direct"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    base = base_fixed = None
    for name, r in results.items():
        s = seam_step(r, truth)
        fixed = seam_step(_with_sources_of(r, plain), truth)
        ev = evaluate_bake(r, truth, seed=1)
        base = base or s.step
        base_fixed = base_fixed or fixed.step
        tm = r.timings
        cells = [name, s.pairs, f"{s.step:.2f}", f"{100 * (1 - s.step / base):.0f}%", f"{fixed.step:.2f}",
                 f"{100 * (1 - fixed.step / base_fixed):.0f}%", f"{s.bake_step:.2f}", f"{s.truth_step:.2f}",
                 f"{ev.psnr_db:.2f}", f"{100 * ev.coverage:.2f}%", f"{tm.get('balance', 0.0):.3f}",
                 f"{tm['mosaic']:.3f}", f"{tm['total']:.2f}", f"{tm['total'] / plain.timings['total']:.2f}"]
        print("| " + " | ".join(map(str, cells)) + " |")
    print("seam step: mean |dL_bake - dL_truth| (luminance levels of 255) over neighbour pairs whose source photo"
          " differs; 'at direct-fill seams': the same on the direct fill's seam pairs; times: best of two bakes.")
    print()
    pass_times(gl, scene)


def pass_times(gl, scene, repeats: int = 3) -> None:
    """The passes alone on the samples of one bake, best of ``repeats``."""
    from fxtex.stages.balance import apply_gains, overlap_statistics, solve_gains
    from fxtex.stages.blend import blend_facade, blend_facades
    from fxtex.stages.mosaic import mosaic_facade

    r = bake(scene, replace(scene.settings, balance=False, blend=False), gl=gl, keep_samples=True)
    samples = r.samples
    masks = {fid: t.mask for fid, t in r.textures.items()}
    settings = scene.settings
    stats = overlap_statistics(samples, masks)
    gains = solve_gains(stats, len(scene.photos))
    texels = sum(s.rgba[..., 0].size for g in samples.values() for s in g)
    runs = {
        "balance: overlap_statistics": lambda: overlap_statistics(samples, masks),
        "balance: solve_gains": lambda: solve_gains(stats, len(scene.photos)),
        "balance: apply_gains (GPU)": lambda: apply_gains(gl, samples, gains),
        "mosaic_facade, every facade (direct fill)": lambda: [mosaic_facade(samples[f], masks[f], settings.texel_size)
                                                             for f in samples],
        "blend_facade, one call per facade": lambda: [blend_facade(gl, samples[f], masks[f], settings)
                                                                 for f in samples],
        "blend_facades, all facades batched (as bake() calls it)": lambda: blend_facades(gl, samples, masks, settings),
    }
    print(f"passes alone: {len(samples)} facades, {sum(map(len, samples.values()))} samples, {texels / 1e6:.2f} M"
          f" sample texels, {len(stats)} overlap statistics, bake total {r.timings['total']:.2f} s")
    print("| pass | seconds |")
    print("|---|---|")
    for name, fn in runs.items():
        best = float("inf")
        for _ in range(repeats):
            t = time.perf_counter()
            fn()
            best = min(best, time.perf_counter() - t)
        print(f"| {name} | {best:.3f} |")


def _with_sources_of(result, other):
    """``result`` with ``other``'s source maps: seam_step then measures at other's seams."""
    tex = {fid: replace(t, source=other.textures[fid].source) for fid, t in result.textures.items()}
    return replace(result, textures=tex)


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
