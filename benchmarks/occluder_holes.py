"""Unseen-through-occluder marking (issue 15 point 3): leak where one or two photos (or none) see a
wall behind a tree, and coverage, without and with ``consensus_occluder_holes``, on synthetic
cities with many trees and cars (SynthSpec.occluders; two in three are trees).

    .venv/bin/python benchmarks/occluder_holes.py [--seeds 11,12] [--occluders 60] [--stations 5]
                                                  [--width 800] [--stride 2] [--cache DIR]

Sets (fxtex.synth.evaluate.few_view_leak): texels behind an occluder from the reference bake's
master photo that one or more photos would see without the occluders and that 1-2 photos ("seen
by 1-2", the issue's measure) or no photo ("seen by none") see with them. Leak: share of the
delivered (covered) texels of the set whose luminance is more than LEAK_LUMINANCE (0.25) from
the low-passed truth's: they show the tree. Coverage and PSNR: fxtex.synth.evaluate.evaluate_bake
(all facades; "seeable" already leaves out what every photo sees through an occluder). Both
bakes from the same resampled + trimmed samples (``bake(resampled=...)``: bit for bit a full
bake), every pass on; the only difference is the setting. Scenes are generated once into the
cache folder (default: $TMPDIR/fxtex-bench) and reused."""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from common import cached_scene  # noqa: E402

from fxtex.gl import GLContext  # noqa: E402
from fxtex.pipeline import Resampled, bake  # noqa: E402
from fxtex.scene.load import load_scene  # noqa: E402
from fxtex.synth import SynthSpec, load_truth  # noqa: E402
from fxtex.synth.evaluate import evaluate_bake, few_view_leak  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="11,12")
    ap.add_argument("--occluders", type=int, default=60)
    ap.add_argument("--stations", type=int, default=5, help="photos per direction")
    ap.add_argument("--width", type=int, default=800, help="photo width, pixels (height 3/4 of it)")
    ap.add_argument("--stride", type=int, default=2, help="sample every stride-th polygon texel")
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "fxtex-bench"))
    args = ap.parse_args()
    gl = GLContext.shared()
    print(f"renderer: {gl.renderer}; {os.cpu_count()} CPUs")
    head = ["seed", "photos", "seen by 1-2", "leak before", "leak after", "cut", "seen by none",
            "delivered before", "delivered after", "leak before", "leak after", "coverage before",
            "coverage after", "PSNR before", "PSNR after", "consensus before (s)", "consensus after (s)"]
    rows = []
    for seed in (int(s) for s in args.seeds.split(",")):
        spec = SynthSpec(n_buildings=6, width=args.width, height=args.width * 3 // 4,
                         photos_per_direction=args.stations, occluders=args.occluders, seed=seed)
        root = cached_scene(Path(args.cache) / f"occluders-o{spec.occluders}-p{spec.photos_per_direction}"
                                               f"-w{spec.width}-s{spec.seed}", spec)
        scene = load_scene(root)
        truth = load_truth(root)
        s = scene.settings
        kept = bake(scene, replace(s, balance=False, consensus=False, blend=False), gl=gl, keep_samples=True)
        res = Resampled(kept.samples, kept.photos, kept.skipped_photos, kept.timings)
        before = bake(scene, replace(s, consensus_occluder_holes=False), gl=gl, resampled=res)
        after = bake(scene, replace(s, consensus_occluder_holes=True), gl=gl, resampled=res)
        sets = few_view_leak(before, [before, after], truth, stride=args.stride)
        e0, e1 = evaluate_bake(before, truth, seed=1), evaluate_bake(after, truth, seed=1)
        few, none = sets["seen by 1-2"], sets["seen by none"]
        rows.append([seed, len(scene.photos), few.texels, f"{100 * few.rate(0):.1f}%", f"{100 * few.rate(1):.1f}%",
                     f"{100 * few.reduction():.0f}%", none.texels, none.covered[0], none.covered[1],
                     f"{100 * none.rate(0):.1f}%", f"{100 * none.rate(1):.1f}%",
                     f"{100 * e0.coverage:.2f}%", f"{100 * e1.coverage:.2f}%", f"{e0.psnr_db:.2f}", f"{e1.psnr_db:.2f}",
                     f"{before.timings['consensus']:.2f}", f"{after.timings['consensus']:.2f}"])
        print(f"# seed {seed}: {sets}", file=sys.stderr)
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        print("| " + " | ".join(map(str, r)) + " |")
    print("seen by 1-2 / none: sampled texels behind an occluder (from the reference bake's master photo) that 1-2 /"
          " no photos see with the occluders (1+ without); leak: share of the delivered texels of the set that show"
          " another surface (the tree); delivered: covered texels of the 'seen by none' set (a hole is the honest"
          " answer there). Coverage, PSNR: fxtex.synth.evaluate over all facades.")


if __name__ == "__main__":
    main()
