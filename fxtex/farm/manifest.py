"""Render farm, OUT's manifest: OUT/manifest.json, read and updated under a lock, and what OUT is.

Takes the work folder, a Plan and chunk summaries. Gives manifest.json (scene, N, settings, filters,
per finished chunk the hash of its inputs, the hash of the last merge), rewritten atomically under
an exclusive flock of OUT/.manifest.lock, and _claim's verdict on an existing OUT (new, resume,
replace).
"""
from __future__ import annotations

import dataclasses
import fcntl
import json
import os
import socket
import time
from pathlib import Path
from typing import Callable

from ..errors import OutputError
from .plan import MANIFEST_FORMAT, Plan

MANIFEST_FILE = "manifest.json"
LOCK_FILE = ".manifest.lock"


# --------------------------------------------------------------------------- manifest and OUT


def read_manifest(out: Path) -> dict | None:
    """OUT/manifest.json when it is an fxtex farm manifest, else None."""
    try:
        m = json.loads((Path(out) / MANIFEST_FILE).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return m if isinstance(m, dict) and m.get("format") == MANIFEST_FORMAT else None


def update_manifest(work: Path, change: Callable[[dict], None]) -> dict:
    """Read, ``change`` and atomically rewrite OUT/manifest.json under an exclusive lock (farm
    tasks of one OUT may finish at once on several nodes)."""
    work = Path(work)
    work.mkdir(parents=True, exist_ok=True)
    with open(work / LOCK_FILE, "a+") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            m = read_manifest(work) or {}
            change(m)
            tmp = work / f".{MANIFEST_FILE}.tmp-{socket.gethostname()}-{os.getpid()}"
            tmp.write_text(json.dumps(m, indent=1, allow_nan=False) + "\n", encoding="utf-8")
            os.replace(tmp, work / MANIFEST_FILE)
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)
    return m


def _init_manifest(plan: Plan, facade_pngs: bool) -> Callable[[dict], None]:
    from ..export import _version

    def change(m: dict) -> None:
        same = m.get("chunks") == len(plan.chunks)
        m.update({"format": MANIFEST_FORMAT, "fxtex_version": _version(), "scene": str(plan.scene_file),
                  "chunks": len(plan.chunks), "settings": dataclasses.asdict(plan.settings),
                  "facades": plan.facade_filter, "photos": plan.photo_filter, "facade_pngs": bool(facade_pngs)})
        m["entries"] = m.get("entries", {}) if same else {}
        m.setdefault("merged", None)
    return change


def _record_chunk(summary: dict) -> Callable[[dict], None]:
    def change(m: dict) -> None:
        m.setdefault("entries", {})[summary["chunk"]] = {
            "hash": summary["hash"], "facades": summary["facades"], "photos": summary["photos"],
            "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
    return change


def _claim(out: Path, scene_file: Path, overwrite: bool) -> tuple[str, dict | None]:
    """What OUT is: ("new", None), ("resume", manifest) for a farm OUT of this scene, or
    ("replace", manifest or None) for anything else when overwrite (else OutputError)."""
    if not (out.exists() or out.is_symlink()):
        return "new", None
    manifest = read_manifest(out) if out.is_dir() else None
    if manifest is not None and manifest.get("scene") == str(scene_file):
        return ("replace" if overwrite else "resume"), manifest
    if manifest is None and out.is_dir() and not any(out.iterdir()):
        return "new", None
    if not overwrite:
        what = (f"holds the farm manifest of another scene ({manifest.get('scene')})" if manifest is not None
                else "exists and holds no fxtex manifest")
        raise OutputError(f"{out}: output folder {what}; pass --overwrite to replace it")
    return "replace", manifest
