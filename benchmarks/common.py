"""What the benchmark scripts share: synthetic scenes generated once into a cache folder and reused,
and the best-of-N timer."""
from __future__ import annotations

import sys
import time
from pathlib import Path

from fxtex.synth import SynthSpec, write_synthetic_scene


def cached_scene(root: Path, spec: SynthSpec) -> Path:
    """``root``, holding the synthetic scene of ``spec``: written (and its time printed to stderr)
    unless root/scene.toml already exists. The folder name must say what the spec is."""
    root = Path(root)
    if not (root / "scene.toml").exists():
        t = time.perf_counter()
        write_synthetic_scene(root, spec, overwrite=True)
        print(f"# generated {root} in {time.perf_counter() - t:.0f} s", file=sys.stderr)
    return root


def best(fn, repeat: int):
    """(the least wall time of ``repeat`` calls of ``fn()`` in seconds, the last call's result)."""
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return min(times), out
