"""The render farm (fxtex.farm): chunked, merged, Dask-distributed, resumable and fault-tolerant
bakes give the same output folder as one unchunked bake, bit for bit on the same renderer."""
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from fxtex import farm
from fxtex.cli.main import main
from fxtex.pipeline import bake
from fxtex.scene.load import load_scene
from fxtex.synth import SynthSpec, write_synthetic_scene

REPO = Path(__file__).resolve().parent.parent
#: the files that must be byte-identical (report.json holds timings)
MODEL_FILES = ("model.obj", "model.mtl", "model.glb")


@pytest.fixture(scope="module")
def scene_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("farm") / "scene"
    # per-photo colour gains, so that the balance pass (on by default) has something to solve
    write_synthetic_scene(root, SynthSpec(n_buildings=9, width=640, height=480, photos_per_direction=2,
                                          supersample=1, gain_jitter=0.08, seed=3))
    return root


@pytest.fixture(scope="module")
def unchunked(scene_dir, tmp_path_factory):
    """`fxtex bake SCENE -o OUT` (one chunk, through the farm)."""
    out = tmp_path_factory.mktemp("unchunked") / "out"
    assert main(["bake", str(scene_dir), "-o", str(out)]) == 0
    return out


def model_files(out: Path) -> dict[str, bytes]:
    names = list(MODEL_FILES) + sorted(p.name for p in out.glob("atlas_*.png"))
    return {n: (out / n).read_bytes() for n in names}


def assert_same_output(a: Path, b: Path) -> None:
    fa, fb = model_files(a), model_files(b)
    assert sorted(fa) == sorted(fb)
    assert any(n.startswith("atlas_") for n in fa)
    for name in fa:
        assert fa[name] == fb[name], f"{name} differs between {a} and {b}"
    ra, rb = (json.loads((d / "report.json").read_text()) for d in (a, b))
    assert ra["totals"] == rb["totals"]
    assert ra["facades"] == rb["facades"]


def run_cli(*args) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(REPO))
    return subprocess.run([sys.executable, "-m", "fxtex", *map(str, args)], capture_output=True, text=True, env=env,
                          timeout=300)


def test_unchunked_cli_bake_equals_the_api_bake(scene_dir, unchunked, tmp_path, gl):
    """The farm path is the plain bake: same pages, OBJ and GLB as pipeline.bake(out=...)."""
    api = tmp_path / "api"
    bake(load_scene(scene_dir), out=api, gl=gl)
    assert_same_output(unchunked, api)


def test_chunks_then_merge_equal_one_unchunked_run(scene_dir, unchunked, tmp_path, capsys):
    """With colour balance on, tasks run one after the other with no wait for the others' colour
    statistics (--stats-wait 0) leave their bake to the merge (the last one has them all and
    bakes); the merge bakes the others with the city's gains. (All at once: test_farm_identity.)"""
    out = tmp_path / "out"
    for k in (1, 2, 3):
        assert main(["bake", str(scene_dir), "-o", str(out), "--chunk", f"{k}/3", "--stats-wait", "0"]) == 0
    err = capsys.readouterr().err
    assert "chunk 1/3: no colour statistics of chunks 2/3, 3/3 after 0 s" in err
    assert not (out / "chunks" / "1-of-3").exists() and (out / "chunks" / "3-of-3" / "textures.npz").is_file()
    assert not (out / "model.obj").exists()
    assert main(["merge", str(out)]) == 0
    assert "merge: chunk 1/3 baked" in capsys.readouterr().err
    assert_same_output(unchunked, out)
    assert (out / "report.html").is_file()          # the QA page, from the merged report and pages
    report = json.loads((out / "report.json").read_text())
    assert report["chunks"]["n"] == 3 and all(n > 0 for n in report["chunks"]["facades"])
    capsys.readouterr()
    assert main(["bake", str(scene_dir), "-o", str(out), "--chunk", "2/3"]) == 0
    assert "chunk 2/3: up to date, skipped" in capsys.readouterr().err


def test_merge_refuses_an_incomplete_output(scene_dir, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["bake", str(scene_dir), "-o", str(out), "--chunk", "1/2", "--stats-wait", "0"]) == 0
    capsys.readouterr()
    assert main(["merge", str(out)]) == 2
    err = capsys.readouterr().err
    assert "cannot merge" in err and "chunk 2/2" in err and err.count("\n") == 1


def test_two_dask_workers_give_the_same_output(scene_dir, unchunked, tmp_path):
    out = tmp_path / "out"
    run = run_cli("bake", scene_dir, "-o", out, "--workers", "2")
    assert run.returncode == 0, run.stderr[-3000:]
    assert "dashboard http" in run.stderr and "chunk 1/2: baked" in run.stderr and "chunk 2/2: baked" in run.stderr
    assert_same_output(unchunked, out)
    assert len({e["facades"] for e in json.loads((out / "manifest.json").read_text())["entries"].values()}) >= 1


def test_a_run_killed_halfway_resumes_to_the_same_output(scene_dir, unchunked, tmp_path):
    out = tmp_path / "out"
    partial = tmp_path / ".out.fxtex-partial"
    env = dict(os.environ, PYTHONPATH=str(REPO))
    proc = subprocess.Popen([sys.executable, "-m", "fxtex", "bake", str(scene_dir), "-o", str(out), "--chunks", "3"],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            manifest = farm.read_manifest(partial) if (partial / "manifest.json").exists() else None
            if manifest and manifest.get("entries"):
                break
            time.sleep(0.005)
        assert proc.poll() is None, "the run finished before it could be killed"
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
    done = set(farm.read_manifest(partial)["entries"])
    assert done and not out.exists()                # a new OUT is built beside it, renamed when complete
    run = run_cli("bake", scene_dir, "-o", out)      # the same command, no extra flag
    assert run.returncode == 0, run.stderr[-3000:]
    for name in done:
        assert f"chunk {name.replace('-of-', '/')}: up to date, skipped" in run.stderr
    assert_same_output(unchunked, out)
    assert not [p for p in (out / "chunks").iterdir() if p.name.startswith(".")]   # no temporary left
    assert sorted(os.listdir(tmp_path)) == ["out"]


def test_a_corrupt_and_a_missing_photo_are_skipped_with_exit_3(scene_dir, tmp_path):
    scene = tmp_path / "scene"
    shutil.copytree(scene_dir, scene)
    images = sorted((scene / "images").glob("*.jpg"))
    corrupt, missing = images[1], images[4]
    data = corrupt.read_bytes()
    corrupt.write_bytes(data[: len(data) // 3])     # header intact, scan data cut off
    missing.unlink()
    out = tmp_path / "out"
    run = run_cli("bake", scene, "-o", out)
    assert run.returncode == 3, run.stderr[-3000:]
    assert str(corrupt) in run.stderr and missing.name in run.stderr
    report = json.loads((out / "report.json").read_text())
    skipped = {Path(s["file"]).name: s for s in report["skipped"]}
    assert set(skipped) == {corrupt.name, missing.name}
    assert "not found" in skipped[missing.name]["reason"]
    assert all(s["reason"] for s in report["skipped"])
    used = {p for e in report["facades"] for p in e["photos_used"]}
    assert corrupt.stem not in used and missing.stem not in used
    assert report["totals"]["coverage"] > 0.5       # the other photos filled in
    assert len(report["photos"]) == len(images) - 2


def test_an_unrelated_or_foreign_output_folder_is_refused(scene_dir, unchunked, tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("user data")
    assert main(["bake", str(scene_dir), "-o", str(out), "--chunk", "1/2"]) == 2
    assert "no fxtex manifest" in capsys.readouterr().err
    other = tmp_path / "other"
    shutil.copytree(unchunked, other)
    manifest = json.loads((other / "manifest.json").read_text())
    manifest["scene"] = "/somewhere/else/scene.toml"
    (other / "manifest.json").write_text(json.dumps(manifest))
    assert main(["bake", str(scene_dir), "-o", str(other)]) == 2
    assert "another scene" in capsys.readouterr().err
    assert (out / "keep.txt").read_text() == "user data"


def test_a_changed_setting_rebakes_and_an_unchanged_run_skips(scene_dir, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["bake", str(scene_dir), "-o", str(out), "--chunks", "2", "--texel-size", "0.3"]) == 0
    capsys.readouterr()
    assert main(["bake", str(scene_dir), "-o", str(out), "--texel-size", "0.3"]) == 0
    err = capsys.readouterr().err
    assert "chunk 1/2: up to date, skipped" in err and "chunk 2/2: up to date, skipped" in err
    assert "merge: up to date" in err
    assert main(["bake", str(scene_dir), "-o", str(out), "--texel-size", "0.35"]) == 0
    assert "up to date" not in capsys.readouterr().err
    assert json.loads((out / "report.json").read_text())["settings"]["texel_size"] == 0.35


def test_a_failing_chunk_is_retried_then_reported_and_the_others_complete(scene_dir, tmp_path, monkeypatch, capsys):
    real = farm.bake_chunk
    tries = []

    def flaky(plan, k, work, **kw):
        if k == 2:
            tries.append(k)
            raise RuntimeError("worker lost")
        return real(plan, k, work, **kw)

    monkeypatch.setattr(farm.run, "bake_chunk", flaky)     # _bake_here looks it up in fxtex.farm.run
    out = tmp_path / "out"
    assert main(["bake", str(scene_dir), "-o", str(out), "--chunks", "3", "--texel-size", "0.3"]) == 1
    err = capsys.readouterr().err
    assert len(tries) == farm.CHUNK_RETRIES + 1
    assert "chunk 2/3 failed" in err and "worker lost" in err
    assert set(farm.read_manifest(tmp_path / ".out.fxtex-partial")["entries"]) == {"1-of-3", "3-of-3"}
    assert not out.exists()         # a new OUT appears when complete; the finished chunks wait beside it
    monkeypatch.setattr(farm.run, "bake_chunk", real)
    assert main(["bake", str(scene_dir), "-o", str(out), "--texel-size", "0.3"]) == 0    # a rerun finishes the job
    assert "chunk 1/3: up to date, skipped" in capsys.readouterr().err


def test_partition_is_deterministic_and_keeps_buildings_whole(scene_dir):
    a = farm.plan_bake(scene_dir, n_chunks=3)
    b = farm.plan_bake(scene_dir, n_chunks=3)
    assert a.chunks == b.chunks and a.hashes == b.hashes and a.chunk_photos == b.chunk_photos
    building_of = {f.id: f.building for f in a.facades}
    baked = [fid for c in a.chunks for fid in c.facades]
    assert sorted(baked) == a.targets                                   # every facade exactly once
    owners = [{building_of[f] for f in c.facades} for c in a.chunks]
    assert all(not (owners[i] & owners[j]) for i in range(3) for j in range(i + 1, 3))   # whole buildings
    assert sorted(b for c in a.chunks for b in c.buildings) == list(range(len(a.scene.buildings)))
    texels = [c.texels for c in a.chunks]
    assert max(texels) < 2.5 * min(texels)                              # balanced (9 buildings)
    assert len(set(a.hashes)) == 3


def test_morton_keys_order_along_a_z_curve():
    keys = farm.morton_keys([(0, 0), (1, 0), (0, 1), (1, 1)])
    assert keys.tolist() == sorted(keys.tolist()) and keys[0] == 0 and keys[3] == (1 << 32) - 1
