"""Putting orientations into a scene: a registration's refined ones (``apply_registration``), or a
refined Omega-Phi-Kappa file's (``exterior_from_file``, ``fxtex bake --exterior FILE``).

Every function returns a new Scene (the input is left as it was) whose photos carry the new
orientations and whose ``registration`` field holds the report.json record of where they came
from (``registration_record``):

    {"enabled": bool,            # a registration fit was run for this bake
     "source": "fit" | "file:<name>" | "off",
     "exterior": "<name>" | None, # the --exterior file the orientations (or the fit's start) came from
     "seconds": s,               # the fit's time (0 when none ran)
     "photos_refused": [PhotoID, ...],   # kept their published orientation (fit refused it)
     "photos": {PhotoID: PhotoRegistration.as_dict() less "photo"}}   # per photo, when fitted

Non-finite numbers (a residual the fit could not measure) are None in the record (report.json is
strict JSON)."""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Mapping

import numpy as np

from ..camera import ExteriorOrientation, opk_from_rotation, rotation_from_opk
from ..errors import SceneError
from ..scene.formats.opk import read_opk
from ..scene.model import Scene
from .result import RegistrationResult

SOURCE_FIT = "fit"
SOURCE_OFF = "off"
FILE_PREFIX = "file:"


def _json_number(x):
    return float(x) if isinstance(x, float) and math.isfinite(x) else (None if isinstance(x, float) else x)


def _plain(value):
    """``value`` with non-finite floats as None, lists kept (PhotoRegistration.as_dict's values)."""
    if isinstance(value, list):
        return [_plain(v) for v in value]
    return _json_number(value)


def registration_record(result: RegistrationResult | None, *, exterior: str | None = None) -> dict:
    """The record (module docstring) of a fit's ``result`` (None: no fit ran), the orientations
    having come from the file named ``exterior`` (its name) when given."""
    if result is None:
        source = f"{FILE_PREFIX}{exterior}" if exterior else SOURCE_OFF
        return {"enabled": False, "source": source, "exterior": exterior, "seconds": 0.0, "photos_refused": [],
                "photos": {}}
    photos = {}
    for p in result.photos:
        d = p.as_dict()
        d.pop("photo", None)
        photos[p.photo] = {k: _plain(v) for k, v in d.items()}
    return {"enabled": True, "source": SOURCE_FIT, "exterior": exterior, "seconds": float(result.seconds),
            "photos_refused": [p.photo for p in result.refused], "photos": photos}


def with_orientations(scene: Scene, orientations: Mapping[str, ExteriorOrientation], record: dict | None) -> Scene:
    """A new Scene: ``scene`` with each photo named in ``orientations`` (PhotoID -> orientation)
    carrying that orientation, the others as they were, and ``registration = record``. The scene's
    facades (cached, they do not depend on the photos) are shared, not extracted again."""
    photos = [dataclasses.replace(p, exterior=orientations[p.id]) if p.id in orientations else p
              for p in scene.photos]
    new = dataclasses.replace(scene, photos=photos, registration=record,
                              warnings=list(scene.warnings), skipped=list(scene.skipped), files=dict(scene.files))
    if "facades" in scene.__dict__:     # functools.cached_property's slot: same buildings, same facades
        new.__dict__["facades"] = scene.__dict__["facades"]
    return new


def perturbed_orientations(scene: Scene, sigma_m: float, sigma_deg: float, seed: int,
                           only: int | None = None) -> Scene:
    """A new Scene whose photos' orientations are off by N(0, sigma) per axis, seeded: sigma_m
    metres on X, Y, Z (world), sigma_deg degrees on omega, phi, kappa. ``only``: just that photo
    (index into scene.photos), moved by exactly sigma on every axis (a gross error). For tests and
    benchmarks of registration against a scene's true orientations."""
    rng = np.random.default_rng(seed)
    moved = {}
    for i, p in enumerate(scene.photos):
        if only is not None and i != only:
            continue
        dm = np.full(3, sigma_m) if only is not None else rng.normal(0, sigma_m, 3)
        da = np.full(3, sigma_deg) if only is not None else rng.normal(0, sigma_deg, 3)
        o, ph, k = np.array(opk_from_rotation(p.exterior.rotation)) + da
        moved[p.id] = ExteriorOrientation(p.exterior.position + dm, rotation_from_opk(o, ph, k))
    return with_orientations(scene, moved, scene.registration)


def apply_registration(scene: Scene, result: RegistrationResult, *, exterior: str | None = None) -> Scene:
    """A new Scene whose photos carry ``result``'s refined orientations (``register(scene)``'s;
    a refused photo's is its published one) and whose ``registration`` is its record (report.json).
    exterior : the name of the --exterior file the fit started from, if any (recorded)."""
    known = {p.id for p in scene.photos}
    unknown = [p.photo for p in result.photos if p.photo not in known]
    if unknown:
        raise SceneError(f"registration result: photo {unknown[0]!r} is not in the scene")
    return with_orientations(scene, result.orientations, registration_record(result, exterior=exterior))


def exterior_from_file(scene: Scene, path: str | Path) -> dict[str, ExteriorOrientation]:
    """{PhotoID: orientation} of every photo of ``scene`` from the Omega-Phi-Kappa file ``path``
    (``fxtex register``'s output, or any export of the same cameras), matched by PhotoID, with or
    without an extension. Raises SceneError naming the file for a photo it has no line for."""
    path = Path(path)
    records = read_opk(path)
    by_id = {r.photo_id: r for r in records}
    by_stem: dict[str, list] = {}
    for r in records:
        by_stem.setdefault(Path(r.photo_id).stem, []).append(r)
    out = {}
    missing = []
    for p in scene.photos:
        rec = by_id.get(p.id)
        if rec is None:
            stems = by_stem.get(Path(p.id).stem, [])
            rec = stems[0] if len(stems) == 1 else None
        if rec is None:
            missing.append(p.id)
        else:
            out[p.id] = rec.exterior
    if missing:
        raise SceneError(f"{path}: no orientation for photo {missing[0]!r}"
                         f"{f' (and {len(missing) - 1} more)' if len(missing) > 1 else ''}: an --exterior file must "
                         "give every photo of the scene (same PhotoIDs as the scene's exterior file)")
    return out


def apply_exterior_file(scene: Scene, path: str | Path) -> Scene:
    """A new Scene whose photos carry the orientations of the file ``path`` (``exterior_from_file``),
    recorded as source "file:<name>" (no fit)."""
    path = Path(path)
    return with_orientations(scene, exterior_from_file(scene, path), registration_record(None, exterior=path.name))
