"""Realistic-scale benchmark (issue 14): a synthetic city of the size of two or three city blocks,
baked with the defaults in a fresh process; per-stage times, CPU seconds, peak RSS, bake / decode
and photos per hour.

    .venv/bin/python benchmarks/realistic.py [--repeat 1] [--decode-repeat 3] [--cache DIR] [-- bake options]
    .venv/bin/python benchmarks/realistic.py --isolated [--grid 7] [--tiles 3]
    .venv/bin/python benchmarks/realistic.py --memory [-- bake options]

--memory (issue 14 point 5) runs the bake child with an RSS sampler (every 10 ms) and prints the
peak RSS within each stage (registration, the bake's timed stages, the chunk's blocks and file, the
merge's parts): where the peak comes from. The sampler and its hooks cost nothing measurable; the
merge's wall time (QA page included, from its log line) is printed either way.

--isolated (issue 14 point 2) instead bakes, in this process, a city of grid x grid isolated
buildings 400 m apart (each tiles x tiles adjoining boxes of seeded heights) photographed by 5
photos of 1200 x 900 per building (4 obliques, 1 nadir; each sees its building only; in-memory
noise images), with the depth pass's culling on and off: per-stage times, vertices drawn, and
the outputs compared byte for byte.

Scene (generated once into the cache folder, default $TMPDIR/fxtex-bench, and reused): 100
buildings, 4 directions x 10 stations = 40 photos of 2000 x 1500, about 11 M polygon texels at 0.10 m
(printed). The bake runs as `python -m fxtex bake SCENE -o OUT` in a child process: its CPU time
(user + system, every thread) and peak RSS come from os.wait4, its per-stage times from
OUT/report.json ("timings"). decode is the least time of --decode-repeat loops that decode every
photo once in this process (fxtex.scene.images.decode_image), the floor a bake cannot go under."""
from __future__ import annotations

import argparse
import json
import os
import re
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from common import cached_scene, child_bake, print_load, print_stage_table  # noqa: E402

from fxtex.scene.facades import extract_facades, texel_masks  # noqa: E402
from fxtex.scene.images import decode_image  # noqa: E402
from fxtex.scene.load import load_scene  # noqa: E402
from fxtex.scene.topology import orient_faces  # noqa: E402
from fxtex.synth import SynthSpec  # noqa: E402

#: >= 50 buildings, >= 40 photos of >= 2000 x 1500, >= 10 M texels at 0.10 m (issue 14 point 1).
#: supersample 1 and truth texels of 3.5 cm (below gsd / 4) keep the one-off generation affordable.
SPEC = SynthSpec(n_buildings=100, width=2000, height=1500, photos_per_direction=10, supersample=1,
                 truth_texel_m=0.035, seed=14)
TEXEL_M = 0.10


def scene_path(cache: Path, spec: SynthSpec = SPEC) -> Path:
    return cached_scene(cache / f"realistic-b{spec.n_buildings}-p{spec.photos_per_direction * len(spec.directions)}-"
                               f"{spec.width}x{spec.height}-s{spec.seed}", spec)


def run_bake(scene: Path, out: Path, args: list[str], memory: Path | None = None) -> dict:
    """One `fxtex bake` in a fresh process: wall s, CPU s, peak RSS MiB, exit status, timings,
    merge s (its log line: pages, model, report and QA page); with ``memory`` the child samples its
    RSS per stage into that JSON file (``memory_child``)."""
    head = [sys.executable, __file__, "--memory-child", str(memory)] if memory else [sys.executable, "-m", "fxtex"]
    run, report, err = child_bake(head, scene, out, args, ROOT)
    merged = re.search(r"merge: .* in ([0-9.]+) s", err)
    return {**run, "timings": report.get("timings", {}), "merge": float(merged.group(1)) if merged else float("nan")}


def memory_child(json_path: str, argv: list[str]) -> int:
    """`fxtex <argv>` in this process with its RSS sampled every 10 ms and labelled by stage (the
    bake's timer stages, and registration, chunk blocks, chunk file, merge parts by wrapping their
    functions); writes {label: peak MiB} in first-seen order to ``json_path``."""
    import importlib
    import threading
    from contextlib import contextmanager

    from fxtex import pipeline
    from fxtex.cli.main import main as cli
    from fxtex.farm import chunks, run
    from fxtex.output import qa

    merge = importlib.import_module("fxtex.farm.merge")
    page = os.sysconf("SC_PAGE_SIZE")
    stack, peaks = ["run"], {}

    def sample():
        while True:
            with open("/proc/self/statm") as f:
                rss = int(f.read().split()[1]) * page / 2**20
            label = "/".join(stack)
            peaks[label] = max(peaks.get(label, 0.0), rss)
            time.sleep(0.01)

    @contextmanager
    def label(name):
        stack.append(name)
        try:
            yield
        finally:
            stack.pop()

    def wrap(mod, attr, name):
        f = getattr(mod, attr)

        def g(*a, **k):
            with label(name):
                return f(*a, **k)
        setattr(mod, attr, g)

    timed = pipeline._Timer.stage

    @contextmanager
    def stage(self, name):
        with timed(self, name), label(name):
            yield
    pipeline._Timer.stage = stage
    for mod, attr, name in ((run, "prepare_scene", "registration"), (run, "bake_chunk", "chunk"),
                            (pipeline, "post_passes", "passes"), (chunks, "chart_block", "chart blocks"),
                            (chunks.np, "savez", "chunk file"), (run, "merge", "merge"),
                            (merge, "write_quality_pages", "quality pages"), (merge, "write_model_files", "pages + model"),
                            (qa, "write_qa_report", "QA page")):
        wrap(mod, attr, name)
    threading.Thread(target=sample, daemon=True).start()
    rc = cli(argv)
    time.sleep(0.05)
    Path(json_path).write_text(json.dumps(peaks), encoding="utf-8")
    return rc


def isolated_city(grid: int, tiles: int):
    """The --isolated scene: (buildings as (vertices, faces), photos as make_scene tuples)."""
    import numpy as np

    from fxtex.camera import Calibration, ExteriorOrientation
    from fxtex.synth.spec import FLIP

    rng = np.random.default_rng(14)
    cube = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], float)
    quads = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]   # outward
    cube_faces = np.array([t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))])
    cal = Calibration(width=1200, height=900, f=1500.0, k1=-0.05, k2=0.01)
    image = rng.integers(0, 256, (900, 1200, 3), dtype=np.uint8)     # one array shared by every photo
    buildings, photos = [], []
    tile = 8.0
    for i in range(grid):
        for j in range(grid):
            base = np.array([500000.0 + 400.0 * i, 4400000.0 + 400.0 * j, 50.0])
            for a in range(tiles):
                for b in range(tiles):
                    size = np.array([tile, tile, rng.uniform(8.0, 30.0)])
                    buildings.append((base + [a * tile, b * tile, 0.0] + cube * size, cube_faces.copy()))
            target = base + [0.5 * tiles * tile, 0.5 * tiles * tile, 10.0]
            for k, (az, tilt) in enumerate([(0, 45), (90, 45), (180, 45), (270, 45), (0, 0)]):
                look = np.array([np.sin(np.radians(az)) * np.sin(np.radians(tilt)),
                                 np.cos(np.radians(az)) * np.sin(np.radians(tilt)), -np.cos(np.radians(tilt))])
                centre = target - 120.0 * look
                up = np.array([0.0, 0.0, 1.0]) if tilt else np.array([0.0, 1.0, 0.0])
                x = np.cross(look, up)
                x /= np.linalg.norm(x)
                r_cv = np.stack([x, np.cross(look, x), look])
                photos.append((f"b{i}_{j}_{k}", cal, ExteriorOrientation(centre, FLIP @ r_cv), image))
    return buildings, photos


def isolated(grid: int, tiles: int) -> None:
    """Bake the --isolated city with the depth pass's culling on and off (in this process)."""
    import numpy as np

    from fxtex.gl import GLContext
    from fxtex.pipeline import bake
    from fxtex.scene.load import make_scene
    from fxtex.stages import render

    buildings, photos = isolated_city(grid, tiles)
    scene = make_scene(buildings, photos)
    gl = GLContext.shared()
    drawn = []
    plain = render.DepthIdRenderer.render

    def counting(cull):
        def f(self, camera, origin, box=None, cull_=cull):
            plain(self, camera, origin, box, cull=cull_)
            drawn.append((self.last_drawn, self.n_vertices))
        return f
    out = {}
    bake(make_scene(buildings[:tiles * tiles], photos[:1]), gl=gl)       # programs compiled once, off the clock
    for cull in (True, False):
        render.DepthIdRenderer.render = counting(cull)
        drawn.clear()
        t = time.perf_counter()
        cpu = time.process_time()
        res = bake(scene, gl=gl)
        wall, cpu = time.perf_counter() - t, time.process_time() - cpu
        render.DepthIdRenderer.render = plain
        out[cull] = res
        tm = res.timings
        frac = np.mean([d / n for d, n in drawn]) if drawn else float("nan")
        print(f"cull {'on ' if cull else 'off'}: wall {wall:.1f} s, CPU {cpu:.1f} s, depth + id {tm.get('depth + id', 0):.2f} s "
              f"({1000 * tm.get('depth + id', 0) / max(len(drawn), 1):.1f} ms a photo), resample {tm.get('resample', 0):.2f} s, "
              f"{wall / len(photos) * 1000:.0f} ms a photo; vertices drawn {100 * frac:.2f} % of {drawn[0][1] if drawn else 0}",
              flush=True)
    same = all(np.array_equal(out[True].textures[f].rgba, out[False].textures[f].rgba) and
               np.array_equal(out[True].textures[f].source, out[False].textures[f].source) for f in out[True].textures)
    print(f"{len(scene.buildings)} boxes ({grid * grid} buildings), {len(out[True].textures)} facades, {len(photos)} photos "
          f"1200 x 900; textures with and without culling: {'identical' if same else 'DIFFER'}")


def main() -> None:
    if sys.argv[1:2] == ["--memory-child"]:
        sys.exit(memory_child(sys.argv[2], sys.argv[3:]))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=1, help="bakes (the fastest is reported)")
    ap.add_argument("--decode-repeat", type=int, default=3, help="decode-only loops (the fastest is the floor)")
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "fxtex-bench"))
    ap.add_argument("--buildings", type=int, default=SPEC.n_buildings, help="buildings of the scene (another scene)")
    ap.add_argument("--isolated", action="store_true", help="the isolated-buildings culling benchmark instead")
    ap.add_argument("--grid", type=int, default=7, help="--isolated: grid x grid buildings")
    ap.add_argument("--tiles", type=int, default=3, help="--isolated: tiles x tiles boxes per building")
    ap.add_argument("--memory", action="store_true", help="also print the bake child's peak RSS per stage")
    ap.add_argument("bake_args", nargs="*", help="extra `fxtex bake` options (after --)")
    args = ap.parse_args()
    if args.isolated:
        isolated(args.grid, args.tiles)
        return
    cache = Path(args.cache)
    cache.mkdir(parents=True, exist_ok=True)
    root = scene_path(cache, replace(SPEC, n_buildings=args.buildings))
    scene = load_scene(root)
    facades = [f for f in extract_facades(scene.buildings, TEXEL_M) if f.kind != "floor"]
    masks = texel_masks(facades, [b.vertices for b in scene.buildings], [orient_faces(b) for b in scene.buildings])
    texels = sum(int(m.sum()) for m in masks)
    chart_texels = sum(f.size[0] * f.size[1] for f in facades)
    decode = float("inf")
    for _ in range(args.decode_repeat):
        t = time.perf_counter()
        for p in scene.photos:
            decode_image(p.image)
        decode = min(decode, time.perf_counter() - t)
    # the scene's scene.toml says 0.15 m (synth's default): the texels counted above are at TEXEL_M,
    # so the bake must run at TEXEL_M too (until 2026-12-17 it ran at 0.15 m: 5.3 M texels, not 11.95 M)
    bake_args = list(args.bake_args)
    if not any(a.startswith("--texel-size") for a in bake_args):
        bake_args = ["--texel-size", str(TEXEL_M), *bake_args]
    memory = cache / "realistic-memory.json" if args.memory else None
    runs = [run_bake(root, cache / "realistic-out", bake_args, memory) for _ in range(args.repeat)]
    best = min(runs, key=lambda r: r["wall"])
    n = len(scene.photos)
    w, h = scene.photos[0].camera.calibration.width, scene.photos[0].camera.calibration.height
    print_load()
    print(f"scene {root.name}: {len(scene.buildings)} buildings, {n} photos of {w} x {h}, "
          f"{len(facades)} facades, {texels / 1e6:.2f} M polygon texels ({chart_texels / 1e6:.2f} M chart texels) at "
          f"{TEXEL_M} m; bake options: {' '.join(bake_args)}")
    print(f"bake (best of {args.repeat}): wall {best['wall']:.1f} s, CPU {best['cpu']:.1f} s, "
          f"peak RSS {best['rss']:.0f} MiB, exit {best['rc']}")
    print(f"decode only (best of {args.decode_repeat}): {decode:.2f} s; bake / decode {best['wall'] / decode:.1f}; "
          f"{3600.0 * n / best['wall']:.0f} photos per hour")
    print_stage_table(best["timings"], best["wall"])
    print(f"merge (its log line: pages, model, report, QA page): {best['merge']:.2f} s = "
          f"{100.0 * best['merge'] / best['wall']:.1f} % of the bake's wall time")
    if memory is not None:      # the last run's
        print("| stage (nested) | peak RSS MiB |")
        print("|---|---|")
        for stage, mib in json.loads(memory.read_text(encoding="utf-8")).items():
            print(f"| {stage} | {mib:.0f} |")


if __name__ == "__main__":
    main()
