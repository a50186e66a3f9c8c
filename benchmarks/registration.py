"""Registration benchmark (issue 12): pose errors before / after ``fxtex.register`` on synthetic
cities whose published orientations are perturbed in memory (seeded), the time per photo, and the
registration time against the bake's.

    .venv/bin/python benchmarks/registration.py [--sizes M,XL] [--trees] [--quality] [--repeat 1] [--cache DIR]

Pose error of a photo: the mean pixel distance between the projections of the model vertices it
sees through the true and through the used pose (fxtex.synth.evaluate.pose_reprojection_errors);
median and 95th percentile over the photos. Cases: exact, sigma 0.3 m / 0.02 deg and 1.0 m /
0.1 deg per axis (all photos), and one photo 5 m / 1 deg off (gross: refused or converged).
Scenes are those of benchmarks/bake.py (cached); --trees adds trees, cars and per-photo gains.
--quality also bakes (default settings) from the true, the perturbed and the registered
orientations and prints PSNR and leak against the truth (fxtex.synth.evaluate.evaluate_bake)."""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bake import PHOTO, SIZES  # noqa: E402
from common import cached_scene  # noqa: E402

from fxtex.gl import GLContext  # noqa: E402
from fxtex.pipeline import bake  # noqa: E402
from fxtex.registration.apply import perturbed_orientations, with_orientations  # noqa: E402
from fxtex.registration.fit import register  # noqa: E402
from fxtex.scene.load import load_scene  # noqa: E402
from fxtex.synth import SynthSpec  # noqa: E402
from fxtex.synth.evaluate import error_median, error_p95, evaluate_bake, pose_reprojection_errors  # noqa: E402
from fxtex.synth.truth import load_truth  # noqa: E402

TREES = dict(occluders=60, gain_jitter=0.1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="M,XL")
    ap.add_argument("--trees", action="store_true", help="scenes with trees, cars and per-photo gains")
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "fxtex-bench"))
    ap.add_argument("--no-bake", action="store_true", help="pose errors and registration time only")
    ap.add_argument("--quality", action="store_true", help="bake true / perturbed / registered: PSNR and leak")
    ap.add_argument("--repeat", type=int, default=1, help="bakes and registrations timed, the fastest counts")
    args = ap.parse_args()
    cache = Path(args.cache)
    gl = GLContext.shared()
    print(f"renderer: {gl.renderer}; {os.cpu_count()} CPUs")
    rows, quality = [], []
    for name in args.sizes.split(","):
        extra = TREES if args.trees else {}
        tag = f"{name}-{PHOTO['width']}x{PHOTO['height']}" + ("-trees" if args.trees else "")
        root = cached_scene(cache / tag, SynthSpec(**SIZES[name], **PHOTO, **extra))
        scene = load_scene(root)
        truth = load_truth(root / "truth")
        settings = replace(scene.settings, register=False)   # the bake alone
        register(perturbed_orientations(scene, 0.3, 0.02, 1), gl=gl)                        # warm-up
        t_bake = float("nan")
        if not args.no_bake:
            bake(scene, gl=gl, photo_ids=[p.id for p in scene.photos[:2]])  # warm-up
            t_bake = min(_timed(lambda: bake(scene, settings, gl=gl)) for _ in range(args.repeat))
        cases = [("exact", scene), ("0.3 m / 0.02 deg", perturbed_orientations(scene, 0.3, 0.02, 1)),
                 ("1.0 m / 0.1 deg", perturbed_orientations(scene, 1.0, 0.1, 2)),
                 ("gross 5 m / 1 deg, photo 0", perturbed_orientations(scene, 5.0, 1.0, 3, only=0))]
        for case, sc in cases:
            before = pose_reprojection_errors(sc, truth)
            t_reg, res = min((_timed_result(lambda: register(sc, gl=gl)) for _ in range(args.repeat)), key=lambda x: x[0])
            after = pose_reprojection_errors(sc, truth, res.orientations)
            refused = [f"{p.photo} ({p.reason})" for p in res.photos if not p.kept]
            moved = max(abs(after[p] - before[p]) for p in after if np.isfinite(after[p])) if case == "exact" else None
            gross = f"photo 0: {before[sc.photos[0].id]:.2f} -> {after[sc.photos[0].id]:.2f} px" if case.startswith("gross") else ""
            rows.append((name, len(scene.photos), case, error_median(before), error_p95(before), error_median(after),
                         error_p95(after), len(refused), t_reg, t_bake, moved, gross))
            print(f"# {name} {case}: refused {len(refused)}: {'; '.join(refused[:6])}", file=sys.stderr)
            if args.quality and not case.startswith("gross"):
                if case == "exact":
                    quality.append((name, "true orientations", evaluate_bake(bake(scene, settings, gl=gl), truth)))
                    continue
                quality.append((name, f"{case}, published", evaluate_bake(bake(sc, settings, gl=gl), truth)))
                registered = with_orientations(sc, res.orientations, None)
                quality.append((name, f"{case}, registered", evaluate_bake(bake(registered, settings, gl=gl), truth)))
    head = ["scene", "photos", "case", "median before (px)", "p95 before (px)", "median after (px)", "p95 after (px)",
            "refused", "register (s)", "ms / photo", "bake (s)", "register / bake", "note"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for name, n, case, mb, pb, ma, pa, nref, t_reg, t_bake, moved, gross in rows:
        note = f"largest move {moved:.3f} px" if moved is not None else gross
        print(f"| {name} | {n} | {case} | {mb:.2f} | {pb:.2f} | {ma:.3f} | {pa:.3f} | {nref} | {t_reg:.2f} | "
              f"{1000 * t_reg / n:.0f} | {t_bake:.2f} | {t_reg / t_bake:.2f} | {note} |")
    print("(bake: the default bake with every pass, registration not included; register: fxtex.register, photo decodes included)")
    if quality:
        print()
        print("| scene | bake from | PSNR (dB) | leak (%) | coverage (%) |")
        print("|---|---|---|---|---|")
        for name, what, ev in quality:
            print(f"| {name} | {what} | {ev.psnr_db:.2f} | {100 * ev.leak_rate:.3f} | {100 * ev.coverage:.2f} |")


def _timed(fn) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def _timed_result(fn):
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


if __name__ == "__main__":
    main()
