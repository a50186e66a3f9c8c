"""Ranking before resampling and the footprint-chosen filter (issue 14.2), before / after: the bake
with the defaults (every pass on) resampling every visible facade of every photo (before), with the
ranking (after, the default), and with the ranking plus the opt-in footprint filter (ISO_MAX_RATIO
1.5). Per configuration, best of --repeat (interleaved: this shared machine's speed drifts): wall
and CPU seconds of the bake, its rank / resample stages, (photo, facade) pairs resampled, photos
decoded; PSNR / leak against the synthetic truth and the texels that differ from "before".

    .venv/bin/python benchmarks/resample_rank.py [--scenes M,realistic] [--repeat 3] [--cache DIR]
        [--configs every,ranked,footprint] [--texel-size M]

M is benchmarks/bake.py's scene (generated once if missing); realistic is benchmarks/realistic.py's
cached scene, used only when it is already there (its generation takes minutes), baked at
realistic.TEXEL_M (0.10 m, where it has its 11.95 M texels; its scene.toml says 0.15 m) unless
--texel-size says otherwise. Per stage (rank, depth + id, resample, imaging geometry) wall and
CPU seconds (CPU: the process's, every thread, llvmpipe's included, while the stage ran); the
"texels != before" columns compare with the first configuration run."""
from __future__ import annotations

import argparse
import os
import resource
import sys
import tempfile
import time
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

from fxtex import pipeline
from fxtex.gl import GLContext
from fxtex.scene.load import load_scene
from fxtex.stages import resample
from fxtex.synth.evaluate import evaluate_bake
from fxtex.synth.truth import load_truth

#: name -> (RANK_PHOTOS, ISO_MAX_RATIO)
CONFIGS = {"before (every pair)": (False, 0.0), "ranked (default)": (True, 0.0), "ranked + footprint 1.5": (True, 1.5)}
#: --configs short names
SHORT = {"every": "before (every pair)", "ranked": "ranked (default)", "footprint": "ranked + footprint 1.5"}
#: the stages timed per configuration (wall and CPU)
STAGES = ("rank", "depth + id", "resample", "imaging geometry")


def stage_cpu() -> dict[str, float]:
    """Time pipeline stages in CPU seconds too: {stage: CPU s} filled by every bake from now on."""
    cpu: dict[str, float] = {}
    stage = pipeline._Timer.stage

    @contextmanager
    def timed(self, name):
        c = cpu_s()
        try:
            with stage(self, name):
                yield
        finally:
            cpu[name] = cpu.get(name, 0.0) + cpu_s() - c

    pipeline._Timer.stage = timed
    return cpu


def cpu_s() -> float:
    u = resource.getrusage(resource.RUSAGE_SELF)
    return u.ru_utime + u.ru_stime


def scene_root(name: str, cache: Path) -> Path | None:
    if name == "M":
        from bake import scene_for
        return scene_for("M", cache)
    if name == "realistic":
        import realistic
        spec = realistic.SPEC
        root = cache / (f"realistic-b{spec.n_buildings}-p{spec.photos_per_direction * len(spec.directions)}"
                        f"-{spec.width}x{spec.height}-s{spec.seed}")
        if not (root / "scene.toml").exists():
            # an earlier version of that scene, if one is cached (say which in the figures)
            found = sorted(cache.glob("realistic-b*-p*-*x*-s*/scene.toml"))
            if not found:
                print(f"# {root}: not generated yet (benchmarks/realistic.py makes it); skipped", file=sys.stderr)
                return None
            root = found[-1].parent
        return root
    return Path(name)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", default="M,realistic", help="M, realistic or scene folders")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-footprint", action="store_true", help="leave out the opt-in footprint-filter run")
    ap.add_argument("--configs", default="every,ranked,footprint", help="which configurations: every, ranked, footprint")
    ap.add_argument("--texel-size", type=float, default=None,
                    help="metres (default: the scene's; realistic: realistic.TEXEL_M)")
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "fxtex-bench"))
    args = ap.parse_args()
    gl = GLContext.shared()
    print(f"renderer: {gl.renderer}; {os.cpu_count()} CPUs; load average at start {os.getloadavg()[0]:.1f}")
    configs = {SHORT[c]: CONFIGS[SHORT[c]] for c in args.configs.split(",")
               if not (args.no_footprint and c == "footprint")}
    cpu_of = stage_cpu()
    head = ["scene", "configuration", "bake wall (s)", "bake CPU (s)",
            *(f"{st} {k} (s)" for st in STAGES for k in ("wall", "CPU")),
            "pairs resampled", "photos decoded", "PSNR (dB)", "leak (%)", "texels != first (%)", "mean |diff| (levels)"]
    rows = []
    for name in args.scenes.split(","):
        root = scene_root(name, Path(args.cache))
        if root is None:
            continue
        scene = load_scene(root)
        texel = args.texel_size
        if texel is None and name == "realistic":
            import realistic
            texel = realistic.TEXEL_M
        settings = replace(scene.settings, texel_size=texel) if texel else scene.settings
        print(f"{root.name}: texel size {settings.texel_size} m")
        truth = load_truth(root / "truth") if (root / "truth").exists() else None
        pipeline.bake(scene, settings, gl=gl, photo_ids=[p.id for p in scene.photos[:2]])   # warm-up: shader compiles
        best: dict[str, tuple] = {}
        for _ in range(args.repeat):
            for conf, (rank, iso) in configs.items():
                pipeline.RANK_PHOTOS, resample.ISO_MAX_RATIO = rank, iso
                cpu_of.clear()
                c, t = cpu_s(), time.perf_counter()
                r = pipeline.bake(scene, settings, gl=gl)
                wall, cpu = time.perf_counter() - t, cpu_s() - c
                figures = [wall, cpu, *(x for st in STAGES for x in (r.timings.get(st, 0.0), cpu_of.get(st, 0.0)))]
                old = best.get(conf)
                best[conf] = ([min(a, b) for a, b in zip(figures, old[0])] if old else figures, r)
        pipeline.RANK_PHOTOS, resample.ISO_MAX_RATIO = True, 0.0
        ref = next(iter(best.values()))[1]
        for conf, (figures, r) in best.items():
            diff = [(r.textures[f].rgba.astype(np.int16) - ref.textures[f].rgba).reshape(-1, 4) for f in r.textures]
            diff = np.concatenate(diff)
            both = np.concatenate([((r.textures[f].rgba[..., 3] == 255) & (ref.textures[f].rgba[..., 3] == 255)).ravel()
                                   for f in r.textures])
            ev = evaluate_bake(r, truth) if truth is not None else None
            rows.append([root.name, conf, *(f"{x:.2f}" for x in figures),
                         sum(p.facades_served for p in r.photos), sum(1 for p in r.photos if p.facades_served),
                         f"{ev.psnr_db:.2f}" if ev else "-", f"{100 * ev.leak_rate:.3f}" if ev else "-",
                         f"{100 * (diff != 0).any(axis=1).mean():.2f}",
                         f"{np.abs(diff[both, :3]).mean():.2f}" if both.any() else "-"])
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for row in rows:
        print("| " + " | ".join(map(str, row)) + " |")
    print(f"load average at end {os.getloadavg()[0]:.1f}; best of {args.repeat} per figure, configurations interleaved")


if __name__ == "__main__":
    main()
