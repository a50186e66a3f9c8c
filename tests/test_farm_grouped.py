"""Phase 1 of a chunked balanced run in one process measures its chunks in one bake (issue 10
point 8): each photo is decoded and uploaded once for all the chunks, not once per chunk that it
sees; every chunk's statistics, kept samples, photo reports and skipped photos are those its own
bake writes; the output is the single run's."""
import json
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from fxtex import farm
from fxtex.cli.main import main
from fxtex.farm import chunks
from fxtex.stages.resample import Resampler
from fxtex.synth import SynthSpec, write_synthetic_scene

from test_farm_identity import assert_same_output


@pytest.fixture(scope="module")
def city(tmp_path_factory):
    """test_farm_identity's city: 9 buildings, 12 photos, each photo sees all four chunks."""
    root = tmp_path_factory.mktemp("grouped") / "city"
    write_synthetic_scene(root, SynthSpec(n_buildings=9, width=640, height=480, photos_per_direction=3,
                                          supersample=1, gain_jitter=0.08, seed=1))
    return root


def _counting(monkeypatch):
    """Count Resampler.upload_photo calls and the photo ids phase 1's loaders are asked for."""
    uploads, loaded = [], []
    upload, get = Resampler.upload_photo, chunks.StampingLoader.get

    def counting_upload(self, image, *a, **kw):
        uploads.append(image.shape)
        return upload(self, image, *a, **kw)

    def counting_get(self, photo):
        loaded.append(photo.id)
        return get(self, photo)

    monkeypatch.setattr(Resampler, "upload_photo", counting_upload)
    monkeypatch.setattr(chunks.StampingLoader, "get", counting_get)
    return uploads, loaded


def test_a_four_chunk_run_decodes_and_uploads_each_photo_once(city, tmp_path, monkeypatch):
    uploads, loaded = _counting(monkeypatch)
    single = tmp_path / "single"
    assert main(["bake", str(city), "-o", str(single), "--chunks", "1"]) == 0
    n_single = len(uploads)
    uploads.clear()
    loaded.clear()
    four = tmp_path / "four"
    assert main(["bake", str(city), "-o", str(four), "--chunks", "4"]) == 0
    plan = farm.plan_bake(city, None, 4)
    assert sum(len(p) for p in plan.chunk_photos) > len(plan.scene.photos)     # photos serve several chunks
    assert sorted(loaded) == sorted(set(loaded))        # each photo decoded once (was once per chunk)
    assert len(uploads) == n_single                     # uploaded as often as by the single run
    assert not list((four / "balance").glob("*.samples"))
    assert_same_output(single, four)


def _files(work: Path, chunk) -> dict:
    """A chunk's phase-1 files, timings left out: the statistics' arrays, the kept samples' bytes
    and their samples.json."""
    with np.load(work / "balance" / f"{chunk.name}.npz") as z:
        out = {f"npz:{k}": z[k].tobytes() for k in z.files}
    kept = work / "balance" / f"{chunk.name}.samples"
    out["rgba"] = (kept / "rgba.npy").read_bytes()
    meta = json.loads((kept / "samples.json").read_text())
    meta.pop("timings")
    for p in meta["photos"]:
        p.pop("seconds")
    out.update({f"json:{k}": v for k, v in meta.items()})
    return out


@pytest.mark.parametrize("missing", [(), (0, 5)], ids=["all-photos", "two-photos-gone"])
def test_grouped_phase_1_writes_what_each_chunk_alone_writes(city, tmp_path, missing):
    """Statistics, samples, photo reports (facades visible / served counted over the chunk's own
    facades), skipped photos and their stamps: the same bytes from one bake of the four chunks as
    from four bakes, also with photos gone after the plan was made."""
    plan = farm.plan_bake(city, None, 4)
    alone, grouped = tmp_path / "alone", tmp_path / "grouped"
    images = sorted((city / "images").glob("*"))
    victims = [images[i] for i in missing]
    for v in victims:
        os.rename(v, tmp_path / v.name)
    try:
        for k in range(1, 5):
            chunks.chunk_stats(plan, k, alone)
        summaries = chunks.chunk_stats_group(plan, [1, 2, 3, 4], grouped)
    finally:
        for v in victims:
            os.rename(tmp_path / v.name, v)
    assert [s["k"] for s in summaries] == [1, 2, 3, 4] and all(s["kept_bytes"] > 0 for s in summaries)
    for chunk in plan.chunks:
        a, g = _files(alone, chunk), _files(grouped, chunk)
        assert a.keys() == g.keys()
        for key in a:
            assert a[key] == g[key], f"chunk {chunk.label}: {key} differs"
        assert len(g["json:photos"]) + len(g["json:skipped"]) == len(plan.chunk_photos[chunk.k - 1])
        assert [s["photo"] for s in g["json:skipped"]] == sorted(v.stem for v in victims)
        assert sorted(g["json:skipped_stamps"]) == sorted(v.stem for v in victims)
    served = {}
    for chunk in plan.chunks:       # the chunks' counts add up to the city's, as merge sums them
        for p in _files(grouped, chunk)["json:photos"]:
            served[p["id"]] = served.get(p["id"], 0) + p["facades_served"]
    assert sum(served.values()) > 0


def test_an_interrupted_group_leaves_only_complete_chunks(city, tmp_path, monkeypatch):
    """Ctrl-C while the group's chunks are being written: the chunks written before it are
    complete (current statistics and samples), the others have no current statistics, and no
    temporary file is left."""
    plan = farm.plan_bake(city, None, 4)
    real = chunks.overlap_statistics
    calls = []

    def interrupted(*a, **kw):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(*a, **kw)

    monkeypatch.setattr(chunks, "overlap_statistics", interrupted)
    with pytest.raises(KeyboardInterrupt):
        chunks.chunk_stats_group(plan, [1, 2, 3, 4], tmp_path)
    assert [chunks.stats_are_current(plan, k, tmp_path) for k in (1, 2, 3, 4)] == [True, False, False, False]
    assert chunks.load_samples(plan, 1, tmp_path) is not None
    assert sorted(p.name for p in (tmp_path / "balance").iterdir()) == ["1-of-4.npz", "1-of-4.samples"]


def test_groups_keep_their_samples_within_the_budget(city):
    plan = farm.plan_bake(city, None, 4)
    est = [chunks.samples_estimate(plan, k) for k in (1, 2, 3, 4)]
    assert est[0] == plan.chunks[0].texels * 4 * plan.settings.max_photos_per_facade
    assert chunks.stats_groups(plan, [1, 2, 3, 4], sum(est)) == [[1, 2, 3, 4]]
    assert est[2] + est[3] <= est[0] + est[1]       # this city's chunks: two pairs fit that budget
    assert chunks.stats_groups(plan, [1, 2, 3, 4], est[0] + est[1]) == [[1, 2], [3, 4]]
    assert chunks.stats_groups(plan, [1, 2, 3, 4], min(est) - 1) == [[1], [2], [3], [4]]
    assert chunks.stats_groups(plan, [2, 4], sum(est)) == [[2, 4]]


def test_a_failing_group_is_measured_chunk_by_chunk(city, tmp_path, monkeypatch, caplog):
    """The group's bake fails (not for good) after writing chunk 1: the others are measured alone,
    chunk 1 is not measured again, and the output is the single run's."""
    real = chunks.chunk_stats_group
    alone = []
    real_alone = chunks.chunk_stats

    def failing(plan, ks, work, **kw):
        real(plan, ks[:1], work, **kw)      # chunk 1 written, then the bake of the others fails
        raise RuntimeError("lost the GL context")

    def counting(plan, k, work, **kw):
        alone.append(k)
        return real_alone(plan, k, work, **kw)

    monkeypatch.setattr(farm.run, "chunk_stats_group", failing)
    monkeypatch.setattr(farm.run, "chunk_stats", counting)
    out, single = tmp_path / "four", tmp_path / "single"
    assert main(["bake", str(city), "-o", str(out), "--chunks", "4"]) == 0
    assert alone == [2, 3, 4]
    assert "lost the GL context" in caplog.text and "chunk by chunk" in caplog.text
    monkeypatch.undo()
    assert main(["bake", str(city), "-o", str(single), "--chunks", "1"]) == 0
    assert_same_output(single, out)
    shutil.rmtree(single)
