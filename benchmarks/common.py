"""What the benchmark scripts share: synthetic scenes generated once into a cache folder and reused,
the best-of-N timer, and one `fxtex bake` in a child process measured from outside."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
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


def child_bake(head: list[str], scene: Path, out: Path, args: list[str], root: Path) -> tuple[dict, dict, str]:
    """``head + ["bake", scene, "-o", out, *args]`` in a fresh process (PYTHONPATH = ``root``; ``out``
    removed first): ({"wall", "cpu" (user + sys of every thread, s), "rss" (peak MiB, os.wait4), "rc"},
    OUT/report.json, the child's stderr). Exits with the child's stderr unless it exited 0 or 3."""
    shutil.rmtree(out, ignore_errors=True)
    env = dict(os.environ, PYTHONPATH=str(root))
    t = time.perf_counter()
    proc = subprocess.Popen([*head, "bake", str(scene), "-o", str(out), *args],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t
    err = proc.stderr.read().decode(errors="replace")
    rc = os.waitstatus_to_exitcode(status)
    if rc not in (0, 3):
        raise SystemExit(f"fxtex bake exited {rc}:\n{err[-2000:]}")
    report = json.loads((Path(out) / "report.json").read_text(encoding="utf-8"))
    return ({"wall": wall, "cpu": usage.ru_utime + usage.ru_stime, "rss": usage.ru_maxrss / 1024.0, "rc": rc},
            report, err)


def print_load() -> None:
    """The CPU count and load average, the context every figure of a shared machine needs."""
    load = os.getloadavg()
    print(f"{os.cpu_count()} CPUs, load average {load[0]:.1f} / {load[1]:.1f} / {load[2]:.1f} (1 / 5 / 15 min)")


def print_stage_table(timings: dict, wall: float, min_s: float = 0.0) -> None:
    """report.json's stage timings (s) as a Markdown table, largest first, with each stage's share
    of the report's total (``wall`` where the report has none); stages under ``min_s`` left out."""
    total = timings.get("total", wall)
    print("| stage | s | share of report total |")
    print("|---|---|---|")
    for stage, s in sorted(timings.items(), key=lambda kv: -kv[1]):
        if stage != "total" and s >= min_s:
            print(f"| {stage} | {s:.2f} | {100.0 * s / total:.1f} % |")
    print(f"| total (report.json) | {total:.2f} | |")
