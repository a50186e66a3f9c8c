"""The C heap's free memory handed back to the system between a bake's stages (issue 14 point 5).

numpy's arrays of up to 32 MiB come from glibc's heap; a pass frees most of what it made, but in
holes between arrays that live on, which the process keeps resident and which the next stage's
larger arrays do not fit: the realistic city's peak RSS held ~400 MB of such free heap in the
passes and ~1 GB under the merge. ``release_free_heap()`` (glibc ``malloc_trim(0)``) returns
those pages; elsewhere it does nothing. Cost: the realistic bake's 27 calls took 0.29 s of CPU
(0.6 % of the bake's)."""
from __future__ import annotations

import ctypes

_LIBC = None


def release_free_heap() -> None:
    """Return the free pages inside the C heap to the system (glibc malloc_trim; no-op without it)."""
    global _LIBC
    if _LIBC is None:
        try:
            _LIBC = ctypes.CDLL(None)       # the process's own symbols: libc's among them
        except OSError:
            _LIBC = False
    trim = getattr(_LIBC, "malloc_trim", None) if _LIBC else None
    if trim is not None:
        trim(0)
