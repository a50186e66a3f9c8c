"""The render farm's output does not depend on how the city is cut (issue 10): one process, N
chunks, Dask workers and an array job of concurrent ``--chunk K/N`` tasks give the same bytes; a
chunk that went without a photo is not taken for current once the photo is back; a chunked run
with colour balance resamples every photo once."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fxtex import farm
from fxtex.cli.main import main
from fxtex.settings import BakeSettings
from fxtex.stages import trim
from fxtex.stages.resample import STATUS_OCCLUDED, STATUS_USABLE
from fxtex.synth import SynthSpec, write_synthetic_scene

REPO = Path(__file__).resolve().parent.parent
#: the files that must be byte-identical (report.json holds timings)
MODEL_FILES = ("model.obj", "model.mtl", "model.glb")


@pytest.fixture(scope="module")
def city(tmp_path_factory):
    """9 buildings, 12 photos: the smallest synthetic city found where chunking changed a texture
    (before the fix: facade 63 at N = 2 and 3, a trim decision on a slave photo)."""
    root = tmp_path_factory.mktemp("identity") / "city"
    write_synthetic_scene(root, SynthSpec(n_buildings=9, width=640, height=480, photos_per_direction=3,
                                          supersample=1, gain_jitter=0.08, seed=1))
    return root


@pytest.fixture(scope="module")
def single(city, tmp_path_factory):
    """`fxtex bake CITY -o OUT --chunks 1`, colour balance on."""
    out = tmp_path_factory.mktemp("single") / "out"
    assert main(["bake", str(city), "-o", str(out), "--chunks", "1"]) == 0
    return out


def model_files(out: Path) -> dict[str, bytes]:
    names = list(MODEL_FILES) + sorted(p.name for p in out.glob("atlas_*.png"))
    return {n: (out / n).read_bytes() for n in names}


def assert_same_output(a: Path, b: Path) -> None:
    fa, fb = model_files(a), model_files(b)
    assert sorted(fa) == sorted(fb) and any(n.startswith("atlas_") for n in fa)
    for name in fa:
        assert fa[name] == fb[name], f"{name} differs between {a.name} and {b.name}"
    ra, rb = (json.loads((d / "report.json").read_text()) for d in (a, b))
    assert ra["totals"] == rb["totals"] and ra["facades"] == rb["facades"]


def run_cli(*args, **kw) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(REPO))
    return subprocess.run([sys.executable, "-m", "fxtex", *map(str, args)], capture_output=True, text=True, env=env,
                          timeout=600, **kw)


def _sample(h: int, w: int, seed: int) -> np.ndarray:
    """A textured sample with round occluded blobs: outward directions at every angle."""
    r = np.random.default_rng(seed)
    y, x = np.mgrid[:h, :w]
    rgba = np.empty((h, w, 4), np.uint8)
    rgba[..., :3] = np.clip(120 + 40 * np.sin(x / 3.0 + seed) * np.cos(y / 4.0) + r.normal(0, 12, (h, w)),
                            0, 255)[..., None].astype(np.uint8)
    rgba[..., 3] = STATUS_USABLE
    occ = np.zeros((h, w), bool)
    for cy, cx, rad in zip(r.uniform(0, h, 40), r.uniform(0, w, 40), r.uniform(3, 12, 40)):
        occ |= np.hypot(y - cy, x - cx) < rad
    occ[0, 0] = occ[-1, -1] = True      # the crop is the whole sample
    rgba[occ, 3] = STATUS_OCCLUDED
    return rgba


def test_trim_does_not_depend_on_where_a_sample_lies_on_the_canvas(gl):
    """The cause of issue 10's point 1: the trim pass took its profiles' bilinear taps at canvas
    coordinates p + j g in float32, so the fraction was rounded by the tile's place on the canvas
    (x ~ 1100 here: 1.2e-4 texel), i.e. by the other samples batched with it — a chunk batches
    fewer. Each sample alone (at x = 0) and packed right of a 1100-texel one must agree exactly."""
    settings = BakeSettings()
    h = 120
    targets = [_sample(h, 900, 100 + i) for i in range(4)]
    alone = [trim.trim_masks(gl, [t], [np.ones((h, 900), bool)], settings)[0] for t in targets]
    # equal heights, so the packing keeps the given order: (wide, target) on every shelf
    pairs = [a for i, t in enumerate(targets) for a in (_sample(h, 1100, i), t)]
    packed = trim.trim_masks(gl, pairs, [np.ones(a.shape[:2], bool) for a in pairs], settings)[1::2]
    assert sum(int(a.sum()) for a in alone) > 10000
    for i, (a, p) in enumerate(zip(alone, packed)):
        assert np.array_equal(a, p), f"sample {i}: {int((a != p).sum())} trim decisions depend on the canvas place"


@pytest.mark.parametrize("balance", [True, False], ids=["balance", "no-balance"])
def test_one_two_four_chunks_and_two_dask_workers_give_the_same_bytes(city, single, tmp_path, balance):
    flags = [] if balance else ["--no-balance"]
    one = single if balance else tmp_path / "n1"
    if not balance:
        assert main(["bake", str(city), "-o", str(one), "--chunks", "1", *flags]) == 0
    for n in (2, 4):
        out = tmp_path / f"n{n}"
        assert main(["bake", str(city), "-o", str(out), "--chunks", str(n), *flags]) == 0
        assert len(list((out / "chunks").glob(f"*-of-{n}"))) == n
        assert_same_output(one, out)
    dask = tmp_path / "dask"
    run = run_cli("bake", city, "-o", dask, "--workers", "2", *flags)
    assert run.returncode == 0, run.stderr[-3000:]
    assert "chunk 2/2: baked" in run.stderr
    assert_same_output(one, dask)


def test_a_chunked_balanced_run_resamples_every_photo_once(city, single, tmp_path, monkeypatch):
    """Phase 1 (colour statistics) keeps what it resampled, phase 2 bakes from it, and phase 1
    measures the four chunks in one bake (test_farm_grouped): every photo is resampled once,
    not once per chunk that it sees (nor twice that, as before phase 2 used phase 1's samples),
    and the output is the single run's."""
    from fxtex import pipeline

    resampled = []
    real = pipeline.resample_photos

    def counting(gl, scene, settings, photos, *args, **kw):
        resampled.extend(p.id for p in photos)
        return real(gl, scene, settings, photos, *args, **kw)

    monkeypatch.setattr(pipeline, "resample_photos", counting)
    four = tmp_path / "four"
    assert main(["bake", str(city), "-o", str(four), "--chunks", "4"]) == 0
    plan = farm.plan_bake(city, None, 4)
    assert sorted(resampled) == sorted({p for photos in plan.chunk_photos for p in photos})   # once each
    assert not list((four / "balance").glob("*.samples"))        # removed once each chunk was written
    assert_same_output(single, four)


def test_a_photo_missing_during_the_bake_and_put_back_is_baked_on_the_next_run(city, single, tmp_path, monkeypatch,
                                                                              capsys):
    """Issue 10 point 3: the photo is there when the run plans (so its size and mtime are in the
    chunk's hash) but gone when the bake reaches it: exit 3. Put back (same size and mtime), the
    same command must re-bake the chunk — not "up to date, skipped" — and the output has it."""
    from fxtex import pipeline

    out = tmp_path / "out"
    served = {p["id"]: p["facades_served"] for p in json.loads((single / "report.json").read_text())["photos"]}
    victim = max(served, key=served.get)
    image = next((city / "images").glob(f"{victim}.*"))
    aside = tmp_path / image.name
    real = pipeline.resample_photos

    def moving(*args, **kw):        # after the plan, before any photo is decoded
        os.rename(image, aside)
        return real(*args, **kw)

    monkeypatch.setattr(pipeline, "resample_photos", moving)
    try:
        assert main(["bake", str(city), "-o", str(out), "--chunks", "1"]) == 3
    finally:
        monkeypatch.setattr(pipeline, "resample_photos", real)
        if aside.exists():
            os.rename(aside, image)
    report = json.loads((out / "report.json").read_text())
    assert [s["photo"] for s in report["skipped"]] == [victim]
    capsys.readouterr()
    assert main(["bake", str(city), "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "up to date, skipped" not in err
    assert json.loads((out / "report.json").read_text())["skipped"] == []
    assert_same_output(single, out)
    capsys.readouterr()
    assert main(["bake", str(city), "-o", str(out)]) == 0     # and now it is current
    assert "up to date, skipped" in capsys.readouterr().err


def test_an_array_job_of_concurrent_chunk_tasks_then_merge_needs_no_rerun(city, single, tmp_path):
    """Issue 10 point 2, as `sbatch --array=1-3` then a dependent merge job: three `--chunk K/3`
    processes started at once, colour balance on. Each writes its statistics, waits for the
    others' on the shared folder, solves the city's gains and bakes: all exit 0 with their chunk
    baked, and `fxtex merge` gives the single run's bytes."""
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=str(REPO))
    # --stats-wait bounds the test should a task fail (the others would wait the default 1800 s)
    procs = [subprocess.Popen([sys.executable, "-m", "fxtex", "bake", str(city), "-o", str(out), "--chunk", f"{k}/3",
                               "--stats-wait", "300"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env) for k in (1, 2, 3)]
    runs = [(*p.communicate(timeout=600), p.returncode) for p in procs]
    runs = [(rc, o, e) for o, e, rc in runs]
    for rc, _, err in runs:
        assert rc == 0, err[-3000:]
    for k, (rc, _, err) in enumerate(runs, 1):
        assert "left to `fxtex merge" not in err, err[-3000:]
        assert (out / "chunks" / f"{k}-of-3" / "textures.npz").is_file()
    assert any("waiting for the colour statistics" in err for _, _, err in runs)
    merge = run_cli("merge", out)
    assert merge.returncode == 0, merge.stderr[-3000:]
    assert "baked" not in merge.stderr          # nothing was left to the merge
    assert_same_output(single, out)
