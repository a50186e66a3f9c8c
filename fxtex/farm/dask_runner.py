"""Render farm on Dask: the chunks as tasks of a local cluster (--workers N) or of a running one (--scheduler).

Takes a Plan, the stale chunk indices and the work folder (at the same path on every worker).
Gives the chunks written by the workers into the work folder, their summaries recorded in the
manifest and in the FarmSummary. Dask is an optional dependency ("fxtex[farm]"): imported only
when a Dask run starts.
"""
from __future__ import annotations

import dataclasses
import json
import logging
import os
import socket
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from ..errors import FxtexError, GLError, OutputError, SceneError, WriteError, is_permanent, permanent_error
from ..settings import BakeSettings
from .cache import PhotoCache, parse_bytes
from .chunks import BALANCE_DIR, CHUNK_DIR, CHUNK_RETRIES, bake_chunk, chunk_stats
from .manifest import LOCKS_DIR, _record_chunk, update_manifest
from .plan import Plan, Say, load_scene_lenient, plan_bake
from .registration import stored_scene
from .summary import FarmSummary

log = logging.getLogger(__name__)


def _dask():
    try:
        import dask  # optional dependency: fxtex[farm]
        import distributed  # optional dependency: fxtex[farm]
    except ImportError as exc:
        raise FxtexError(f'--workers and --scheduler need Dask ({exc.name} is not installed): '
                         'pip install "fxtex[farm]"') from None
    return dask, distributed


def _dask_client(workers: int | None, scheduler: str | None, say: Say):
    """A Dask client of the cluster at ``scheduler``, or of a new local cluster of ``workers``
    processes with one thread each (one task, one GL context per process). A task whose worker
    dies is tried CHUNK_RETRIES more times (the local scheduler's allowed-failures)."""
    dask, distributed = _dask()
    cluster = None
    if scheduler:
        client = distributed.Client(scheduler)
    else:
        with dask.config.set({"distributed.scheduler.allowed-failures": CHUNK_RETRIES}):
            cluster = distributed.LocalCluster(n_workers=int(workers), processes=True, threads_per_worker=1,
                                               dashboard_address=":0")
        client = distributed.Client(cluster)
    say(f"dask: {len(client.scheduler_info()['workers'])} workers at {client.scheduler.address}, "
        f"dashboard {client.dashboard_link}")
    return client, cluster


def _close_client(client, cluster) -> None:
    client.close()
    if cluster is not None:     # the local cluster this run started
        cluster.close()


def _bake_on_dask(client, plan: Plan, stale: list[int], work: Path, cache_bytes, summary: "FarmSummary",
                  say: Say, phase: str = "bake") -> None:
    """The stale chunks as Dask tasks: each worker process loads the scene, keeps one GL context
    and one photo cache across its tasks and writes its chunks into ``work`` itself; only small
    summaries travel back. A task that raises is retried CHUNK_RETRIES times, except for a permanent error (full disk,
    no permission, bad input), which stops the run at once."""
    _, distributed = _dask()
    spec = {"scene": str(plan.scene_file), "settings": dataclasses.asdict(plan.settings), "n": len(plan.chunks),
            "facades": plan.facade_filter, "photos": plan.photo_filter, "work": str(Path(work).resolve()),
            "cache_bytes": cache_bytes, "phase": phase,
            "gains": None if plan.gains is None or phase == "stats" else plan.gains.tolist()}
    futures = {}
    for k in stale:
        digest = plan.hashes[k - 1] if phase == "stats" else plan.digest(k)
        _tries_file(work, phase, plan.chunks[k - 1].name).unlink(missing_ok=True)
        f = client.submit(_chunk_task, dict(spec, k=k, hash=digest), retries=CHUNK_RETRIES,
                          pure=False, key=f"fxtex-{phase}-{k}-of-{len(plan.chunks)}-{digest[:12]}")
        futures[f] = plan.chunks[k - 1]
    for f in distributed.as_completed(list(futures)):
        chunk = futures[f]
        if f.status == "finished" and f.result().get("permanent"):     # not retried: stop the run
            client.cancel(list(futures))
            s = f.result()
            raise {"SceneError": SceneError, "WriteError": WriteError, "OutputError": OutputError}.get(
                s["error_type"], FxtexError)(s["message"])
        if f.status == "finished" and phase == "stats":
            s = f.result()
            summary.add_skipped(s)
            say(f"chunk {chunk.label}: colour statistics ({s['rows']} overlaps) in {s['seconds']:.1f} s "
                f"({s.get('worker', '?')})")
        elif f.status == "finished":
            s = f.result()
            update_manifest(work, _record_chunk(s))
            summary.baked.append(s["chunk"])
            summary.add(s)
            say(f"chunk {chunk.label}: baked {s['facades']} facades from {s['photos']} photos in "
                f"{s['seconds']:.1f} s ({s.get('worker', '?')})")
        else:
            exc = f.exception()
            summary.failed.append((chunk.name, f"{type(exc).__name__}: {exc}"))
            n = _tries(work, phase, chunk.name)     # the starts the workers recorded, not the retry setting
            tries = f"after {n} tr{'y' if n == 1 else 'ies'}" if n else "before it started"
            say(f"chunk {chunk.label}: failed {tries}: {type(exc).__name__}: {exc}")


def _tries_file(work, phase: str, name: str) -> Path:
    return Path(work) / LOCKS_DIR / f"{phase}-{name}.tries"


def _tries(work, phase: str, name: str) -> int:
    try:
        return len(_tries_file(work, phase, name).read_text(encoding="utf-8").splitlines())
    except OSError:
        return 0


#: per worker process: the plan of the job it last ran and its photo cache
_WORKER: dict = {}
#: per worker process: the one thread that runs chunk tasks (its GL context is current there only)
_GL_POOL: ThreadPoolExecutor | None = None
_GL_POOL_LOCK = threading.Lock()


def _gl_thread() -> ThreadPoolExecutor:
    """The worker process's GL thread, started on first use. A process has one OpenGL context, and
    a context is current in one thread: a Dask worker with several threads would run chunk tasks in
    any of them ("cannot create buffer"); they take turns on this thread instead."""
    global _GL_POOL
    with _GL_POOL_LOCK:
        if _GL_POOL is None:
            _GL_POOL = ThreadPoolExecutor(max_workers=1, thread_name_prefix="fxtex-gl")
            try:
                from distributed import get_worker  # optional dependency: fxtex[farm]

                threads = int(get_worker().state.nthreads)
            except Exception:       # noqa: BLE001 - not in a worker, or another distributed version
                threads = 1
            if threads > 1:
                log.warning("this Dask worker has %d threads; fxtex chunk tasks take turns on one of them (a "
                            "process has one OpenGL context, usable from one thread): for chunks in parallel start "
                            "workers with --nthreads 1 and more processes (--nworkers N)", threads)
    return _GL_POOL


def _chunk_task(spec: dict) -> dict:
    """One Dask task: bake chunk spec["k"] into spec["work"] (runs in a worker process, on its GL
    thread). A permanent failure (full disk, no permission, bad input) comes back as
    {"permanent": True, "error_type", "message"} so that Dask does not retry it."""
    name = f"{spec['k']}-of-{spec['n']}"
    try:        # the driver reports the true number of tries from these lines
        with open(_tries_file(spec["work"], spec["phase"], name), "a", encoding="utf-8") as f:
            f.write(f"{socket.gethostname()}:{os.getpid()}\n")
    except OSError:
        pass
    try:
        return _gl_thread().submit(_run_task, spec).result()
    except Exception as exc:        # noqa: BLE001 - sorted into retried and not
        if is_permanent(exc) or (isinstance(exc, FxtexError) and not isinstance(exc, GLError)):
            err = permanent_error(exc, Path(spec["work"]) / (BALANCE_DIR if spec["phase"] == "stats" else CHUNK_DIR)
                                  ) if is_permanent(exc) else exc
            return {"permanent": True, "error_type": type(err).__name__, "message": str(err)}
        raise


def _run_task(spec: dict) -> dict:
    key = json.dumps({k: spec[k] for k in ("scene", "settings", "n", "facades", "photos")}, sort_keys=True)
    for fresh in (False, True):
        if fresh or _WORKER.get("key") != key:
            settings = BakeSettings(**spec["settings"])
            scene, skipped = load_scene_lenient(spec["scene"])
            scene = stored_scene(scene, settings, Path(spec["work"]))   # the driver's registration, not fitted again
            _WORKER["plan"] = plan_bake(spec["scene"], settings, spec["n"], facade_ids=spec["facades"],
                                        photo_ids=spec["photos"], scene=scene, load_skipped=skipped)
            _WORKER["key"] = key
        plan = _WORKER["plan"]
        plan.gains = None if spec.get("gains") is None else np.asarray(spec["gains"], np.float64)
        if (plan.hashes[spec["k"] - 1] if spec["phase"] == "stats" else plan.digest(spec["k"])) == spec["hash"]:
            break
    else:
        raise FxtexError(f"chunk {spec['k']}/{spec['n']}: the inputs changed while the run was going on")
    cache = _WORKER.get("cache")
    if cache is None or cache.budget != parse_bytes(spec["cache_bytes"]):
        cache = _WORKER["cache"] = PhotoCache(spec["cache_bytes"])
    if spec["phase"] == "stats":
        s = chunk_stats(plan, spec["k"], spec["work"], photo_cache=cache)
    else:
        s = bake_chunk(plan, spec["k"], spec["work"], photo_cache=cache, force=True)
    return dict(s, worker=f"{socket.gethostname()}:{os.getpid()}")
