"""Per-pass cost on the bench scenes, isolated: the resampled stack of every facade (each photo's
samples, as bake() hands them to the passes) is computed once per scene, then every issue-4 pass
runs on it alone, best of --repeat runs. Use it to measure a pass before and after a change;
benchmarks/bake.py gives the whole bake with and without the passes.

    .venv/bin/python benchmarks/passes.py [--sizes M,XL] [--repeat 3] [--cache DIR]"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from common import best  # noqa: E402  (benchmarks/common.py)
from bake import scene_for  # noqa: E402  (benchmarks/bake.py: the same cached scenes)

from fxtex.gl import GLContext  # noqa: E402
from fxtex.pipeline import bake  # noqa: E402
from fxtex.scene.load import load_scene  # noqa: E402
from fxtex.stages.balance import balance_samples, overlap_statistics, solve_gains  # noqa: E402
from fxtex.stages.blend import blend_facades  # noqa: E402
from fxtex.stages.consensus import consensus_samples  # noqa: E402
from fxtex.stages.mosaic import mosaic_facade  # noqa: E402
from fxtex.stages.trim import trim_samples  # noqa: E402


def resampled_stack(scene, gl):
    """({facade: [FacadeSample]}, [mask]) with local facade ids 0..n-1, and the plain bake's seconds."""
    plain = replace(scene.settings, trim=False, balance=False, consensus=False, blend=False)
    result = bake(scene, plain, gl=gl, keep_samples=True)
    ids = result.atlas_facades
    samples = {k: result.samples[fid] for k, fid in enumerate(ids)}
    masks = [result.textures[fid].mask for fid in ids]
    return samples, masks, result.timings["total"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="M,XL")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "fxtex-bench"))
    args = ap.parse_args()
    gl = GLContext.shared()
    print(f"renderer: {gl.renderer}; {os.cpu_count()} CPUs")
    head = ["scene", "samples", "plain bake (s)", "trim (s)", "balance: statistics (s)", "balance: solve (s)",
            "balance: all (s)", "consensus (s)", "blend (s)", "mosaic without blend (s)", "passes / plain bake"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for name in args.sizes.split(","):
        scene = load_scene(scene_for(name, Path(args.cache)))
        s = scene.settings
        bake(scene, gl=gl, photo_ids=[p.id for p in scene.photos[:3]])  # warm-up: shader compiles
        samples, masks, plain = resampled_stack(scene, gl)
        n = len(scene.photos)
        t_trim, trimmed = best(lambda: trim_samples(gl, samples, masks, s), args.repeat)
        t_stats, stats = best(lambda: overlap_statistics(trimmed, masks), args.repeat)
        t_solve, _ = best(lambda: solve_gains(stats, n), args.repeat)
        t_bal, balanced = best(lambda: balance_samples(gl, trimmed, masks, s, n_photos=n), args.repeat)
        t_cons, agreed = best(lambda: consensus_samples(gl, balanced, masks, s), args.repeat)
        t_blend, _ = best(lambda: blend_facades(gl, agreed, masks, s), args.repeat)  # as bake() calls it
        t_mosaic, _ = best(lambda: [mosaic_facade(agreed[k], masks[k], s.texel_size) for k in agreed], args.repeat)
        extra = t_trim + t_bal + t_cons + t_blend - t_mosaic
        cells = [name, sum(map(len, samples.values())), f"{plain:.2f}", f"{t_trim:.3f}", f"{t_stats:.3f}",
                 f"{t_solve:.3f}", f"{t_bal:.3f}", f"{t_cons:.3f}", f"{t_blend:.3f}", f"{t_mosaic:.3f}",
                 f"{(plain + extra) / plain:.2f}"]
        print("| " + " | ".join(map(str, cells)) + " |")
    print("passes / plain bake = (plain + trim + balance + consensus + blend - plain mosaic) / plain: the"
          " estimate of benchmarks/bake.py's 'with / plain' from the isolated passes.")


if __name__ == "__main__":
    main()
