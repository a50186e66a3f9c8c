"""Times fxtex's OBJ reader on a 1e6-line city file (71,500 box buildings at a projected origin).

    .venv/bin/python benchmarks/mesh.py"""
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from buildings import LARGE_ORIGIN, box, obj_text  # noqa: E402

from fxtex.scene.facades import extract_facades  # noqa: E402
from fxtex.scene.formats.mesh import read_buildings  # noqa: E402


def main():
    cases = [box(origin=(LARGE_ORIGIN[0] + 20.5 * i, LARGE_ORIGIN[1], 0.0)) for i in range(71500)]
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "big.obj"
        p.write_text(obj_text(cases, [f"b{i}" for i in range(len(cases))]))
        lines = sum(1 for _ in p.open())
        t = time.perf_counter()
        bs = read_buildings(p)
        read = time.perf_counter() - t
    t = time.perf_counter()
    fs = extract_facades(bs[:5000], 0.1)
    fac = time.perf_counter() - t
    print(f"read_buildings: {lines:,} lines, {len(bs):,} buildings in {read:.2f} s ({lines / read / 1e6:.2f} M lines/s)")
    print(f"extract_facades: 5,000 buildings -> {len(fs):,} facades in {fac:.2f} s ({1000 * fac / 5000:.2f} ms per building)")


if __name__ == "__main__":
    main()
