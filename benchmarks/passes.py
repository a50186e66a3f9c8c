"""Per-pass cost on the bench scenes, isolated: the resampled stack of every facade (each photo's
samples, as bake() hands them to the passes) is computed once per scene, then every issue-4 pass
runs on it alone, best of --repeat runs. Use it to measure a pass before and after a change;
benchmarks/bake.py gives the whole bake with and without the passes.

    .venv/bin/python benchmarks/passes.py [--sizes M,XL,realistic] [--repeat 3] [--cache DIR]

"realistic" is benchmarks/realistic.py's city (100 buildings, 40 photos of 2000 x 1500), baked at
its 0.10 m texels. A second table gives trim and the mosaic stage as bake() runs it (blend, the
hole policy holes.deliver, the quality layer output.quality.facades_quality), each with its wall
and CPU seconds (this process, every thread: llvmpipe's too) of the fastest run, and the load
average before and after (the machine is shared)."""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from common import best  # noqa: E402  (benchmarks/common.py)
from bake import scene_for  # noqa: E402  (benchmarks/bake.py: the same cached scenes)

from fxtex.gl import GLContext  # noqa: E402
try:
    from fxtex.output.quality import facades_quality  # noqa: E402
except ImportError:  # a tree from before issue 14.3 (before / after runs): one facade at a time
    from fxtex.output.quality import facade_quality  # noqa: E402

    def facades_quality(facades, textures, photos):
        return [facade_quality(f, t, photos) for f, t in zip(facades, textures)]
from fxtex.pipeline import bake  # noqa: E402
from fxtex.scene.load import load_scene  # noqa: E402
from fxtex.stages.balance import balance_samples, overlap_statistics, solve_gains  # noqa: E402
from fxtex.stages.blend import blend_facades  # noqa: E402
from fxtex.stages.consensus import consensus_samples  # noqa: E402
from fxtex.stages.holes import deliver  # noqa: E402
from fxtex.stages.mosaic import mosaic_facade  # noqa: E402
from fxtex.stages.trim import trim_samples  # noqa: E402


def resampled_stack(scene, gl, settings=None):
    """({facade: [FacadeSample]}, [mask]) with local facade ids 0..n-1, the plain bake's seconds,
    and the baked facades renumbered 0..n-1 (as bake() hands them to the mosaic stage)."""
    settings = settings or scene.settings
    plain = replace(settings, trim=False, balance=False, consensus=False, blend=False)
    result = bake(scene, plain, gl=gl, keep_samples=True)
    ids = result.atlas_facades
    samples = {k: result.samples[fid] for k, fid in enumerate(ids)}
    masks = [result.textures[fid].mask for fid in ids]
    by_id = {f.id: f for f in result.facades}
    local = [replace(by_id[fid], id=k) for k, fid in enumerate(ids)]
    return samples, masks, result.timings["total"], local


def scene_settings(name: str, cache: Path):
    """(scene, bake settings) of a bench scene: S..XL as benchmarks/bake.py, "realistic" as
    benchmarks/realistic.py (at its TEXEL_M)."""
    if name == "realistic":
        import realistic  # benchmarks/realistic.py
        scene = load_scene(realistic.scene_path(cache))
        return scene, replace(scene.settings, texel_size=realistic.TEXEL_M)
    scene = load_scene(scene_for(name, cache))
    return scene, scene.settings


def timed(fn, repeat: int):
    """(wall s, CPU s, result) of the fastest of ``repeat`` calls of fn(); CPU = this process's
    user + system time over every thread (the GPU passes run in llvmpipe's threads)."""
    runs, out = [], None
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        out = fn()
        runs.append((time.perf_counter() - t, time.process_time() - c))
    wall, cpu = min(runs)
    return wall, cpu, out


def mosaic_stage(gl, agreed, masks, local, scene, s):
    """bake()'s mosaic stage on the passes' output: blend, then holes.deliver and the quality layer."""
    textures = blend_facades(gl, agreed, masks, s)
    for f in local:
        textures[f.id] = deliver(textures[f.id], [x.rgba[..., 3] for x in agreed[f.id]], s.holes, s.hole_colour)
    for f, q in zip(local, facades_quality(local, [textures[f.id] for f in local], scene.photos)):
        textures[f.id].quality = q
    return textures


def load() -> str:
    return " / ".join(f"{x:.2f}" for x in os.getloadavg())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="M,XL")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "fxtex-bench"))
    args = ap.parse_args()
    gl = GLContext.shared()
    print(f"renderer: {gl.renderer}; {os.cpu_count()} CPUs; load average {load()} (1 / 5 / 15 min)")
    head = ["scene", "samples", "plain bake (s)", "trim (s)", "balance: statistics (s)", "balance: solve (s)",
            "balance: all (s)", "consensus (s)", "blend (s)", "mosaic without blend (s)", "passes / plain bake"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    stages, colour = [], []
    for name in args.sizes.split(","):
        scene, s = scene_settings(name, Path(args.cache))
        bake(scene, s, gl=gl, photo_ids=[p.id for p in scene.photos[:3]])  # warm-up: shader compiles
        samples, masks, plain, local = resampled_stack(scene, gl, s)
        n = len(scene.photos)
        t_trim, c_trim, trimmed = timed(lambda: trim_samples(gl, samples, masks, s), args.repeat)
        t_stats, stats = best(lambda: overlap_statistics(trimmed, masks), args.repeat)
        t_solve, _ = best(lambda: solve_gains(stats, n), args.repeat)
        t_bal, c_bal, balanced = timed(lambda: balance_samples(gl, trimmed, masks, s, n_photos=n), args.repeat)
        pools = {f.id: f.building for f in local}   # as bake() calls it: occluder colours per building
        t_cons, c_cons, agreed = timed(lambda: consensus_samples(gl, balanced, masks, s, pools=pools), args.repeat)
        colour.append((name, (t_bal, c_bal), (t_cons, c_cons)))
        t_blend, c_blend, blended = timed(lambda: blend_facades(gl, agreed, masks, s), args.repeat)  # as bake() calls it
        t_mosaic, _ = best(lambda: [mosaic_facade(agreed[k], masks[k], s.texel_size) for k in agreed], args.repeat)
        t_del, c_del, delivered = timed(lambda: {f.id: deliver(blended[f.id], [x.rgba[..., 3] for x in agreed[f.id]],
                                                               s.holes, s.hole_colour) for f in local}, args.repeat)
        t_q, c_q, _ = timed(lambda: facades_quality(local, [delivered[f.id] for f in local], scene.photos), args.repeat)
        t_stage, c_stage, _ = timed(lambda: mosaic_stage(gl, agreed, masks, local, scene, s), args.repeat)
        stages.append((name, sum(m.size for m in masks), (t_trim, c_trim), (t_blend, c_blend), (t_del, c_del),
                       (t_q, c_q), (t_stage, c_stage)))
        extra = t_trim + t_bal + t_cons + t_blend - t_mosaic
        cells = [name, sum(map(len, samples.values())), f"{plain:.2f}", f"{t_trim:.3f}", f"{t_stats:.3f}",
                 f"{t_solve:.3f}", f"{t_bal:.3f}", f"{t_cons:.3f}", f"{t_blend:.3f}", f"{t_mosaic:.3f}",
                 f"{(plain + extra) / plain:.2f}"]
        print("| " + " | ".join(map(str, cells)) + " |", flush=True)
    print("passes / plain bake = (plain + trim + balance + consensus + blend - plain mosaic) / plain: the"
          " estimate of benchmarks/bake.py's 'with / plain' from the isolated passes.")
    print()
    head = ["scene", "chart texels", "trim", "blend", "deliver (holes)", "quality layer", "mosaic stage (all three)"]
    print("| " + " | ".join(head) + " |  (each: wall s / CPU s)")
    print("|" + "---|" * len(head))
    for name, texels, *pairs in stages:
        print("| " + " | ".join([name, f"{texels / 1e6:.2f} M"] + [f"{w:.2f} / {c:.2f}" for w, c in pairs]) + " |")
    print()
    print("| scene | balance | consensus |  (each: wall s / CPU s)")
    print("|---|---|---|")
    for name, *pairs in colour:
        print("| " + " | ".join([name] + [f"{w:.2f} / {c:.2f}" for w, c in pairs]) + " |")
    print(f"load average after: {load()}")


if __name__ == "__main__":
    main()
