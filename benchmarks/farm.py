"""Render-farm benchmark: peak memory of one bake process against the number of photos (it must
stay flat once the photo cache is full), and wall time of 1 vs 2 local Dask workers; with
--chunk-cost, the cost of a chunked run instead: one process, single run vs --chunks N (colour
balance on, every pass on) on the 16-building, 48-photo city of issue 10.

    .venv/bin/python benchmarks/farm.py [--photos 50,200,800] [--cache-budget 32MB] [--passes off|on] [--cache DIR]
    .venv/bin/python benchmarks/farm.py --chunk-cost [--chunk-counts 2,4] [--repeat 2] [--cache DIR]

--passes off (default) bakes master + fill (every post-resample pass off): samples a higher-ranked
photo covers are dropped, so memory is bounded. With the passes on, each facade keeps the samples
of its max_photos_per_facade (8) best-scored photos (the passes need a stack): memory is bounded by
facades x 8 samples, however many photos see them.

Scenes: one small synthetic city photographed BASE_PHOTOS times (640 x 480); the larger scenes
repeat those photos under new PhotoIDs (hard links, same poses), so generating 800 photos costs
no more than generating BASE_PHOTOS. Every bake runs as its own child process (`python -m fxtex
bake`); its peak RSS is that child's ru_maxrss (os.wait4)."""
from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from common import cached_scene  # noqa: E402

from fxtex.farm.cache import parse_bytes  # noqa: E402
from fxtex.synth import SynthSpec  # noqa: E402

#: photos actually rendered: 4 directions x 12 stations
BASE = SynthSpec(n_buildings=9, width=640, height=480, photos_per_direction=12, supersample=1, seed=5)
BASE_PHOTOS = len(BASE.directions) * BASE.photos_per_direction


#: issue 10's city: `fxtex synth OUT --size large --buildings 16 --photos-per-direction 12 --seed 1`
CITY = SynthSpec(n_buildings=16, photos_per_direction=12, seed=1)


def chunk_cost(cache: Path, counts: list[int], repeat: int) -> None:
    """Wall and CPU time of the single run against --chunks N in one process (best of ``repeat``,
    runs interleaved so that a busy machine's drift hits both), outputs compared byte for byte;
    the 1-minute load average before and after (other processes on a shared machine)."""
    scene = cached_scene(cache / "city-16-48-seed1", CITY)
    load0 = os.getloadavg()[0]
    runs = ["1"] + [str(n) for n in counts]
    best = {n: float("inf") for n in runs}
    cpu = {n: float("inf") for n in runs}
    for _ in range(repeat):
        for n in runs:
            wall, _, rc = run_bake(scene, cache / f"out-{n}", "--chunks", n)
            if rc != 0:
                raise SystemExit(f"--chunks {n}: exit {rc}")
            best[n] = min(best[n], wall)
            cpu[n] = min(cpu[n], LAST_CPU[0])
    ref = sorted(p.name for p in (cache / "out-1").glob("atlas_*.png")) + ["model.obj", "model.glb"]
    print(f"{os.cpu_count()} CPUs; {CITY.n_buildings} buildings, {len(CITY.directions) * CITY.photos_per_direction} "
          f"photos {CITY.width} x {CITY.height}; every pass on (colour balance solved over the city); best of {repeat}; "
          f"load average {load0:.1f} before, {os.getloadavg()[0]:.1f} after")
    print("| chunks | wall (s) | x single | CPU (s) | x single | output |")
    print("|---|---|---|---|---|---|")
    for n in runs:
        same = all((cache / f"out-{n}" / f).read_bytes() == (cache / "out-1" / f).read_bytes() for f in ref)
        print(f"| {n} | {best[n]:.1f} | {best[n] / best['1']:.2f} | {cpu[n]:.1f} | {cpu[n] / cpu['1']:.2f} | "
              f"{'identical' if same else 'DIFFERS'} |", flush=True)


def base_scene(cache: Path) -> Path:
    return cached_scene(cache / f"base-{BASE_PHOTOS}", BASE)


def scene_with(n: int, cache: Path) -> Path:
    """The base scene with its photos repeated to ``n`` (hard-linked images, repeated exterior lines)."""
    base = base_scene(cache)
    root = cache / f"photos-{n}"
    if (root / "scene.toml").exists():
        return root
    shutil.rmtree(root, ignore_errors=True)
    (root / "images").mkdir(parents=True)
    for name in ("scene.toml", "buildings.obj", "calibration.xml"):
        shutil.copy(base / name, root / name)
    header, records = [], []
    for line in (base / "exterior.txt").read_text().splitlines():
        (header if line.startswith("#") or not line.strip() else records).append(line)
    out = list(header)
    for i in range(n):
        rec = records[i % len(records)].split("\t")
        pid = rec[0] if i < len(records) else f"{rec[0]}_r{i // len(records):03d}"
        os.link(base / "images" / f"{rec[0]}.jpg", root / "images" / f"{pid}.jpg")
        out.append("\t".join([pid] + rec[1:]))
    (root / "exterior.txt").write_text("\n".join(out) + "\n")
    return root


#: CPU seconds (user + system, all threads) of the last run_bake's child: steadier than wall time
#: on a shared machine
LAST_CPU = [0.0]


def run_bake(scene: Path, out: Path, *args: str) -> tuple[float, float, int]:
    """(wall s, peak RSS MiB of the child, exit status) of one `fxtex bake` in a fresh process."""
    shutil.rmtree(out, ignore_errors=True)
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    t = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "fxtex", "bake", str(scene), "-o", str(out), *args],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t
    LAST_CPU[0] = usage.ru_utime + usage.ru_stime
    err = proc.stderr.read().decode(errors="replace")
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode not in (0, 3):
        print(err[-2000:], file=sys.stderr)
    return wall, usage.ru_maxrss / 1024.0, proc.returncode   # ru_maxrss: KiB on Linux


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--photos", default="50,200,800")
    ap.add_argument("--cache-budget", default="32MB", help="--photo-cache of each bake")
    ap.add_argument("--chunks", type=int, default=1, help="chunks of the memory runs (1: the whole city in one process)")
    ap.add_argument("--worker-chunks", type=int, default=2, help="chunks of the 1 vs 2 workers runs")
    ap.add_argument("--passes", choices=("off", "on"), default="off")
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "fxtex-bench-farm"))
    ap.add_argument("--chunk-cost", action="store_true", help="single run vs --chunks N on issue 10's city instead")
    ap.add_argument("--chunk-counts", default="2,4", help="N of the --chunk-cost runs")
    ap.add_argument("--repeat", type=int, default=2, help="runs of each in --chunk-cost (best taken)")
    args = ap.parse_args()
    if args.chunk_cost:
        cache = Path(args.cache)
        cache.mkdir(parents=True, exist_ok=True)
        chunk_cost(cache, [int(x) for x in args.chunk_counts.split(",")], args.repeat)
        return
    passes = ["--no-trim", "--no-balance", "--no-consensus", "--no-blend"] if args.passes == "off" else []
    cache = Path(args.cache)
    cache.mkdir(parents=True, exist_ok=True)
    photo_mb = BASE.width * BASE.height * 3 / 2**20
    budget_mb = parse_bytes(args.cache_budget) / 2**20
    print(f"{os.cpu_count()} CPUs; photos {BASE.width} x {BASE.height} ({photo_mb:.2f} MiB decoded); "
          f"photo cache {args.cache_budget} = {budget_mb:.0f} MiB (~{budget_mb / photo_mb:.0f} photos); "
          f"{args.chunks} chunk(s); post-resample passes {args.passes}")
    print("| photos | wall (s) | peak RSS (MiB) | exit |")
    print("|---|---|---|---|")
    counts = [int(x) for x in args.photos.split(",")]
    for n in counts:
        scene = scene_with(n, cache)
        wall, rss, rc = run_bake(scene, cache / "out", "--photo-cache", args.cache_budget, "--chunks", str(args.chunks),
                                 *passes)
        print(f"| {n} | {wall:.1f} | {rss:.0f} | {rc} |", flush=True)
    scene = scene_with(counts[len(counts) // 2], cache)
    print(f"\nlocal Dask workers, {counts[len(counts) // 2]} photos, {args.worker_chunks} chunks "
          "(wall time includes starting the cluster)")
    print("| workers | wall (s) | exit |")
    print("|---|---|---|")
    for workers in (1, 2):
        wall, _, rc = run_bake(scene, cache / "out", "--photo-cache", args.cache_budget, "--chunks",
                               str(args.worker_chunks), "--workers", str(workers), *passes)
        print(f"| {workers} | {wall:.1f} | {rc} |", flush=True)


if __name__ == "__main__":
    main()
