"""``register()``: refine every photo's exterior orientation against the building model (issue 12).

Placeholder until the edge fit lands: every photo keeps its published orientation."""
from __future__ import annotations

import time
from typing import Callable

from ..scene.model import Scene
from ..settings import BakeSettings
from .result import PhotoRegistration, RegistrationResult

#: progress(stage, done, total, detail), as bake()'s
Progress = Callable[[str, int, int, str], None]


def register(scene: Scene, settings: BakeSettings | None = None, *, progress: Progress | None = None) -> RegistrationResult:
    """Refined exterior orientations of every photo of ``scene`` (in scene order)."""
    settings = settings or scene.settings
    progress = progress or (lambda *a: None)
    t = time.perf_counter()
    photos = []
    for k, p in enumerate(scene.photos):
        photos.append(PhotoRegistration(p.id, p.exterior, p.exterior, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0),
                                        float("nan"), float("nan"), False, "not implemented yet"))
        progress("register", k + 1, len(scene.photos), p.id)
    return RegistrationResult(photos, time.perf_counter() - t, {})
