"""Render farm, registration: the city-wide phase before the bake (issue 12), computed once per OUT.

Takes the scene as loaded, the BakeSettings, the work folder (OUT, or the partial folder a new OUT
is built in) and optionally an Omega-Phi-Kappa file (``--exterior``). Gives the scene every chunk
bakes: its photos carry the refined orientations (``fxtex.registration.register``; a refused
photo keeps its published one) or the file's, and ``Scene.registration`` records where they came
from (report.json). Chunks are planned on that scene, so their hashes follow the refined
orientations.

OUT/registration.json holds the outcome and the hash of its inputs: the photos (file path, size,
modification time, calibration, starting orientation), the buildings, the local origin, the
registration settings (every ``register*`` field) and fxtex's version. A run, a ``--chunk K/N``
task, a Dask worker and ``fxtex merge`` whose inputs hash the same reuse it; the fit is run again
only when an input changed. The fit is deterministic, so two processes that both run it write the
same orientations: concurrent ``--chunk`` tasks let the first one fit (under the claim
``.locks/register.lock``) and wait for it (at most ``wait_s``), then fit themselves.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import logging
import math
import os
import time
from pathlib import Path

import numpy as np

from ..camera import ExteriorOrientation
from ..errors import write_error
from ..output import outdir
from ..output.report import fxtex_version
from ..registration import fit
from ..registration.apply import apply_exterior_file, apply_registration, registration_record, with_orientations
from ..registration.result import PhotoRegistration, RegistrationResult
from ..scene.model import Scene
from ..settings import BakeSettings
from .manifest import LOCKS_DIR, claim, describe_holder, holder_of, release
from .plan import Progress, Say, _building_digest, _photo_digest

log = logging.getLogger(__name__)

REGISTRATION_FILE = "registration.json"
REGISTRATION_FORMAT = "fxtex-registration 1"
#: the claim a process holds while it fits (OUT/.locks/register.lock)
REGISTER_CLAIM = "register"
#: how long a process waits for another's fit before it fits itself (seconds); the fit is
#: deterministic, so both write the same orientations
REGISTER_WAIT_S = 1800.0


def registration_settings(settings: BakeSettings) -> dict:
    """The settings the fit reads: every field named ``register*``."""
    return {k: v for k, v in dataclasses.asdict(settings).items() if k.startswith("register")}


def registration_hash(scene: Scene, settings: BakeSettings) -> str:
    """The hash of a registration's inputs: fxtex's version, the register* settings, the local
    origin, every building, and per photo (scene order) its file's path, size and modification
    time, its calibration and its starting orientation (plan._photo_digest, as the chunks')."""
    h = hashlib.sha256(json.dumps({"format": REGISTRATION_FORMAT, "fxtex": fxtex_version(),
                                   "settings": registration_settings(settings),
                                   "origin": [float(x) for x in scene.origin]}, sort_keys=True).encode("utf-8"))
    for b in scene.buildings:
        h.update(_building_digest(b))
    for p in scene.photos:
        h.update(_photo_digest(p))
    return h.hexdigest()


# --------------------------------------------------------------------------- registration.json


def _pose(eo: ExteriorOrientation) -> dict:
    return {"position": [float(x) for x in eo.position], "rotation": [[float(x) for x in r] for r in eo.rotation]}


def _finite_or_none(x: float):
    return float(x) if math.isfinite(x) else None


def _doc(result: RegistrationResult | None, digest: str, exterior: Path | None, record: dict) -> dict:
    """registration.json's content (floats through json's repr: every orientation read back is
    the one written; a non-finite residual as null)."""
    photos = []
    for p in (result.photos if result is not None else []):
        photos.append({"photo": p.photo, "published": _pose(p.published), "refined": _pose(p.refined),
                       "d_position_m": [float(x) for x in p.d_position_m],
                       "d_angles_deg": [float(x) for x in p.d_angles_deg],
                       "residual_before_px": _finite_or_none(p.residual_before_px),
                       "residual_after_px": _finite_or_none(p.residual_after_px),
                       "kept": bool(p.kept), "reason": p.reason, "iterations": int(p.iterations)})
    return {"format": REGISTRATION_FORMAT, "fxtex_version": fxtex_version(), "hash": digest,
            "enabled": result is not None, "source": record["source"],
            "exterior": None if exterior is None else str(exterior),
            "seconds": float(result.seconds) if result is not None else 0.0,
            "settings": dict(result.settings) if result is not None else {}, "photos": photos}


def _result_of(doc: dict) -> RegistrationResult:
    def eo(d):
        return ExteriorOrientation(np.array(d["position"], np.float64), np.array(d["rotation"], np.float64))

    def num(x):
        return float("nan") if x is None else float(x)

    photos = [PhotoRegistration(p["photo"], eo(p["published"]), eo(p["refined"]), tuple(p["d_position_m"]),
                                tuple(p["d_angles_deg"]), num(p["residual_before_px"]), num(p["residual_after_px"]),
                                bool(p["kept"]), p["reason"], int(p["iterations"])) for p in doc["photos"]]
    return RegistrationResult(photos, float(doc["seconds"]), dict(doc.get("settings") or {}))


def read_registration(work: Path) -> dict | None:
    """work/registration.json when it is one of ours, else None."""
    try:
        doc = json.loads((Path(work) / REGISTRATION_FILE).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return doc if isinstance(doc, dict) and doc.get("format") == REGISTRATION_FORMAT else None


def _write(work: Path, doc: dict) -> None:
    """registration.json under a temporary name, then renamed: never seen half written."""
    path = Path(work) / REGISTRATION_FILE
    tmp = path.parent / f".{path.name}.tmp-{outdir.owner_tag()}"
    try:
        tmp.write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n", encoding="utf-8")
        os.replace(tmp, path)
    except OSError as exc:
        outdir.remove_path(tmp, missing_ok=True)
        raise write_error(path, exc) from exc


def _same(a: dict | None, b: dict) -> bool:
    """Same outcome (the seconds aside)."""
    return a is not None and {k: v for k, v in a.items() if k != "seconds"} == {k: v for k, v in b.items()
                                                                                if k != "seconds"}


def _current(doc: dict | None, digest: str, exterior: Path | None) -> bool:
    return (doc is not None and doc.get("hash") == digest and bool(doc.get("enabled"))
            and doc.get("exterior") == (None if exterior is None else str(exterior)))


# --------------------------------------------------------------------------- the phase


def _start(scene: Scene, exterior: str | Path | None) -> tuple[Scene, Path | None]:
    """The scene the fit starts from: with the --exterior file's orientations when given."""
    if exterior is None:
        return scene, None
    path = Path(os.path.abspath(exterior))
    return apply_exterior_file(scene, path), path


def prepare_scene(scene: Scene, settings: BakeSettings, work: Path, *, exterior: str | Path | None = None,
                  say: Say = log.info, progress: Progress | None = None, wait_s: float = REGISTER_WAIT_S,
                  poll_s: float = 0.5) -> Scene:
    """The scene a farm run bakes (module docstring): ``scene`` with the --exterior file's
    orientations (``exterior``), refined by the registration fit when ``settings.register``,
    reused from work/registration.json when its inputs are unchanged, else fitted here (one
    process at a time; another process's fit is waited for, at most ``wait_s`` seconds) and
    stored there. The work folder must exist."""
    base, path = _start(scene, exterior)
    digest = registration_hash(base, settings)
    if not settings.register:
        record = registration_record(None, exterior=None if path is None else path.name)
        doc = _doc(None, digest, path, record)
        if not _same(read_registration(work), doc):
            _write(work, doc)
        return with_orientations(base, {}, record)
    doc = read_registration(work)
    if _current(doc, digest, path):
        say(f"registration: reused ({work / REGISTRATION_FILE})")
        return _apply(base, doc, path, say)
    waited_since = time.monotonic()
    told = False
    while (holder := claim(work, REGISTER_CLAIM)) is not None:
        doc = read_registration(work)
        if _current(doc, digest, path):
            say("registration: fitted by another run")
            return _apply(base, doc, path, say)
        waited = time.monotonic() - waited_since
        if waited >= wait_s:
            say(f"registration: still being fitted by another run ({describe_holder(holder)}) after {wait_s:g} s; "
                "fitting here too (the fit is deterministic: the same orientations)")
            break
        if not told:
            told = True
            say(f"registration: fitted by another run ({describe_holder(holder)}); waiting for it")
        if holder_of(Path(work) / LOCKS_DIR / f"{REGISTER_CLAIM}.lock") is not None:
            time.sleep(min(poll_s, max(0.0, wait_s - waited)))
    try:
        doc = read_registration(work)
        if _current(doc, digest, path):     # fitted by the holder we waited for
            return _apply(base, doc, path, say)
        say(f"registration: fitting {len(base.photos)} photo orientations to the building model")
        result = fit.register(base, settings, progress=progress)
        scene_out = apply_registration(base, result, exterior=None if path is None else path.name)
        _write(work, _doc(result, digest, path, scene_out.registration))
        refused = result.refused
        say(f"registration: {len(result.photos) - len(refused)} photos refined, {len(refused)} kept their published "
            f"orientation, in {result.seconds:.1f} s")
        _name_refused(result, say)
        return scene_out
    finally:
        release(work, REGISTER_CLAIM)


#: refused photos named one per line up to this many, then a count
NAMED_REFUSALS = 20


def _name_refused(result: RegistrationResult, say: Say) -> None:
    """One line per photo that keeps its published orientation (the fit refused or did not try its
    refinement), with why. Not a warning of the bake: such a photo is baked as without registration."""
    refused = result.refused
    for p in refused[:NAMED_REFUSALS]:
        say(f"registration: photo {p.photo} keeps its published orientation ({p.reason or 'refused'})")
    if len(refused) > NAMED_REFUSALS:
        say(f"registration: ... and {len(refused) - NAMED_REFUSALS} more (report.json)")


def _apply(base: Scene, doc: dict, path: Path | None, say: Say = log.info) -> Scene:
    result = _result_of(doc)
    _name_refused(result, say)
    return apply_registration(base, result, exterior=None if path is None else path.name)


def stored_scene(scene: Scene, settings: BakeSettings, work: Path) -> Scene:
    """The scene a run of ``work`` baked, for the processes that only bake or merge (a Dask
    worker, ``fxtex merge``): the --exterior file and the fit that work/registration.json records,
    applied when its inputs are unchanged; never fits. Without a current record the scene comes
    back with the orientations it has (its chunks are then found out of date, not baked anew from
    other orientations)."""
    doc = read_registration(work)
    if doc is None:
        return scene
    base, path = _start(scene, doc.get("exterior"))
    if not settings.register:
        return with_orientations(base, {}, registration_record(None, exterior=None if path is None else path.name))
    if _current(doc, registration_hash(base, settings), path):
        return _apply(base, doc, path)
    return base
