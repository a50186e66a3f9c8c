"""Occluder benchmark (issue 4): leak rate behind unmodelled trees and cars without and with the
consensus pass, coverage, PSNR and what the pass costs, on synthetic scenes whose photos show
occluders that buildings.obj and the texture truth do not hold (SynthSpec.occluders).

    .venv/bin/python benchmarks/occluder_quality.py [--seeds 11,12,13] [--occluders 40] [--stations 5]
                                                    [--width 800] [--stride 1] [--cache DIR]

Texels behind an occluder (fxtex.synth.evaluate.occluder_leak): polygon texels whose ray to the plain
bake's master photo of the facade crosses an occluder triangle of truth.json and no building or
ground triangle (fxtex.synth's ray-cast oracle Truth.visible, with and without the occluders).
Two subsets: 'seen by 3+' (three or more photos see the wall texel itself, occluders included:
where a consensus can work, the issue's criterion) and 'model 3+' (three or more photos see it
when the occluders are ignored: what the bake knows; behind a tree that stands close to the wall
most of these photos see the same tree, and the median cannot tell). Leak: covered texels whose
luminance is more than fxtex.synth.evaluate.LEAK_LUMINANCE (0.25) from the low-passed truth's. Both bakes
run with the scene's other settings (balance, blend, trim as in BakeSettings). Scenes are
generated once into the cache folder (default: $TMPDIR/fxtex-bench) and reused."""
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
from fxtex.pipeline import bake  # noqa: E402
from fxtex.scene.load import load_scene  # noqa: E402
from fxtex.stages.resample import STATUS_REJECTED, STATUS_USABLE  # noqa: E402
from fxtex.synth import SynthSpec, load_truth  # noqa: E402
from fxtex.synth.evaluate import (
    evaluate_bake,  # noqa: E402
    occluder_leak,  # noqa: E402
)


def spec_for(seed: int, occluders: int, stations: int, width: int) -> SynthSpec:
    return SynthSpec(n_buildings=6, width=width, height=width * 3 // 4, photos_per_direction=stations,
                     occluders=occluders, seed=seed)


def scene_for(spec: SynthSpec, cache: Path) -> Path:
    return cached_scene(cache / f"occluders-o{spec.occluders}-p{spec.photos_per_direction}-w{spec.width}-s{spec.seed}",
                        spec)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="11,12,13")
    ap.add_argument("--occluders", type=int, default=40)
    ap.add_argument("--stations", type=int, default=5, help="photos per direction")
    ap.add_argument("--width", type=int, default=800, help="photo width, pixels (height 3/4 of it)")
    ap.add_argument("--stride", type=int, default=1, help="sample every stride-th polygon texel")
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "fxtex-bench"))
    args = ap.parse_args()
    gl = GLContext.shared()
    print(f"renderer: {gl.renderer}; {os.cpu_count()} CPUs")
    head = ["seed", "photos", "behind", "seen by 3+", "leak plain", "leak consensus", "cut",
            "model 3+", "leak plain", "leak consensus", "cut", "of model 3+: seen by none",
            "their share of its plain leaks", "coverage plain", "coverage consensus",
            "PSNR plain", "PSNR consensus", "rejected samples", "consensus (s)", "total plain (s)",
            "total consensus (s)", "x plain"]
    rows = []
    for seed in (int(s) for s in args.seeds.split(",")):
        root = scene_for(spec_for(seed, args.occluders, args.stations, args.width), Path(args.cache))
        scene = load_scene(root)
        truth = load_truth(root)
        base = replace(scene.settings, consensus=False)
        bake(scene, base, gl=gl, photo_ids=[scene.photos[0].id])  # warm-up: shader compiles
        plain = bake(scene, base, gl=gl)
        voted = bake(scene, replace(base, consensus=True), gl=gl, keep_samples=True)
        leak = occluder_leak(plain, [plain, voted], truth, stride=args.stride)
        e0 = evaluate_bake(plain, truth, seed=1)
        e1 = evaluate_bake(voted, truth, seed=1)
        usable = rejected = 0
        for group in voted.samples.values():
            for s in group:
                a = s.rgba[..., 3]
                usable += int((a == STATUS_USABLE).sum())
                rejected += int((a == STATUS_REJECTED).sum())
        s, m, u = leak.seen, leak.seen_model, leak.model_unseen
        rows.append([seed, len(scene.photos), leak.behind,
                     s.texels, f"{100 * s.rate(0):.1f}%", f"{100 * s.rate(1):.1f}%", f"{100 * s.reduction():.0f}%",
                     m.texels, f"{100 * m.rate(0):.1f}%", f"{100 * m.rate(1):.1f}%", f"{100 * m.reduction():.0f}%",
                     f"{100 * u.texels / max(m.texels, 1):.0f}%", f"{100 * u.leaks[0] / max(m.leaks[0], 1):.0f}%",
                     f"{100 * e0.coverage:.2f}%", f"{100 * e1.coverage:.2f}%", f"{e0.psnr_db:.2f}", f"{e1.psnr_db:.2f}",
                     f"{100 * rejected / max(usable + rejected, 1):.2f}%", f"{voted.timings['consensus']:.2f}",
                     f"{plain.timings['total']:.2f}", f"{voted.timings['total']:.2f}",
                     f"{voted.timings['total'] / plain.timings['total']:.2f}"])
        print(f"# seed {seed}: {leak}", file=sys.stderr)
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        print("| " + " | ".join(map(str, r)) + " |")
    print("behind: sampled texels behind an occluder from the plain bake's master photo; seen by 3+: of them,"
          " those 3+ photos see (occluders included; the issue's criterion); model 3+: those 3+ photos see with"
          " the occluders ignored; 'seen by none': of those, the texels no photo sees (every ray to the wall crosses"
          " an occluder), and their share of the model 3+ leaks in the plain bake: no choice among the photos can"
          " remove those, so the cut on model 3+ is bounded by 1 minus that share. Coverage and PSNR: fxtex.synth.evaluate (all facades). Rejected samples: share of"
          " the usable sample texels (before the pass) that it rejected.")


if __name__ == "__main__":
    main()
