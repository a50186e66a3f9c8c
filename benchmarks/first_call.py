"""First-call costs (issue 14.6): the demo bake in a fresh process with Mesa's shader disk cache
cold (an empty MESA_SHADER_CACHE_DIR), warm (the same folder again) and off
(MESA_SHADER_CACHE_DISABLE=true); per run: wall time, GL context creation, the shader programs
compiled (count, seconds) and the bake itself.

    .venv/bin/python benchmarks/first_call.py [--scene scenes/demo] [--repeat 2]

Programs are compiled once per process already (GLContext.program caches them per context);
moderngl 5.13 has no API to fetch or load a program binary (GL_ARB_get_program_binary), so the
on-disk cache across processes is Mesa's own (on by default for llvmpipe: ~/.cache/mesa_shader_cache)."""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent

CHILD = r"""
import json, sys, time
t0 = time.perf_counter()
from fxtex.gl import context, programs
from fxtex.pipeline import bake
from fxtex.scene.load import load_scene
compiled = []
real = context.build_program
def timed(ctx, name, defines=None):
    t = time.perf_counter()
    try:
        return real(ctx, name, defines)
    finally:
        compiled.append((name, time.perf_counter() - t))
context.build_program = timed
t_import = time.perf_counter() - t0
t = time.perf_counter()
gl = context.GLContext.shared()
t_ctx = time.perf_counter() - t
scene = load_scene(sys.argv[1])
t = time.perf_counter()
bake(scene, scene.settings, gl=gl)
t_bake = time.perf_counter() - t
print(json.dumps({"import_s": t_import, "context_s": t_ctx, "bake_s": t_bake, "programs": len(compiled),
                  "compile_s": sum(s for _, s in compiled), "wall_s": time.perf_counter() - t0,
                  "slowest": sorted(compiled, key=lambda c: -c[1])[:3]}))
"""


def run(scene: str, env: dict) -> dict:
    done = subprocess.run([sys.executable, "-c", CHILD, scene], capture_output=True, text=True, cwd=REPO,
                          env=dict(os.environ, PYTHONPATH=str(REPO), **env), check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default=str(REPO / "scenes" / "demo"))
    ap.add_argument("--repeat", type=int, default=2)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="fxtex-shader-cache-") as cache:
        cases = [("off", {"MESA_SHADER_CACHE_DISABLE": "true"})] * a.repeat
        cases += [("cold", {"MESA_SHADER_CACHE_DIR": cache})]
        cases += [("warm", {"MESA_SHADER_CACHE_DIR": cache})] * a.repeat
        print(f"{'cache':6} {'wall s':>7} {'import':>7} {'context':>7} {'bake':>7} {'progs':>5} {'compile s':>9}  slowest")
        for label, env in cases:
            r = run(a.scene, env)
            slow = ", ".join(f"{n} {s:.2f}" for n, s in r["slowest"])
            print(f"{label:6} {r['wall_s']:7.2f} {r['import_s']:7.2f} {r['context_s']:7.2f} {r['bake_s']:7.2f} "
                  f"{r['programs']:5d} {r['compile_s']:9.2f}  {slow}", flush=True)


if __name__ == "__main__":
    main()
