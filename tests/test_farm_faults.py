"""The output folder under faults and misuse (issues 9.1, 9.5, 9.8, 10.4-10.7): fxtex never writes into
its inputs nor deletes what it did not write, a failed or interrupted run leaves nothing that claims to
be complete, a full disk is not retried, concurrent runs and merges of one OUT bake each chunk once,
and a Dask worker with several threads works."""
import errno
import hashlib
import importlib
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from fxtex import farm
from fxtex.cli.main import main
from fxtex.synth import SynthSpec, write_synthetic_scene

REPO = Path(__file__).resolve().parent.parent
ENV = dict(os.environ, PYTHONPATH=str(REPO))
#: trials of the concurrency tests (issue 10.4 asks for 10)
TRIALS = int(os.environ.get("FXTEX_FAULT_TRIALS", "10"))


@pytest.fixture(scope="module")
def scene_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("faults") / "scene"
    write_synthetic_scene(root, SynthSpec(n_buildings=4, width=320, height=240, photos_per_direction=1,
                                          supersample=1, gain_jitter=0.08, seed=5))
    return root


def snapshot(folder: Path) -> dict[str, str]:
    """Every file under ``folder`` -> sha256 of its bytes."""
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def fxtex(*args, timeout=300, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "fxtex", *map(str, args)], capture_output=True, text=True, env=ENV,
                          timeout=timeout, **kw)


def start(*args) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "fxtex", *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=ENV)


def dead_pid() -> int:
    p = subprocess.Popen(["true"])
    p.wait()
    return p.pid


def one_error_line(err: str) -> str:
    lines = [ln for ln in err.strip().splitlines() if ln.startswith("fxtex: error:")]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


# --------------------------------------------------------------------------- 9.1: the scene's inputs


@pytest.fixture
def scene_copy(scene_dir, tmp_path):
    s = tmp_path / "S"
    shutil.copytree(scene_dir, s)
    return s


@pytest.mark.parametrize("case", ["scene", "scene-overwrite", "parent-overwrite", "images", "symlink-overwrite",
                                  "chunk-scene-overwrite"])
def test_an_output_folder_on_the_scene_is_refused_and_every_input_stays(scene_copy, tmp_path, capsys, case):
    before = snapshot(tmp_path)
    args = {"scene": [str(scene_copy)], "scene-overwrite": [str(scene_copy), "--overwrite"],
            "parent-overwrite": [str(tmp_path), "--overwrite"],     # OUT contains the scene
            "images": [str(scene_copy / "images" / "out")],          # OUT inside an image folder
            "symlink-overwrite": [str(tmp_path / "link"), "--overwrite"],
            "chunk-scene-overwrite": [str(scene_copy), "--overwrite", "--chunk", "1/2"]}[case]
    if case.startswith("symlink"):
        (tmp_path / "link").symlink_to(scene_copy)
        before = snapshot(tmp_path)
    assert main(["bake", str(scene_copy), "-o", *args]) == 2
    line = one_error_line(capsys.readouterr().err)
    assert "scene folder" in line
    assert snapshot(tmp_path) == before         # every photo, the model, calibration, exterior: untouched
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_merge_refuses_an_output_folder_that_is_the_scene(scene_copy, tmp_path, capsys):
    (scene_copy / "manifest.json").write_text(json.dumps({"format": farm.MANIFEST_FORMAT, "scene": str(
        (scene_copy / "scene.toml").resolve()), "chunks": 1, "settings": {}, "entries": {}}))
    before = snapshot(scene_copy)
    assert main(["merge", str(scene_copy)]) == 2
    assert "scene" in one_error_line(capsys.readouterr().err)
    assert snapshot(scene_copy) == before


def test_overwrite_never_deletes_a_folder_fxtex_did_not_write(scene_dir, tmp_path, capsys):
    out = tmp_path / "out"
    (out / "sub").mkdir(parents=True)
    (out / "thesis.tex").write_text("years of work")
    (out / "sub" / "data.bin").write_bytes(b"\0" * 100)
    before = snapshot(tmp_path)
    for extra in ([], ["--chunk", "1/2"]):
        assert main(["bake", str(scene_dir), "-o", str(out), "--overwrite", *extra]) == 2
        line = one_error_line(capsys.readouterr().err)
        assert "did not write" in line and "thesis.tex" in line
        assert snapshot(tmp_path) == before and sorted(os.listdir(tmp_path)) == ["out"]


def test_overwrite_replaces_only_what_fxtex_wrote(scene_dir, tmp_path):
    out = tmp_path / "out"
    assert main(["bake", str(scene_dir), "-o", str(out), "--no-balance"]) == 0
    assert set(json.loads((out / "manifest.json").read_text())["files"]) >= {"model.obj", "model.glb", "report.json"}
    assert main(["bake", str(scene_dir), "-o", str(out), "--no-balance", "--overwrite"]) == 0
    assert sorted(os.listdir(tmp_path)) == ["out"]      # no partial, no set-aside copy left
    (out / "notes.txt").write_text("mine")               # the user's file in an fxtex OUT:
    assert main(["bake", str(scene_dir), "-o", str(out), "--no-balance"]) == 0       # resumed around it
    assert main(["bake", str(scene_dir), "-o", str(out), "--no-balance", "--overwrite"]) == 2
    assert (out / "notes.txt").read_text() == "mine" and (out / "model.obj").is_file()


# --------------------------------------------------------------------------- 9.5: an unwritable OUT


@pytest.mark.parametrize("out", ["/proc/fxtex-out", "/dev/null/out"])
def test_an_unwritable_output_folder_is_one_line_and_exit_2(scene_dir, capsys, out):
    assert main(["bake", str(scene_dir), "-o", out]) == 2
    assert out.split("/")[1] in one_error_line(capsys.readouterr().err)
    assert not os.path.exists(out)
    assert main(["bake", str(scene_dir), "-o", out, "--chunk", "1/2"]) == 2
    one_error_line(capsys.readouterr().err)


# --------------------------------------------------------------------------- 9.8 / 10.7: what a run leaves


def test_a_new_output_folder_appears_only_when_complete_and_ctrl_c_leaves_nothing(scene_dir, tmp_path):
    out = tmp_path / "out"
    partial = tmp_path / ".out.fxtex-partial"
    proc = start("bake", scene_dir, "-o", out, "--chunks", "1")
    try:
        deadline = time.monotonic() + 120
        while not (partial / "manifest.json").exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
        assert proc.poll() is None and not out.exists()         # under way: OUT does not exist yet
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    assert proc.returncode == 130 and "Traceback" not in err, err
    assert os.listdir(tmp_path) == []           # no OUT, no manifest, no lock, no empty chunks/, no partial


def test_a_failed_chunk_keeps_the_partial_folder_and_the_same_command_resumes(scene_dir, tmp_path, monkeypatch, capsys):
    real = farm.run.bake_chunk

    def flaky(plan, k, work, **kw):
        if k == 2:
            raise RuntimeError("node lost")
        return real(plan, k, work, **kw)

    out = tmp_path / "out"
    monkeypatch.setattr(farm.run, "bake_chunk", flaky)
    assert main(["bake", str(scene_dir), "-o", str(out), "--chunks", "2", "--no-balance"]) == 1
    err = capsys.readouterr().err
    assert "failed after 3 tries" in err and ".out.fxtex-partial" in err
    assert not out.exists() and set(farm.read_manifest(tmp_path / ".out.fxtex-partial")["entries"]) == {"1-of-2"}
    monkeypatch.setattr(farm.run, "bake_chunk", real)
    assert main(["bake", str(scene_dir), "-o", str(out), "--no-balance"]) == 0
    assert "chunk 1/2: up to date, skipped" in capsys.readouterr().err
    assert sorted(os.listdir(tmp_path)) == ["out"] and (out / "report.json").is_file()


def test_leftovers_of_killed_runs_and_merges_are_removed_by_the_next_run(scene_dir, tmp_path):
    out = tmp_path / "out"
    assert main(["bake", str(scene_dir), "-o", str(out), "--no-balance"]) == 0
    host, gone, alive = socket.gethostname(), dead_pid(), os.getppid()     # getpid() is this very run: "mine"
    leftovers = [out / f".merge.tmp-{host}-{gone}", tmp_path / f".out.tmp-{host}-{gone}", tmp_path / f".out.tmp-{gone}",
                 out / "chunks" / f".1-of-1.tmp-{host}-{gone}"]
    for p in leftovers:
        p.mkdir()
        (p / "atlas_0.png").write_bytes(b"half")
    aside = tmp_path / f".out.old-{host}-{gone}"        # a killed --overwrite's set-aside OUT
    aside.mkdir()
    (aside / "model.obj").write_text("old")
    live = out / f".merge.tmp-{host}-{alive}"          # a merge that is still running: kept
    live.mkdir()
    assert main(["bake", str(scene_dir), "-o", str(out), "--no-balance"]) == 0
    assert main(["merge", str(out)]) == 0
    assert not [p for p in leftovers + [aside] if p.exists()]
    assert live.is_dir()
    live.rmdir()


# --------------------------------------------------------------------------- 10.5: a full disk


def test_a_full_disk_is_not_retried_names_the_file_and_leaves_nothing(scene_dir, tmp_path, monkeypatch, capsys):
    tries = []

    def full(path, **arrays):
        tries.append(path)
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(np, "savez", full)      # chunk textures.npz: stored (issue 14.5)
    out = tmp_path / "out"
    assert main(["bake", str(scene_dir), "-o", str(out), "--chunks", "2", "--no-balance"]) == 1
    line = one_error_line(capsys.readouterr().err)
    assert "No space left on device" in line and "chunks" in line and "MB free" in line
    assert len(tries) == 1                      # not retried, and the other chunk not started
    assert os.listdir(tmp_path) == []           # nothing finished: nothing left


def test_a_full_disk_at_the_merge_keeps_the_chunks_and_claims_nothing(scene_dir, tmp_path, monkeypatch, capsys):
    merge_module = importlib.import_module("fxtex.farm.merge")   # the package exports merge(), the function

    def full(rgba):
        raise OSError(errno.ENOSPC, "No space left on device")

    out = tmp_path / "out"
    monkeypatch.setattr(merge_module, "png_bytes", full)
    assert main(["bake", str(scene_dir), "-o", str(out), "--chunks", "2", "--no-balance"]) == 1
    err = capsys.readouterr().err
    assert "No space left on device" in one_error_line(err) and "kept in" in err
    assert not out.exists()                                 # nothing claims to be complete
    partial = tmp_path / ".out.fxtex-partial"
    assert not list(partial.glob(".merge.tmp-*")) and not (partial / "report.json").exists()
    monkeypatch.undo()
    assert main(["bake", str(scene_dir), "-o", str(out), "--chunks", "2", "--no-balance"]) == 0   # space freed
    assert "chunk 2/2: up to date, skipped" in capsys.readouterr().err
    assert sorted(os.listdir(tmp_path)) == ["out"]


@pytest.fixture
def tiny_disk(tmp_path):
    """A 1 MiB tmpfs (needs root; skipped otherwise)."""
    mnt = tmp_path / "disk"
    mnt.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(mnt)], capture_output=True).returncode:
        pytest.skip("cannot mount a tmpfs here (needs root)")
    yield mnt
    subprocess.run(["umount", "-l", str(mnt)], capture_output=True)


@pytest.mark.parametrize("balance", [False, True])
def test_a_real_full_disk_is_one_line_exit_1_and_nothing_complete(scene_dir, tiny_disk, balance):
    run = fxtex("bake", scene_dir, "-o", tiny_disk / "out", "--chunks", "2", *([] if balance else ["--no-balance"]))
    assert run.returncode == 1, run.stderr[-2000:]
    assert "No space left on device" in one_error_line(run.stderr)
    assert not (tiny_disk / "out").exists()


# --------------------------------------------------------------------------- 10.4: concurrent runs


def baked_lines(err: str) -> list[str]:
    return re.findall(r"chunk (\d+/\d+): baked \d+ facades", err)


@pytest.mark.parametrize("existing", [False, True], ids=["new-out", "resumed-out"])
def test_two_bakes_at_once_bake_every_chunk_once(scene_dir, tmp_path, existing):
    reference = tmp_path / "ref"
    assert fxtex("bake", scene_dir, "-o", reference, "--chunks", "3").returncode == 0
    for trial in range(TRIALS if not existing else max(1, TRIALS // 3)):     # the new OUT is the harder case
        out = tmp_path / f"out{trial}"
        if existing:    # a farm OUT of an earlier setting: both runs resume it and re-bake every chunk
            assert main(["bake", str(scene_dir), "-o", str(out), "--chunks", "3", "--texel-size", "0.45"]) == 0
        procs = [start("bake", scene_dir, "-o", out, "--chunks", "3") for _ in range(2)]
        errs = [p.communicate(timeout=300)[1] for p in procs]
        for p, err in zip(procs, errs):
            assert p.returncode == 0 and "Traceback" not in err, err
        baked = sorted(b for err in errs for b in baked_lines(err))
        assert baked == ["1/3", "2/3", "3/3"], errs         # each chunk baked once between the two
        for name in ["model.obj", "model.glb", "atlas_0.png"]:
            assert (out / name).read_bytes() == (reference / name).read_bytes()
        assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(".")) == []
        shutil.rmtree(out)


def test_two_merges_at_once_give_one_complete_output(scene_dir, tmp_path):
    out = tmp_path / "out"
    for k in (1, 2):
        assert main(["bake", str(scene_dir), "-o", str(out), "--chunk", f"{k}/2", "--no-balance"]) == 0
    assert main(["merge", str(out)]) == 0
    reference = {n: (out / n).read_bytes() for n in ("model.obj", "model.glb", "atlas_0.png")}
    for trial in range(TRIALS):
        m = json.loads((out / "manifest.json").read_text())
        m["merged"] = None          # as after a re-bake: both merges have work to do
        (out / "manifest.json").write_text(json.dumps(m))
        procs = [start("merge", out) for _ in range(2)]
        errs = [p.communicate(timeout=300)[1] for p in procs]
        for p, err in zip(procs, errs):
            assert p.returncode == 0 and "Traceback" not in err, err
        assert sum("merge: up to date" in e for e in errs) == 1, errs
        assert {n: (out / n).read_bytes() for n in reference} == reference
        assert not list(out.glob(".merge.tmp-*"))


def test_a_claim_of_a_dead_process_is_taken_over(tmp_path):
    from fxtex.farm import manifest

    (tmp_path / manifest.LOCKS_DIR).mkdir()
    lock = tmp_path / manifest.LOCKS_DIR / "bake-1-of-2.lock"
    lock.write_text(json.dumps({"host": socket.gethostname(), "pid": dead_pid()}))
    assert manifest.claim(tmp_path, "bake-1-of-2") is None          # taken over
    assert json.loads(lock.read_text())["pid"] == os.getpid()
    other = tmp_path / manifest.LOCKS_DIR / "bake-2-of-2.lock"
    other.write_text(json.dumps({"host": socket.gethostname(), "pid": os.getppid()}))      # alive
    assert manifest.claim(tmp_path, "bake-2-of-2")["pid"] == os.getppid()
    manifest.release(tmp_path, "bake-1-of-2")
    assert not lock.exists() and other.exists()


@pytest.mark.parametrize("seen", ["empty folder", "lock file only"])
def test_a_chunk_task_looking_at_out_while_another_task_creates_it_joins_it(tmp_path, monkeypatch, seen):
    """Issue 10.2, an array job's tasks start at once: task B looks at OUT while task A creates it
    (A: mkdir, the manifest's lock file, its manifest renamed into place). The ordering is pinned:
    A's manifest appears right after B's first read of it. Before, B read the manifest first, then
    saw a folder no longer empty and refused OUT ("holds no fxtex manifest"): that task died
    without writing its statistics while the others waited for them."""
    from fxtex.farm import manifest
    from fxtex.farm.plan import MANIFEST_FORMAT

    out, scene_file = tmp_path / "out", tmp_path / "city" / "scene.toml"
    out.mkdir()
    if seen == "lock file only":
        (out / manifest.LOCK_FILE).touch()
    read, calls = manifest.read_manifest, []

    def read_then_task_a_writes_its_manifest(folder):
        m = read(folder)
        if not calls:           # task A, between B's reads: its lock file and manifest
            (out / manifest.LOCK_FILE).touch()
            (out / manifest.MANIFEST_FILE).write_text(json.dumps({"format": MANIFEST_FORMAT, "scene": str(scene_file),
                                                                   "chunks": 3}))
        calls.append(m)
        return m

    monkeypatch.setattr(manifest, "read_manifest", read_then_task_a_writes_its_manifest)
    state, m = manifest._claim(out, scene_file, overwrite=False)
    assert (state, (m or {}).get("chunks")) in {("new", None), ("resume", 3)}
    if seen == "lock file only":
        assert (state, m["chunks"]) == ("resume", 3)        # it waited for A's manifest


def test_an_out_holding_only_a_killed_runs_manifest_lock_is_new(tmp_path):
    """A run killed between creating OUT's manifest lock and its first manifest leaves OUT with
    nothing but .manifest.lock: the next run takes OUT as new (it refused it before)."""
    from fxtex.farm import manifest

    out = tmp_path / "out"
    out.mkdir()
    (out / manifest.LOCK_FILE).touch()
    os.utime(out / manifest.LOCK_FILE, (time.time() - 60,) * 2)
    assert manifest._claim(out, tmp_path / "scene.toml", overwrite=False) == ("new", None)


def test_a_chunk_task_waits_while_another_live_process_bakes_its_chunk(scene_dir, tmp_path, capsys):
    """A `--chunk K/N` task whose chunk another live process has claimed (a whole `fxtex bake` of
    the same OUT, a requeued task) waits for it instead of baking the same chunk at once (bake_chunk
    removes the chunk's temporaries it finds: they would be the live one's)."""
    from fxtex.farm import manifest

    out = tmp_path / "out"
    assert main(["bake", str(scene_dir), "-o", str(out), "--no-balance", "--chunk", "2/2"]) == 0
    holder = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(2)"])
    threading.Thread(target=holder.wait, daemon=True).start()      # reaped when it ends (a zombie's pid is alive)
    (out / manifest.LOCKS_DIR / "bake-1-of-2.lock").write_text(json.dumps({"host": socket.gethostname(),
                                                                            "pid": holder.pid}))
    capsys.readouterr()
    t0 = time.monotonic()
    assert main(["bake", str(scene_dir), "-o", str(out), "--no-balance", "--chunk", "1/2"]) == 0
    assert holder.poll() is not None, "baked while the holder was alive"
    assert f"baked by another run ({socket.gethostname()}:{holder.pid}); waiting for it" in capsys.readouterr().err
    assert time.monotonic() - t0 >= 1.0
    assert (out / "chunks" / "1-of-2" / "textures.npz").is_file()
    assert not list((out / manifest.LOCKS_DIR).glob("bake-*.lock"))        # released


# --------------------------------------------------------------------------- 10.6: a default dask worker


def test_a_dask_worker_with_its_default_threads_bakes(scene_dir, tmp_path):
    pytest.importorskip("distributed")
    bindir = Path(sys.executable).parent
    dask_cli = [str(bindir / "dask")] if (bindir / "dask").exists() else [sys.executable, "-m", "dask"]
    sched_file = tmp_path / "scheduler.json"
    logs = [open(tmp_path / f"{n}.log", "w") for n in ("scheduler", "worker")]
    procs = [subprocess.Popen(dask_cli + ["scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                          "--scheduler-file", str(sched_file)], env=ENV, stdout=logs[0],
                              stderr=subprocess.STDOUT, cwd=tmp_path)]
    try:
        deadline = time.monotonic() + 60
        while not sched_file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        procs.append(subprocess.Popen(dask_cli + ["worker", address, "--no-dashboard"], env=ENV, stdout=logs[1],
                                      stderr=subprocess.STDOUT, cwd=tmp_path))
        from distributed import Client

        with Client(address, timeout=60) as client:
            client.wait_for_workers(1, timeout=60)
            threads = sum(w["nthreads"] for w in client.scheduler_info()["workers"].values())
        if threads < 2:
            pytest.skip("this machine's default dask worker has one thread")
        out = tmp_path / "out"
        run = fxtex("bake", scene_dir, "-o", out, "--scheduler", address, timeout=240)
        assert run.returncode == 0, run.stderr[-3000:]
        assert "cannot create buffer" not in run.stderr
        n = farm.read_manifest(out)["chunks"]
        assert n == threads and len(baked_lines(run.stderr)) == n
        reference = tmp_path / "ref"
        assert fxtex("bake", scene_dir, "-o", reference, "--chunks", n).returncode == 0
        for name in ["model.obj", "model.glb", "atlas_0.png"]:
            assert (out / name).read_bytes() == (reference / name).read_bytes()
        for f in logs:
            f.flush()
        assert "take turns on one of them" in (tmp_path / "worker.log").read_text()
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in reversed(procs):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
        for f in logs:
            f.close()


def test_a_killed_worker_is_reported_with_the_true_number_of_tries(scene_dir, tmp_path):
    """A worker that dies on its first try (allowed-failures 0): 'failed after 1 try', not the retry setting's 3."""
    dask = pytest.importorskip("dask")
    distributed = pytest.importorskip("distributed")
    from fxtex.farm.dask_runner import _bake_on_dask

    plan = farm.plan_bake(scene_dir, n_chunks=1)
    work = tmp_path / "work"
    (work / ".locks").mkdir(parents=True)
    said = []
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        cluster = distributed.LocalCluster(n_workers=1, processes=True, threads_per_worker=1, dashboard_address=":0")
    try:
        with distributed.Client(cluster) as client:
            def die_on_bake():
                import fxtex.farm.dask_runner as runner
                runner._run_task = lambda spec: os._exit(1)

            client.run(die_on_bake)
            summary = farm.FarmSummary(work, 1)
            _bake_on_dask(client, plan, [1], work, "64MB", summary, said.append)
    finally:
        cluster.close()
    assert [name for name, _ in summary.failed] == ["1-of-1"]
    assert any("chunk 1/1: failed after 1 try: KilledWorker" in s for s in said), said
