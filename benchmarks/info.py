"""Benchmark: ``fxtex info`` (load_scene + facades + summary) on a scene of 5,000 photos.

Writes two scenes into a temporary folder and times them:
  small  5,000 distinct 64 x 48 JPEGs, calibration 64 x 48
  large  one 6000 x 4000 JPEG with an EXIF block (orientation 1, ~40 KB of maker data, as cameras
         write), hard-linked 5,000 times, calibration 6000 x 4000: realistic headers to parse

For each: read_opk alone, the image-header pass alone, load_scene (first and best of
repeats), ``fxtex info`` in-process, and ``python -m fxtex info`` as a subprocess (with the bare
interpreter + import cost shown separately). Files are in the page cache (written just before);
a cold disk adds one small read per photo.

Run: PYTHONPATH=. python benchmarks/info.py [--photos N] [--repeat R]
"""
from __future__ import annotations

import argparse
import contextlib
import io
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from scenefiles import nadir_positions, opk_line, scene_toml, write_calibration, write_obj, write_opk  # noqa: E402

from fxtex.camera import Calibration  # noqa: E402
from fxtex.cli.main import main  # noqa: E402
from fxtex.scene.formats.opk import read_opk  # noqa: E402
from fxtex.scene.images import read_image_size  # noqa: E402
from fxtex.scene.load import load_scene

LARGE_CAL = Calibration(width=6000, height=4000, f=8000.0, cx=12.5, cy=-7.25, k1=-0.08, k2=0.02)
SMALL_CAL = Calibration(width=64, height=48, f=80.0)
EXIF_MAKER_BYTES = 40_000


def _jpeg(width: int, height: int, exif_blob: bool, seed: int = 0) -> bytes:
    from PIL import Image

    im = Image.new("RGB", (width, height), (100 + seed % 100, 120, 140))
    exif = Image.Exif()
    exif[0x0112] = 1                                   # orientation: upright
    exif[0x010F] = "BenchCam"
    exif[0x0110] = "Oblique 5x"
    if exif_blob:
        exif[0x9286] = b"ASCII\x00\x00\x00" + bytes(EXIF_MAKER_BYTES)  # UserComment standing in for maker notes
    buf = io.BytesIO()
    im.save(buf, format="JPEG", quality=40, exif=exif)
    return buf.getvalue()


def make_scene_folder(root: Path, n: int, cal: Calibration, large: bool) -> Path:
    (root / "images").mkdir(parents=True)
    write_obj(root / "buildings.obj")
    write_calibration(root / "calibration.xml", cal)
    if large:
        master = root / "master.jpg"
        master.write_bytes(_jpeg(cal.width, cal.height, exif_blob=True))
    lines = []
    for k, pos in enumerate(nadir_positions(n, spacing=2.0)):
        name = f"IMG_{k:05d}"
        target = root / "images" / f"{name}.jpg"
        if large:
            try:
                os.link(master, target)
            except OSError:
                target.write_bytes(master.read_bytes())
        else:
            target.write_bytes(_jpeg(cal.width, cal.height, exif_blob=False, seed=k))
        lines.append(opk_line(name, pos, 10.0, -3.0, float(k % 360)))
    write_opk(root / "exterior.txt", lines)
    (root / "scene.toml").write_text(scene_toml(), encoding="utf-8")
    return root


def _best(fn, repeat: int) -> tuple[float, float]:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return times[0], min(times)


def bench(root: Path, n: int, repeat: int) -> None:
    t_opk = _best(lambda: read_opk(root / "exterior.txt"), repeat)[1]
    images = sorted((root / "images").iterdir())
    t_hdr = _best(lambda: [read_image_size(p) for p in images], repeat)[1]
    first, best = _best(lambda: load_scene(root), repeat)

    def info():
        with contextlib.redirect_stdout(io.StringIO()):
            assert main(["info", str(root)]) == 0

    t_info = _best(info, repeat)[1]
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}

    def sub(args):
        t = time.perf_counter()
        subprocess.run([sys.executable, *args], check=True, env=env, stdout=subprocess.DEVNULL)
        return time.perf_counter() - t

    t_bare = min(sub(["-c", "import fxtex.cli, fxtex.scene, fxtex.scene.formats.mesh, fxtex.scene.formats.opk, "
                            "fxtex.scene.formats.metashape_xml, PIL.Image"]) for _ in range(repeat))
    t_sub = min(sub(["-m", "fxtex", "info", str(root)]) for _ in range(repeat))
    per_k = 1000.0 / n
    print(f"  read_opk ({n} lines)           {t_opk * 1e3:8.1f} ms   ({t_opk * per_k * 1e3:6.1f} ms / 1000)")
    print(f"  image headers ({n})            {t_hdr * 1e3:8.1f} ms   ({t_hdr * per_k * 1e3:6.1f} ms / 1000)")
    print(f"  load_scene first / best        {first * 1e3:8.1f} / {best * 1e3:.1f} ms   ({best * per_k * 1e3:6.1f} ms / 1000)")
    print(f"  fxtex info in-process (best)   {t_info * 1e3:8.1f} ms")
    print(f"  python -m fxtex info (best)    {t_sub * 1e3:8.1f} ms   (interpreter + imports alone: {t_bare * 1e3:.1f} ms)")


def run(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--photos", type=int, default=5000)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    print(f"fxtex info benchmark: {args.photos} photos, best of {args.repeat}, Python {sys.version.split()[0]}, "
          f"{os.cpu_count()} CPUs")
    with tempfile.TemporaryDirectory(prefix="fxtex-bench-") as tmp:
        for name, cal, large in (("small: 64 x 48 JPEGs", SMALL_CAL, False),
                                 ("large: 6000 x 4000 JPEG headers with EXIF (hard links)", LARGE_CAL, True)):
            t = time.perf_counter()
            root = make_scene_folder(Path(tmp) / name.split(":")[0], args.photos, cal, large)
            print(f"{name}  (written in {time.perf_counter() - t:.1f} s)")
            bench(root, args.photos, args.repeat)


if __name__ == "__main__":
    run()
