"""A moderngl loader over Mesa's OSMesa (libOSMesa), the fallback where EGL is missing.

moderngl asks a loader only for GL function addresses; OSMesa renders into a client buffer that
this object owns. All real rendering goes to framebuffers fxtex creates, so the buffer is tiny."""
from __future__ import annotations

import ctypes
import ctypes.util

OSMESA_RGBA = 0x1908
OSMESA_FORMAT = 0x22
OSMESA_DEPTH_BITS = 0x30
OSMESA_STENCIL_BITS = 0x31
OSMESA_ACCUM_BITS = 0x32
OSMESA_PROFILE = 0x33
OSMESA_CORE_PROFILE = 0x34
OSMESA_CONTEXT_MAJOR_VERSION = 0x36
OSMESA_CONTEXT_MINOR_VERSION = 0x37
GL_UNSIGNED_BYTE = 0x1401


class OSMesaLoader:
    """Creates an OSMesa core-profile context and makes it current; ``release()`` destroys it."""

    def __init__(self, major: int = 4, minor: int = 3):
        name = ctypes.util.find_library("OSMesa")
        if name is None:
            raise OSError("libOSMesa not found (Debian/Ubuntu: apt-get install libosmesa6)")
        lib = ctypes.CDLL(name)
        lib.OSMesaCreateContextAttribs.restype = ctypes.c_void_p
        lib.OSMesaCreateContextAttribs.argtypes = [ctypes.POINTER(ctypes.c_int), ctypes.c_void_p]
        lib.OSMesaMakeCurrent.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_uint, ctypes.c_int, ctypes.c_int]
        lib.OSMesaGetProcAddress.restype = ctypes.c_void_p
        lib.OSMesaGetProcAddress.argtypes = [ctypes.c_char_p]
        lib.OSMesaDestroyContext.argtypes = [ctypes.c_void_p]
        attribs = (ctypes.c_int * 15)(
            OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
            OSMESA_PROFILE, OSMESA_CORE_PROFILE,
            OSMESA_CONTEXT_MAJOR_VERSION, major, OSMESA_CONTEXT_MINOR_VERSION, minor, 0, 0, 0,
        )
        self._lib = lib
        self._ctx = lib.OSMesaCreateContextAttribs(attribs, None)
        if not self._ctx:
            raise OSError(f"OSMesaCreateContextAttribs failed for OpenGL {major}.{minor} core")
        self._size = 16
        self._buffer = (ctypes.c_ubyte * (self._size * self._size * 4))()
        if not lib.OSMesaMakeCurrent(self._ctx, self._buffer, GL_UNSIGNED_BYTE, self._size, self._size):
            raise OSError("OSMesaMakeCurrent failed")

    def load_opengl_function(self, name: str) -> int:
        return self._lib.OSMesaGetProcAddress(name.encode()) or 0

    def release(self) -> None:
        if self._ctx:
            self._lib.OSMesaDestroyContext(self._ctx)
            self._ctx = None
