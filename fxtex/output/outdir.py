"""The output folder's lifecycle: where OUT may be, what in it fxtex wrote, and what a killed run left.

Takes an output path OUT (and, for the input check, the scene it is baked from). Gives:

    check_out(out, scene)        OutputError when OUT is, contains or lies inside one of the scene's
                                 inputs (scene folder, image folders, model, calibration, exterior
                                 file, photos), symlinks resolved: a bake must never write over them
    is_fxtex_output(folder)      the folder holds an fxtex manifest.json or report.json
    foreign_entries(folder)      its entries fxtex does not write (a user's files)
    remove_fxtex_entries(folder) delete only what fxtex wrote; the folder too when it is then empty
    clean_leftovers(folder)      fxtex's own temporary names (``.<name>.tmp-<host>-<pid>``,
                                 ``.<name>.old-<host>-<pid>``) whose owner process is gone
    owner_tag(), owner_alive()   the ``<host>-<pid>`` of this process; whether one still runs

fxtex never deletes a file it did not write: --overwrite replaces an fxtex output folder (one that
holds only fxtex's files), never an arbitrary folder.
"""
from __future__ import annotations

import json
import logging
import os
import re
import shutil
import socket
from pathlib import Path

from ..errors import OutputError

log = logging.getLogger(__name__)

HOST = socket.gethostname()

#: The entries of an output folder that fxtex writes (export, qa, the farm); anything else is the user's.
FXTEX_ENTRY = re.compile(r"model\.(obj|mtl|glb|gml|city\.json|city\.jsonl)|atlas_\d+((_quality|_mask)?\.png|\.jpg|\.webp)|report\.(json|html)|qa|facades|chunks|balance|tiles"
                         r"|manifest\.json|registration\.json|\.manifest\.lock|\.locks|\.(merge|manifest\.json)\.tmp-.+")
#: fxtex's temporary names: ``.<base>.<tmp|old>-<host>-<pid>[.npz]`` (older versions: ``-<pid>`` only)
LEFTOVER = re.compile(r"\.(?P<base>.+?)\.(?P<kind>tmp|old)-(?:(?P<host>.+)-)?(?P<pid>\d+)(?:\.npz)?")


def owner_tag() -> str:
    """``<host>-<pid>`` of this process: the suffix of its temporary names and lock files."""
    return f"{HOST}-{os.getpid()}"


def owner_alive(host: str | None, pid: int) -> bool:
    """Whether process ``pid`` of ``host`` (None: this host) may still run. A process of another
    host cannot be checked from here: True."""
    if host not in (None, HOST):
        return True
    try:
        os.kill(int(pid), 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True
    return True


def remove_path(path: Path, missing_ok: bool = False) -> None:
    """Delete a file or a folder tree (a symlink itself, never its target)."""
    path = Path(path)
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path, ignore_errors=missing_ok)
    elif path.exists() or path.is_symlink():
        path.unlink()
    elif not missing_ok:
        raise FileNotFoundError(path)


# --------------------------------------------------------------------------- OUT against the inputs


def scene_inputs(scene) -> tuple[list[Path], list[Path]]:
    """(files, folders) a bake of ``scene`` reads, as given (not resolved): scene.toml, the model,
    the exterior and calibration files, every photo (used or skipped); the scene folder and every
    folder holding a photo. Empty for a scene made in Python from arrays."""
    files = [Path(p) for p in getattr(scene, "files", {}).values() if p]
    files += [Path(s.source) for s in getattr(scene, "sensors", ()) if getattr(s, "source", "")]
    photos = [Path(p.image) for p in getattr(scene, "photos", ()) if isinstance(p.image, (str, os.PathLike))]
    photos += [Path(s["file"]) for s in getattr(scene, "skipped", ()) if s.get("file")]
    folders = ([Path(scene.root)] if getattr(scene, "root", None) else []) + sorted({p.parent for p in photos})
    return files + photos, folders


def check_out(out: str | Path, scene) -> None:
    """Refuse (OutputError, one line) an OUT that is, contains or lies inside a scene input, with or
    without --overwrite: the bake would write into the user's photos, or replace them."""
    files, folders = scene_inputs(scene)
    if not files and not folders:
        return
    real = Path(os.path.realpath(out))

    def inside(a: Path, b: Path) -> bool:      # a is b or lies inside b
        return a == b or b in a.parents

    for kind, paths in (("folder", folders), ("file", files)):
        for p in paths:
            rp = Path(os.path.realpath(p))
            if real == rp:
                how = "is"
            elif kind == "folder" and inside(real, rp):
                how = "lies inside"
            elif inside(rp, real):
                how = "contains"
            else:
                continue
            what = "the scene folder" if kind == "folder" and p == getattr(scene, "root", None) else f"the scene's input {kind}"
            raise OutputError(f"{out}: the output folder {how} {what} {p}; fxtex never writes into its inputs: "
                              "choose an output folder outside the scene folder")


# --------------------------------------------------------------------------- what fxtex wrote


def _entries(folder: Path) -> list[str]:
    try:
        return sorted(os.listdir(folder))
    except FileNotFoundError:
        return []
    except OSError as exc:
        raise OutputError(f"{folder}: cannot read the output folder: {exc.strerror or exc}") from exc


def _manifest_files(folder: Path) -> set[str]:
    """The names an fxtex manifest.json of ``folder`` says fxtex wrote there (merge records them)."""
    try:
        m = json.loads((folder / "manifest.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return set()
    files = m.get("files") if isinstance(m, dict) and str(m.get("format", "")).startswith("fxtex") else None
    return {str(f) for f in files if isinstance(f, str) and "/" not in f} if isinstance(files, list) else set()


def is_fxtex_output(folder: Path) -> bool:
    """``folder`` holds an fxtex farm manifest or an fxtex report.json (a bake wrote it)."""
    folder = Path(folder)
    for name, key in (("manifest.json", "format"), ("report.json", "fxtex_version")):
        try:
            doc = json.loads((folder / name).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        if isinstance(doc, dict) and (str(doc.get(key, "")).startswith("fxtex") if key == "format" else key in doc):
            return True
    return False


def foreign_entries(folder: Path) -> list[str]:
    """The entries of ``folder`` that fxtex does not write (nor its manifest lists), sorted."""
    folder = Path(folder)
    listed = _manifest_files(folder)
    return [e for e in _entries(folder) if not (FXTEX_ENTRY.fullmatch(e) or LEFTOVER.fullmatch(e) or e in listed)]


def describe(names: list[str], limit: int = 3) -> str:
    return ", ".join(names[:limit]) + (f" and {len(names) - limit} more" if len(names) > limit else "")


def remove_fxtex_entries(folder: Path) -> list[str]:
    """Delete what fxtex wrote in ``folder`` and, when nothing else is left, the folder itself.
    Returns the entries kept (not fxtex's: they are never deleted)."""
    folder = Path(folder)
    listed = _manifest_files(folder)
    kept = []
    for e in _entries(folder):
        if FXTEX_ENTRY.fullmatch(e) or LEFTOVER.fullmatch(e) or e in listed:
            remove_path(folder / e, missing_ok=True)
        else:
            kept.append(e)
    if kept:
        log.warning("%s: kept %s (not written by fxtex)", folder, describe(kept))
    else:
        try:
            folder.rmdir()
        except FileNotFoundError:
            pass
    return kept


# --------------------------------------------------------------------------- leftovers of killed runs


def leftover_owner(name: str) -> tuple[str | None, int] | None:
    """(host or None, pid) of an fxtex temporary name, else None."""
    m = LEFTOVER.fullmatch(name)
    return None if m is None else (m.group("host"), int(m.group("pid")))


def prepare_parent(out: Path) -> None:
    """Create OUT's parent folder (OutputError naming it when that is impossible) and remove the
    leftovers that killed runs of this OUT left there (``clean_leftovers``)."""
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        why = "is not a folder" if isinstance(exc, FileExistsError) else f"cannot create the output's parent folder: {exc.strerror or exc}"
        raise OutputError(f"{out.parent}: {why}") from exc
    clean_leftovers(out.parent, base=out.name)


def clean_leftovers(folder: Path, base: str | None = None, whole: bool = False) -> list[str]:
    """Remove fxtex's temporary entries of ``folder`` (of ``base`` only, when given) whose owner
    process is gone, or is this process (an earlier one with our pid). A ``.tmp-`` entry is fxtex's
    work and goes whole; an ``.old-`` one is a replaced OUT set aside: only fxtex's files in it go,
    unless ``whole`` (inside fxtex's own folders, chunks/ and balance/, everything is fxtex's).
    Returns the names removed."""
    removed = []
    for e in _entries(Path(folder)):
        m = LEFTOVER.fullmatch(e)
        if m is None or (base is not None and m.group("base") != base):
            continue
        host, pid = m.group("host"), int(m.group("pid"))
        mine = host in (None, HOST) and pid == os.getpid()
        if not mine and owner_alive(host, pid):
            continue
        path = Path(folder) / e
        try:
            if m.group("kind") == "old" and not whole and path.is_dir() and not path.is_symlink():
                remove_fxtex_entries(path)
            else:
                remove_path(path, missing_ok=True)
        except OSError as exc:
            log.warning("%s: cannot remove a killed run's leftover: %s", path, exc)
            continue
        log.info("removed %s (left by a process that is gone)", path)
        removed.append(e)
    return removed
