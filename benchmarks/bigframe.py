"""150 MP-class benchmark (issue 14 points 1 and 4): a synthetic city photographed by a few frames of
14204 x 10652 (a 150 MP medium-format camera), baked with the defaults in a fresh process: wall,
CPU seconds, peak RSS, per-stage times, the decode-only time of its photos and bake / decode.

    .venv/bin/python benchmarks/bigframe.py [--texel 0.10] [--full-decode] [--decode-repeat 2] [--cache DIR] [-- bake options]

Scene (generated once into the cache folder, default $TMPDIR/fxtex-bench, and reused): a synthetic
city (fxtex.synth) of --buildings buildings photographed by 4 obliques (one per direction) of
3551 x 2663 at 12 cm GSD, then every photo upsampled 4x (bilinear) to 14204 x 10652 with the
calibration scaled exactly (width, height, f, cx, cy, b1 x 4: tests/bigframe_scene.py), i.e. 3 cm
GSD frames whose content is the 12 cm city's. The bake runs as `python -m fxtex bake SCENE -o OUT
--texel-size T` in a child process: CPU (user + system, every thread) and peak RSS from os.wait4,
stage times from OUT/report.json (registration, on by default, decodes every photo in full first:
`-- --no-register` leaves it out). decode: the least time of --decode-repeat loops decoding every
photo in full in this process (fxtex.scene.images.decode_image), the floor of a full-frame bake;
"decode at the bake's scales" decodes each photo at the scale the bake picks for it
(scene.images.decode_shifts over the city's facades), what the bake itself decodes. --full-decode bakes a second time with every photo decoded in full
(scene.images.decode_shifts patched to 0 in the child: the path before issue 14.4); the stage table is
the first bake's."""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from bigframe_scene import upsample_scene  # noqa: E402
from common import cached_scene, child_bake, print_load, print_stage_table  # noqa: E402

from fxtex.scene.facades import extract_facades  # noqa: E402
from fxtex.scene.images import decode_image, decode_shifts  # noqa: E402
from fxtex.scene.load import load_scene  # noqa: E402
from fxtex.synth import SynthSpec  # noqa: E402

#: the base city: 3551 x 2663 x 4 = 14204 x 10652 exactly (one scale for both sides)
SCALE = 4
SPEC = SynthSpec(n_buildings=16, width=3551, height=2663, photos_per_direction=1, gsd_m=0.12, supersample=1,
                 truth_texel_m=0.03, seed=41)


def scene_paths(cache: Path, spec: SynthSpec = SPEC) -> tuple[Path, Path]:
    """(base scene, its SCALE x upsampled copy), generated once."""
    name = f"bigframe-b{spec.n_buildings}-p{spec.photos_per_direction * len(spec.directions)}-{spec.width}x{spec.height}-s{spec.seed}"
    base = cached_scene(cache / name, spec)
    big = cache / f"{name}-x{SCALE}"
    if not (big / "scene.toml").exists():
        t = time.perf_counter()
        upsample_scene(base, big, SCALE)
        print(f"# upsampled {big} in {time.perf_counter() - t:.0f} s", file=sys.stderr)
    return base, big


#: the child of --full-decode: `fxtex bake` with every photo decoded in full (the path before issue 14.4)
FULL_DECODE = ("import sys, fxtex.pipeline as p; p.decode_shifts = lambda photos, *a: [0] * len(photos); "
               "from fxtex.cli.main import main; sys.exit(main(sys.argv[1:]))")


def run_bake(scene: Path, out: Path, args: list[str], full_decode: bool = False) -> dict:
    """One `fxtex bake` in a fresh process: wall s, CPU s, peak RSS MiB, exit status, timings."""
    cmd = [sys.executable, "-c", FULL_DECODE] if full_decode else [sys.executable, "-m", "fxtex"]
    run, report, _ = child_bake(cmd, scene, out, args, ROOT)
    reg = report.get("registration") or {}
    return {**run, "timings": report.get("timings", {}), "register": reg.get("seconds") if reg.get("enabled") else None}


def decode_loop(paths_shifts, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        for path, shift in paths_shifts:
            decode_image(path, shift)
        best = min(best, time.perf_counter() - t)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--texel", type=float, default=0.10, help="texel size (m) of the bake")
    ap.add_argument("--decode-repeat", type=int, default=2, help="decode-only loops (the fastest is the floor)")
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "fxtex-bench"))
    ap.add_argument("--buildings", type=int, default=SPEC.n_buildings)
    ap.add_argument("--full-decode", action="store_true", help="also bake with every photo decoded in full (before)")
    ap.add_argument("bake_args", nargs="*", help="extra `fxtex bake` options (after --)")
    args = ap.parse_args()
    cache = Path(args.cache)
    cache.mkdir(parents=True, exist_ok=True)
    _, big = scene_paths(cache, replace(SPEC, n_buildings=args.buildings))
    scene = load_scene(big)
    settings = replace(scene.settings, texel_size=args.texel)
    shifts = decode_shifts(scene.photos, extract_facades(scene.buildings, args.texel), settings.max_incidence_deg)
    full = decode_loop([(p.image, 0) for p in scene.photos], args.decode_repeat)
    scaled = decode_loop([(p.image, k) for p, k in zip(scene.photos, shifts)], args.decode_repeat)
    bake_args = ["--texel-size", str(args.texel), *args.bake_args]
    runs = {"decoded at its scales": run_bake(big, cache / "bigframe-out", bake_args)}
    if args.full_decode:
        runs["decoded in full"] = run_bake(big, cache / "bigframe-out", bake_args, full_decode=True)
    run = runs["decoded at its scales"]
    n = len(scene.photos)
    cal = scene.photos[0].calibration
    print_load()
    print(f"scene {big.name}: {len(scene.buildings)} buildings, {n} photos of {cal.width} x {cal.height} "
          f"({cal.width * cal.height / 1e6:.0f} MP); bake options: {' '.join(bake_args)}")
    print(f"decode scales (1/2^k) the bake picks: {shifts}")
    for what, r in runs.items():
        reg = "off" if r["register"] is None else f"{r['register']:.1f} s of the wall"
        print(f"bake, photos {what}: wall {r['wall']:.1f} s, CPU {r['cpu']:.1f} s, peak RSS {r['rss']:.0f} MiB, "
              f"exit {r['rc']}; registration {reg}; bake / full decode {r['wall'] / full:.2f}")
    print(f"decode only, full frames (best of {args.decode_repeat}): {full:.2f} s; "
          f"at the bake's scales: {scaled:.2f} s; {3600.0 * n / run['wall']:.0f} photos per hour")
    print_stage_table(run["timings"], run["wall"], min_s=0.01)


if __name__ == "__main__":
    main()
