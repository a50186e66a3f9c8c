"""Render farm, OUT's record and its locks: manifest.json, chunk claims, run and merge locks, what OUT is.

Takes the work folder (OUT, or the partial folder a new OUT is built in), a Plan and chunk
summaries. Gives:
    manifest.json           scene, N, settings, filters, per finished chunk the hash of its inputs,
                            the hash of the last merge and the files it wrote; rewritten atomically
                            under an exclusive flock of OUT/.manifest.lock
    .locks/<phase>-K-of-N.lock  a chunk's claim: {"host", "pid", "time"}, written in full and renamed
                            into place under the manifest lock; one process bakes a chunk at a time; a claim whose
                            holder is dead (this host) or silent for STALE_S (another host: the
                            holder touches it every HEARTBEAT_S) is taken over
    .locks/run-HOST-PID.lock    one per live run of the folder (so nobody deletes it under a run)
    .locks/merge.flock      held (flock) while a merge writes into the folder and swaps it in
    _claim                  what an existing OUT is: new, resume, replace (or OutputError)
"""
from __future__ import annotations

import contextlib
import dataclasses
import fcntl
import json
import logging
import os
import threading
import time
from pathlib import Path
from typing import Callable, Iterator

from ..errors import OutputError, create_error, write_error
from ..output import outdir
from ..output.report import fxtex_version
from .plan import MANIFEST_FORMAT, Plan

log = logging.getLogger(__name__)

MANIFEST_FILE = "manifest.json"
LOCK_FILE = ".manifest.lock"
LOCKS_DIR = ".locks"
MERGE_LOCK = "merge.flock"
#: a claim's holder touches its lock file this often (seconds) ...
HEARTBEAT_S = 30.0
#: ... and a claim of another host untouched this long is taken over (its holder is gone)
STALE_S = 600.0


# --------------------------------------------------------------------------- manifest and OUT


def read_manifest(out: Path) -> dict | None:
    """OUT/manifest.json when it is an fxtex farm manifest, else None."""
    try:
        m = json.loads((Path(out) / MANIFEST_FILE).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return m if isinstance(m, dict) and m.get("format") == MANIFEST_FORMAT else None


@contextlib.contextmanager
def _flocked(path: Path) -> Iterator[None]:
    """An exclusive flock of the file ``path`` (created if missing) for the with-block; WriteError
    naming it when it cannot be opened."""
    try:
        lock = open(path, "a+")
    except OSError as exc:
        raise write_error(path, exc) from exc
    with lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def _manifest_locked(work: Path):
    """The exclusive flock of work/.manifest.lock (manifest updates and chunk claims)."""
    return _flocked(Path(work) / LOCK_FILE)


def update_manifest(work: Path, change: Callable[[dict], None], create: bool = False) -> dict:
    """Read, ``change`` and atomically rewrite OUT/manifest.json under an exclusive lock (farm
    tasks of one OUT may finish at once on several nodes). ``create``: make the folder first (else
    a folder that is gone, renamed into place by another run, stays gone: OutputError)."""
    work = Path(work)
    if create:
        try:
            work.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise create_error(work, exc) from exc
    with _manifest_locked(work):
        m = read_manifest(work) or {}
        change(m)
        tmp = work / f".{MANIFEST_FILE}.tmp-{outdir.owner_tag()}"
        try:
            tmp.write_text(json.dumps(m, indent=1, allow_nan=False) + "\n", encoding="utf-8")
            os.replace(tmp, work / MANIFEST_FILE)
        except OSError as exc:
            outdir.remove_path(tmp, missing_ok=True)
            raise write_error(work / MANIFEST_FILE, exc) from exc
    return m


# --------------------------------------------------------------------------- locks


_held: dict[str, float] = {}        # lock files this process holds -> when it last touched them
_held_lock = threading.Lock()
_beat: threading.Thread | None = None


def _heartbeat() -> None:
    while True:
        time.sleep(HEARTBEAT_S)
        with _held_lock:
            paths = list(_held)
        for p in paths:
            try:
                os.utime(p)
            except OSError:     # released meanwhile, or its folder renamed into place
                pass


def _hold(path: Path) -> None:
    global _beat
    with _held_lock:
        _held[str(path)] = time.time()
        if _beat is None:
            _beat = threading.Thread(target=_heartbeat, name="fxtex-claims", daemon=True)
            _beat.start()


def _read_holder(path: Path) -> dict | None:
    try:
        h = json.loads(Path(path).read_text(encoding="utf-8"))
        return h if isinstance(h, dict) and "pid" in h else None
    except (OSError, ValueError):
        return None


def holder_of(path: Path) -> dict | None:
    """The live holder {"host", "pid", "time"} of lock file ``path``; None when it is free or its
    holder is gone (dead process of this host, or silent for STALE_S)."""
    h = _read_holder(path)
    if h is None:
        try:        # unreadable (not one of ours: they appear whole): young means held
            return {"host": "?", "pid": -1} if time.time() - os.stat(path).st_mtime < STALE_S else None
        except OSError:
            return None
    if h.get("host") == outdir.HOST:
        return h if outdir.owner_alive(None, int(h["pid"])) else None
    try:
        age = time.time() - os.stat(path).st_mtime
    except OSError:
        return None
    return h if age < STALE_S else None


def _is_mine(h: dict | None) -> bool:
    return h is not None and h.get("host") == outdir.HOST and int(h.get("pid", -1)) == os.getpid()


def describe_holder(h: dict) -> str:
    return f"{h.get('host')}:{h.get('pid')}"


def claim(work: Path, name: str) -> dict | None:
    """Claim ``name`` (e.g. "bake-2-of-4") in ``work``: None when this process holds it now, else
    the live holder's {"host", "pid", "time"}. A gone holder's claim is taken over."""
    path = Path(work) / LOCKS_DIR / f"{name}.lock"
    try:
        path.parent.mkdir(exist_ok=True)
    except OSError as exc:
        raise write_error(path.parent, exc) from exc
    me = json.dumps({"host": outdir.HOST, "pid": os.getpid(), "time": time.strftime("%Y-%m-%dT%H:%M:%S%z")})
    with _manifest_locked(work):    # one claimer at a time: no two take over the same stale claim
        h = holder_of(path)
        if h is not None and not _is_mine(h):
            return h
        old = _read_holder(path)
        tmp = path.parent / f".{path.name}.tmp-{outdir.owner_tag()}"
        try:
            if path.exists():
                if old is not None and not _is_mine(old):
                    log.info("%s: taking over the claim of %s (gone)", path, describe_holder(old))
                path.unlink()
            # written in full, then renamed into place (exclusive: under the manifest's flock, the
            # claim checked free just above): never seen empty, even if this process stops halfway
            fd = os.open(tmp, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            with os.fdopen(fd, "w") as f:
                f.write(me + "\n")
            os.rename(tmp, path)
        except OSError as exc:
            raise write_error(path, exc) from exc
        finally:
            try:
                os.unlink(tmp)
            except OSError:
                pass
    _hold(path)
    return None


def release(work: Path, name: str) -> None:
    """Give up this process's claim ``name`` of ``work`` (nothing when it is not ours)."""
    path = Path(work) / LOCKS_DIR / f"{name}.lock"
    with _held_lock:
        _held.pop(str(path), None)
    if _is_mine(_read_holder(path)):
        try:
            path.unlink()
        except OSError:
            pass


def register_run(work: Path) -> str:
    """Mark ``work`` as in use by this process (.locks/run-HOST-PID.lock); returns the claim's name."""
    name = f"run-{outdir.owner_tag()}"
    claim(work, name)
    return name


def live_runs(work: Path) -> list[dict]:
    """The other live processes that registered a run in ``work``."""
    found = []
    for p in sorted((Path(work) / LOCKS_DIR).glob("run-*.lock")):
        h = holder_of(p)
        if h is not None and not _is_mine(h):
            found.append(h)
    return found


@contextlib.contextmanager
def merge_lock(work: Path) -> Iterator[None]:
    """Exclusive flock of work/.locks/merge.flock while a merge writes into ``work`` (two merges of
    one OUT at once: the second waits, then finds the output up to date)."""
    path = Path(work) / LOCKS_DIR / MERGE_LOCK
    try:
        path.parent.mkdir(exist_ok=True)
    except OSError as exc:
        raise write_error(path.parent, exc) from exc
    with _flocked(path):
        yield


def _init_manifest(plan: Plan, facade_pngs: bool) -> Callable[[dict], None]:
    def change(m: dict) -> None:
        same = m.get("chunks") == len(plan.chunks)
        m.update({"format": MANIFEST_FORMAT, "fxtex_version": fxtex_version(), "scene": str(plan.scene_file),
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


def _creating(name: str) -> bool:
    """An entry a task creating OUT makes before its first manifest: the manifest's lock file, the
    manifest's temporary (``update_manifest(create=True)``)."""
    return name == LOCK_FILE or name.startswith(f".{MANIFEST_FILE}.tmp-")


def _listing(out: Path) -> tuple[list[str], dict | None]:
    """OUT's entries, then its manifest, read in this order; while OUT holds nothing but what a task
    creating it makes first (``_creating``, the lock file made in the last 30 s) and no manifest,
    read again for at most 5 s (another task of the array is writing its first manifest).

    The order is what makes it safe: a task creating OUT makes the lock file, then renames the
    manifest into place, and only then anything else. So when the entries hold anything else, the
    manifest read after them is there. Read the other way round, a manifest renamed into place
    between the two reads was missed while the entries already showed a folder that is not empty:
    a task of the array refused an OUT another had just created ("holds no fxtex manifest")."""
    for _ in range(100):
        try:
            names = os.listdir(out)
        except OSError as exc:
            raise OutputError(f"{out}: cannot read the output folder: {exc.strerror or exc}") from exc
        manifest = read_manifest(out)
        if manifest is not None or not names or not all(_creating(n) for n in names):
            return names, manifest
        try:
            if time.time() - (out / LOCK_FILE).stat().st_mtime >= 30:
                return names, manifest      # a run killed before its first manifest: nothing to wait for
        except OSError:
            pass                            # the lock file is gone (OUT replaced): read again
        time.sleep(0.05)
    return names, manifest


def _claim(out: Path, scene_file: Path, overwrite: bool, scene=None) -> tuple[str, dict | None]:
    """What OUT is: ("new", None) absent or an empty folder; ("resume", manifest) a farm OUT of this
    scene; ("replace", manifest or None) with ``overwrite``, an fxtex output (farm manifest or
    report.json) holding only fxtex's files. OutputError for anything else, and (when ``scene`` is
    given) for an OUT that is, contains or lies inside one of the scene's inputs (outdir.check_out).
    fxtex never deletes files it did not write: a folder holding any is refused, even with overwrite,
    except that a farm OUT of this scene is resumed around them."""
    if scene is not None:
        outdir.check_out(out, scene)
    if out.parent.is_dir():     # what killed runs left beside OUT (.OUT.tmp-*, .OUT.old-*)
        outdir.clean_leftovers(out.parent, base=out.name)
    if not (out.exists() or out.is_symlink()):
        return "new", None
    if not out.is_dir():
        raise OutputError(f"{out}: exists and is not a folder; fxtex never deletes files it did not write")
    names, manifest = _listing(out)
    same = manifest is not None and manifest.get("scene") == str(scene_file)
    if same and not overwrite:
        return "resume", manifest
    if manifest is None and all(_creating(n) for n in names):
        # empty, or only what a task creating OUT makes first (its manifest is merged in, under the lock)
        return "new", None
    what = ("holds no fxtex manifest" if manifest is None
            else "holds the farm manifest of another scene" + ("" if same else f" ({manifest.get('scene')})"))
    if same:
        what = "holds this scene's farm output"
    foreign = outdir.foreign_entries(out)
    if foreign or not outdir.is_fxtex_output(out):
        raise OutputError(f"{out}: output folder {what} and files fxtex did not write "
                          f"({outdir.describe(foreign) or 'and no fxtex report.json'}); fxtex never deletes files it did not write, even with "
                          "--overwrite: move them away or choose another output folder")
    if not overwrite:
        raise OutputError(f"{out}: output folder {what if manifest is not None else 'holds another fxtex bake'}; "
                          "pass --overwrite to replace it")
    return "replace", manifest
