"""The owner of the process's one OpenGL context (headless: EGL first, OSMesa as the fallback).

Stages never create a context: they receive the ``GLContext`` (``with GLContext.shared() as gl``)
and free what they make. ``GLContext.shared()`` creates the context on first use and releases it at
interpreter exit; creating a second live context in the same process is refused."""
from __future__ import annotations

import atexit
import ctypes.util
import logging
import os

import moderngl

from ..errors import GLError
from .osmesa import OSMesaLoader
from .programs import build_program

log = logging.getLogger(__name__)

#: OpenGL version every pass needs (compute shaders, SSBOs, integer render targets).
REQUIRED_GL_VERSION = 430

_live: "GLContext | None" = None


class GLContext:
    """A headless moderngl context and a cache of the shader programs compiled in it.

    backend : "egl", "osmesa" or None (EGL, then OSMesa). The environment variable
    FXTEX_GL_BACKEND overrides None."""

    def __init__(self, backend: str | None = None):
        global _live
        if _live is not None and _live.ctx is not None:
            raise GLError("a GL context already exists in this process; use GLContext.shared()")
        backend = backend or os.environ.get("FXTEX_GL_BACKEND") or None
        self.ctx, self.backend, self._loader = _create(backend)
        self.mgl = moderngl  # the module, for its constants (NEAREST, TRIANGLES, ...) in the stages
        self._programs: dict[str, moderngl.Program | moderngl.ComputeShader] = {}
        # Standalone EGL has no default framebuffer, and moderngl rebinds the last-used one when it
        # creates a framebuffer: releasing a bound fbo would then poison the next creation. Stages
        # call home() before releasing their framebuffers.
        self._home = self.ctx.simple_framebuffer((1, 1))
        self._home.use()
        _live = self
        log.info("OpenGL: %s (%s, %s)", self.renderer, self.version, self.backend)

    @classmethod
    def shared(cls) -> "GLContext":
        """The process's context, created on first call and released at exit."""
        if _live is None or _live.ctx is None:
            ctx = cls()
            atexit.register(ctx.release)
        return _live

    @property
    def renderer(self) -> str:
        return self.ctx.info["GL_RENDERER"]

    @property
    def version(self) -> str:
        return self.ctx.info["GL_VERSION"]

    def program(self, name: str, **defines) -> moderngl.Program | moderngl.ComputeShader:
        """The compiled program of ``shaders/<name>.glsl`` (with #defines), cached per context."""
        key = name + "".join(f";{k}={v}" for k, v in sorted(defines.items()))
        if key not in self._programs:
            self._programs[key] = build_program(self.ctx, name, defines)
        return self._programs[key]

    def buffers(self) -> "Buffers":
        """A ``with`` block's GL buffers: see ``Buffers``."""
        return Buffers(self.ctx)

    def home(self) -> None:
        """Bind the context's own 1x1 framebuffer (call before releasing a bound framebuffer)."""
        self._home.use()

    def check(self, where: str = "") -> None:
        """Raise GLError if the context has a pending GL error."""
        err = self.ctx.error
        if err != "GL_NO_ERROR":
            raise GLError(f"OpenGL error {err}{' in ' + where if where else ''}")

    def release(self) -> None:
        global _live
        if self.ctx is None:
            return
        for prog in self._programs.values():
            prog.release()
        self._programs.clear()
        self._home.release()
        self.ctx.release()
        self.ctx = None
        if self._loader is not None:
            self._loader.release()
            self._loader = None
        if _live is self:
            _live = None

    def __enter__(self) -> "GLContext":
        return self

    def __exit__(self, *exc) -> None:
        # A shared context outlives any one ``with`` block; it is released at exit.
        pass


def _create(backend: str | None):
    """Returns (moderngl.Context, backend name, loader or None)."""
    errors = []
    if backend in (None, "egl"):
        try:
            ctx = moderngl.create_standalone_context(backend="egl", require=REQUIRED_GL_VERSION)
            return ctx, "egl", None
        except Exception as exc:  # glcontext raises bare Exceptions naming the failed EGL call
            missing = "" if ctypes.util.find_library("EGL") else " (libEGL.so.1 not found: apt-get install libegl1 libegl-mesa0)"
            errors.append(f"EGL: {exc}{missing}")
    if backend in (None, "osmesa"):
        try:

            loader = OSMesaLoader(REQUIRED_GL_VERSION // 100, REQUIRED_GL_VERSION % 100 // 10)
            moderngl.init_context(loader=loader)
            ctx = moderngl.get_context()
            if ctx.version_code < REQUIRED_GL_VERSION:
                raise OSError(f"OpenGL {ctx.version_code} < {REQUIRED_GL_VERSION}")
            return ctx, "osmesa", loader
        except Exception as exc:
            errors.append(f"OSMesa: {exc}")
    if backend not in (None, "egl", "osmesa"):
        errors.append(f"unknown backend {backend!r} (egl or osmesa)")
    raise GLError(f"no headless OpenGL {REQUIRED_GL_VERSION // 100}.{REQUIRED_GL_VERSION % 100 // 10} context: " + "; ".join(errors))


class Buffers:
    """The GL buffers one piece of work owns: every buffer made by ``new`` is released when the
    ``with`` block ends, however it ends, except those handed to the caller with ``keep``."""

    def __init__(self, ctx: moderngl.Context):
        self._ctx = ctx
        self._owned: list = []

    def new(self, data: bytes | None = None, *, reserve: int = 0) -> moderngl.Buffer:
        """ctx.buffer(data) or ctx.buffer(reserve=bytes), owned by this block."""
        buf = self._ctx.buffer(data, reserve=reserve)
        self._owned.append(buf)
        return buf

    def own(self, buf: moderngl.Buffer) -> moderngl.Buffer:
        """Take ``buf`` (made elsewhere, e.g. returned by a function) into this block."""
        self._owned.append(buf)
        return buf

    def keep(self, buf: moderngl.Buffer) -> moderngl.Buffer:
        """Hand ``buf`` on: the caller releases it."""
        self._owned.remove(buf)
        return buf

    def __enter__(self) -> "Buffers":
        return self

    def __exit__(self, *exc) -> None:
        for buf in self._owned:
            buf.release()
        self._owned.clear()
