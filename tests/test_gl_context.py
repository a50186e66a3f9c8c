"""The GL context owner: one per process, EGL first, OSMesa as the fallback, clear errors otherwise."""
import ctypes.util
import os
import subprocess
import sys

import pytest

from fxtex.errors import GLError
from fxtex.gl import GLContext
from fxtex.gl import context as context_module

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_the_shared_context_is_created_once(gl):
    assert GLContext.shared() is gl
    assert gl.renderer and gl.version


def test_a_second_context_is_refused(gl):
    with pytest.raises(GLError, match="already exists"):
        GLContext()


def test_no_backend_names_the_missing_libraries(monkeypatch):
    def fail(*a, **k):
        raise Exception("eglGetDisplay failed")

    monkeypatch.setattr(context_module.moderngl, "create_standalone_context", fail)
    monkeypatch.setattr(ctypes.util, "find_library", lambda name: None)
    with pytest.raises(GLError) as err:
        context_module._create(None)
    msg = str(err.value)
    assert "libEGL.so.1 not found" in msg and "libOSMesa not found" in msg and "apt-get install" in msg


def test_unknown_backend_is_refused():
    with pytest.raises(GLError, match="unknown backend"):
        context_module._create("vulkan")


def _run(env_backend):
    code = "from fxtex.gl import GLContext; g = GLContext.shared(); print(g.backend, g.renderer)"
    env = {**os.environ, "FXTEX_GL_BACKEND": env_backend, "PYTHONPATH": ROOT}
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)


@pytest.mark.skipif(ctypes.util.find_library("OSMesa") is None, reason="libOSMesa not installed (apt-get install libosmesa6)")
def test_osmesa_fallback_gives_a_context():
    r = _run("osmesa")
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("osmesa ")


def test_egl_backend_gives_a_context():
    r = _run("egl")
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("egl ")


def test_a_blocks_buffers_are_released_however_it_ends_except_the_kept_one(gl):
    def released(buf):
        return type(buf.mglo).__name__ == "InvalidObject"

    with gl.buffers() as bufs:
        a, b = bufs.new(b"\0" * 16), bufs.new(reserve=16)
        made_elsewhere = bufs.own(gl.ctx.buffer(reserve=4))
        kept = bufs.keep(b)
    assert released(a) and released(made_elsewhere) and not released(kept)
    kept.release()
    with pytest.raises(RuntimeError):
        with gl.buffers() as bufs:
            c = bufs.new(reserve=8)
            raise RuntimeError("fails half-way")
    assert released(c)
