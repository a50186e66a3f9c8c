"""Encoding benchmark (issue 14.5): atlas page encode time and size per texture format and PNG
level, the chunk intermediates' write / read time and size (deflated vs stored .npz), and the
export / merge share of a bake's wall time, before (PNG level 6, one thread, deflated chunks)
and after (today's defaults).

    .venv/bin/python benchmarks/encode.py [--scene M] [--cache DIR] [--repeat 3] [--no-farm]

--scene: a size of benchmarks/bake.py (S, M, L, XL) or a cached scene folder. The farm rows run
`fxtex bake SCENE -o OUT --chunks 2 --no-register` in this process (two bakes of the scene)."""
from __future__ import annotations

import argparse
import io
import os
import sys
import tempfile
import time
from pathlib import Path
from unittest import mock

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from bake import SIZES, scene_for  # noqa: E402
from common import best  # noqa: E402
from PIL import Image  # noqa: E402

from fxtex.cli.main import main as cli  # noqa: E402
from fxtex.farm.chunks import chart_block  # noqa: E402
from fxtex.gl import GLContext  # noqa: E402
from fxtex.output import encode, export  # noqa: E402
from fxtex.pipeline import bake  # noqa: E402
from fxtex.scene.load import load_scene  # noqa: E402
from fxtex.stages.atlas import build_pages  # noqa: E402


def png(rgba, level):
    buf = io.BytesIO()
    Image.fromarray(rgba, "RGBA").save(buf, format="PNG", compress_level=level)
    return buf.getvalue()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="M")
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "fxtex-bench"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-farm", action="store_true", help="skip the two chunked bakes")
    a = ap.parse_args()
    root = scene_for(a.scene, Path(a.cache)) if a.scene in SIZES else Path(a.scene)
    gl = GLContext.shared()
    print(f"scene {root.name}; renderer: {gl.renderer}; {os.cpu_count()} CPUs; {encode.ENCODE_THREADS} encode threads")
    scene = load_scene(root)
    t = time.perf_counter()
    result = bake(scene, scene.settings, gl=gl)
    bake_s = time.perf_counter() - t
    pages = build_pages(result.layout, [result.textures[f].rgba for f in result.atlas_facades])
    mp = sum(p.shape[0] * p.shape[1] for p in pages) / 1e6
    print(f"bake (no output) {bake_s:.2f} s; {len(pages)} atlas pages, {mp:.2f} Mtexel\n")

    print("| pages encoded as | one thread (s) | threads (s) | bytes | bytes / PNG level 6 |")
    print("|---|---|---|---|---|")
    rows = [("PNG level 6 (before)", lambda p: png(p, 6)), ("PNG level 1 (default)", lambda p: png(p, 1)),
            ("PNG level 3", lambda p: png(p, 3)), ("JPEG q90", lambda p: encode.image_bytes(p, "jpeg")),
            ("WebP q90 method 4", lambda p: encode.image_bytes(p, "webp"))]
    # and a realistic scene's atlas (issue 14.1: 13.5 Mtexel): 4 pages of 4096 x 4096, the M pages tiled
    big = np.concatenate(pages, axis=0)
    big = np.tile(big, (-(-4096 // big.shape[0]), -(-4096 // big.shape[1]), 1))[:4096, :4096]
    for label, group in ((f"the scene's {len(pages)} page(s)", pages), ("4 pages of 4096 x 4096", [big] * 4)):
        ref = None
        for name, enc in rows:
            serial, out = best(lambda: [enc(p) for p in group], a.repeat)
            threaded, _ = best(lambda: list(encode.encode_pages(group, encode=enc)), a.repeat)
            size = sum(map(len, out))
            ref = ref or size
            print(f"| {label}: {name} | {serial:.3f} | {threaded:.3f} | {size:,} | {size / ref:.2f} |")

    arrays = {}
    for fid in result.atlas_facades:
        tex = result.textures[fid]
        arrays.update({f"rgba_{fid}": tex.rgba, f"source_{fid}": tex.source, f"mask_{fid}": tex.mask,
                       f"chart_{fid}": chart_block(tex.rgba, result.layout.gutter), f"quality_{fid}": tex.quality})
    print("\n| chunk textures.npz | write (s) | read all (s) | bytes |")
    print("|---|---|---|---|")
    with tempfile.TemporaryDirectory() as d:
        for name, save in (("np.savez_compressed (before)", np.savez_compressed), ("np.savez (stored, now)", np.savez)):
            path = Path(d) / "t.npz"
            w, _ = best(lambda: save(path, **arrays), a.repeat)

            def read():
                with np.load(path) as z:
                    return [z[k] for k in z.files]
            r, _ = best(read, a.repeat)
            print(f"| {name} | {w:.3f} | {r:.3f} | {path.stat().st_size:,} |")

    with tempfile.TemporaryDirectory() as d:
        def write(level, threads):
            with mock.patch.object(encode, "PNG_COMPRESS_LEVEL", level), mock.patch.object(encode, "ENCODE_THREADS", threads):
                export.write_output(result, Path(d) / "out", overwrite=True)
        before, _ = best(lambda: write(6, 1), a.repeat)
        after, _ = best(lambda: write(encode.PNG_COMPRESS_LEVEL, encode.ENCODE_THREADS), a.repeat)
    print(f"\nexport (write_output: pages, OBJ, GLB, quality layer, report, QA page): before {before:.2f} s "
          f"({before / (bake_s + before):.0%} of bake + export), now {after:.2f} s ({after / (bake_s + after):.0%})")

    if a.no_farm:
        return
    print("\n| fxtex bake --chunks 2 | wall (s) | merge (s) | merge / wall |")
    print("|---|---|---|---|")
    import json
    with tempfile.TemporaryDirectory() as d:
        for name, level, threads, save in (("before: PNG 6, 1 thread, deflated chunks", 6, 1, np.savez_compressed),
                                           ("now", encode.PNG_COMPRESS_LEVEL, encode.ENCODE_THREADS, np.savez)):
            out = Path(d) / name.split(":")[0]
            with mock.patch.object(encode, "PNG_COMPRESS_LEVEL", level), \
                    mock.patch.object(encode, "ENCODE_THREADS", threads), mock.patch.object(np, "savez", save):
                t = time.perf_counter()
                assert cli(["bake", str(root), "-o", str(out), "--chunks", "2", "--no-register"]) == 0
                wall = time.perf_counter() - t
            merge_s = json.loads((out / "report.json").read_text())["timings"]["merge"]
            print(f"| {name} | {wall:.2f} | {merge_s:.2f} | {merge_s / wall:.0%} |")


if __name__ == "__main__":
    main()
