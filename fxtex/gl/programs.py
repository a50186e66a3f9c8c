"""Loads GLSL programs by name from ``shaders/``.

One program per file. A file holds all its stages, each guarded by ``#ifdef VERTEX_SHADER``,
``TESS_CONTROL_SHADER``, ``TESS_EVALUATION_SHADER``,
``GEOMETRY_SHADER``, ``FRAGMENT_SHADER`` or ``COMPUTE_SHADER``; the loader compiles each stage the
file mentions with that macro defined. ``#include "include/x.glsl"`` pastes a shared file (once); a line ``// stages: A B`` overrides
which stages are compiled (e.g. a measuring variant without a fragment stage)."""
from __future__ import annotations

import re
from pathlib import Path

from ..errors import GLError

GLSL_VERSION = "#version 430 core"
_STAGES = ("VERTEX_SHADER", "TESS_CONTROL_SHADER", "TESS_EVALUATION_SHADER", "GEOMETRY_SHADER", "FRAGMENT_SHADER", "COMPUTE_SHADER")
_INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$', re.M)


def shader_dir() -> Path:
    """shaders/ inside the installed package (wheel), else the source checkout's top level."""
    here = Path(__file__).resolve().parent.parent
    for cand in (here / "shaders", here.parent / "shaders"):
        if (cand / "include" / "camera.glsl").is_file():
            return cand
    raise GLError(f"shader folder not found next to {here}")


def shader_source(name: str, _seen: set | None = None) -> str:
    """The text of ``shaders/<name>.glsl`` with its includes pasted in."""
    path = shader_dir() / (name if name.endswith(".glsl") else name + ".glsl")
    if not path.is_file():
        raise GLError(f"no shader {path}")
    seen = set() if _seen is None else _seen
    seen.add(path)

    def paste(m: re.Match) -> str:
        inc = path.parent / m.group(1)
        if not inc.is_file():
            inc = shader_dir() / m.group(1)
        if inc in seen:
            return ""
        return shader_source(str(inc.relative_to(shader_dir())), seen)

    return _INCLUDE.sub(paste, path.read_text())


def build_program(ctx, name: str, defines: dict | None = None):
    """Compile ``shaders/<name>.glsl`` into a moderngl Program or ComputeShader."""
    body = shader_source(name)
    head = GLSL_VERSION + "\n" + "".join(f"#define {k} {v}\n" for k, v in (defines or {}).items())
    listed = re.search(r"^//\s*stages:(.*)$", body, re.M)  # a file may name its stages explicitly
    wanted = listed.group(1).split() if listed else [s for s in _STAGES if re.search(rf"#\s*ifdef\s+{s}\b", body)]
    stages = {s: head + f"#define {s}\n#line 1\n" + body for s in wanted}
    try:
        if "COMPUTE_SHADER" in stages:
            return ctx.compute_shader(stages["COMPUTE_SHADER"])
        return ctx.program(
            vertex_shader=stages.get("VERTEX_SHADER"),
            fragment_shader=stages.get("FRAGMENT_SHADER"),
            geometry_shader=stages.get("GEOMETRY_SHADER"),
            tess_control_shader=stages.get("TESS_CONTROL_SHADER"),
            tess_evaluation_shader=stages.get("TESS_EVALUATION_SHADER"),
        )
    except Exception as exc:  # moderngl raises its own Error with the compiler log
        raise GLError(f"shader {name}.glsl does not build: {exc}") from None
