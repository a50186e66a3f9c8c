"""Bake benchmark: synthetic scenes at several sizes, per-stage times, texels per second, and the
ratio of the whole bake's wall time to the time it takes only to decode every photo once.

    .venv/bin/python benchmarks/bake.py [--sizes S,M,L,XL] [--repeat 5] [--cache DIR]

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

from common import cached_scene  # noqa: E402

from fxtex.gl import GLContext  # noqa: E402
from fxtex.pipeline import bake  # noqa: E402
from fxtex.scene.images import decode_image
from fxtex.scene.load import load_scene  # noqa: E402
from fxtex.synth import SynthSpec  # noqa: E402

# buildings x photos (4 directions x stations), 2000 x 1500 photos (3 MP)
SIZES = {
    "S": dict(n_buildings=4, photos_per_direction=2),
    "M": dict(n_buildings=9, photos_per_direction=4),
    "L": dict(n_buildings=16, photos_per_direction=6),
    "XL": dict(n_buildings=25, photos_per_direction=8),
}
PHOTO = dict(width=2000, height=1500, seed=21)


def scene_for(name: str, cache: Path) -> Path:
    return cached_scene(cache / f"{name}-{PHOTO['width']}x{PHOTO['height']}", SynthSpec(**SIZES[name], **PHOTO))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="S,M,L,XL")
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "fxtex-bench"))
    ap.add_argument("--repeat", type=int, default=5, help="bakes of each kind, the fastest counts")
    args = ap.parse_args()
    cache = Path(args.cache)
    gl = GLContext.shared()
    print(f"renderer: {gl.renderer}; {os.cpu_count()} CPUs")
    rows = []
    for name in args.sizes.split(","):
        root = scene_for(name, cache)
        scene = load_scene(root)
        decode = float("inf")
        for _ in range(2):  # best of two: the first pass may also read the files from disk
            t = time.perf_counter()
            for p in scene.photos:
                decode_image(p.image)
            decode = min(decode, time.perf_counter() - t)
        plain = replace(scene.settings, trim=False, balance=False, consensus=False, blend=False)
        bake(scene, gl=gl, photo_ids=[p.id for p in scene.photos[:3]])  # warm-up: shader compiles, first allocations
        # plain and full bakes alternate, best of --repeat each: this shared machine's speed drifts
        result, full = None, None
        for _ in range(args.repeat):
            r = bake(scene, plain, gl=gl)
            if result is None or r.timings["total"] < result.timings["total"]:
                result = r
            f = bake(scene, gl=gl).timings
            if full is None or f["total"] < full["total"]:
                full = f
        tm = result.timings
        texels = sum(int(t.mask.sum()) for t in result.textures.values())
        pairs = sum(p.facades_visible for p in result.photos)
        rows.append((name, len(scene.buildings), len(scene.photos), len(result.textures), pairs, texels, decode, tm, full))
    stages = ["facades", "layout", "gl setup", "decode (waiting)", "visibility", "depth + id", "resample",
              "imaging geometry", "mosaic", "total"]
    head = ["scene", "bldg", "photos", "facades", "photo x visible facade", "texels", "decode all (s)"] + stages + [
        "texels/s", "s per photo x facade (ms)", "bake / decode"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for name, nb, nph, nf, pairs, texels, decode, tm, _ in rows:
        cells = [name, nb, nph, nf, pairs, texels, f"{decode:.2f}"] + [f"{tm.get(s, 0.0):.2f}" for s in stages]
        cells += [f"{texels * nph / tm['total'] / 1e6:.2f} M", f"{1000 * tm['total'] / max(pairs, 1):.1f}",
                  f"{tm['total'] / decode:.2f}"]
        print("| " + " | ".join(map(str, cells)) + " |")
    print()
    passes = ["trim", "balance", "consensus", "mosaic"]
    head = ["scene", "plain bake (s)"] + [f"{p} (s)" for p in passes] + ["bake with passes (s)", "with / plain"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for name, *_, tm, full in rows:
        cells = [name, f"{tm['total']:.2f}"] + [f"{full.get(p, 0.0):.2f}" for p in passes]
        cells += [f"{full['total']:.2f}", f"{full['total'] / tm['total']:.2f}"]
        print("| " + " | ".join(cells) + " |")
    print("(first table: the plain bake, master + fill, all passes off)")
    print("texels/s counts every facade texel once per photo (the resample work); bake / decode is the"
          " bake's wall time over decoding every photo once.")


if __name__ == "__main__":
    main()
