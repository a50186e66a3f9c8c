"""The farm's memory and merge shortcuts (issue 14 point 5) change nothing that is written: the
merge's QA thumbnails come from the chunks' blocks, not from decoding the pages it has just
encoded, and are the bytes the pages give; a one-chunk bake keeps no decoded photo; the passes
take their input samples over, so that each is freed once its output exists."""
from pathlib import Path

import numpy as np
import pytest

from fxtex.cli.main import main
from fxtex.farm import run as farm_run
from fxtex.output import qa
from fxtex.passes import post_passes
from fxtex.settings import BakeSettings
from fxtex.synth import SynthSpec, write_synthetic_scene


@pytest.fixture(scope="module")
def scene_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("merge-memory") / "scene"
    write_synthetic_scene(root, SynthSpec(n_buildings=4, width=640, height=480, photos_per_direction=2,
                                          supersample=1, seed=5))
    return root


def _files(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_merge_thumbnails_are_those_of_the_written_pages(scene_dir, tmp_path, monkeypatch):
    caches = []
    real = farm_run.PhotoCache

    def recording(budget):
        caches.append(real(budget))
        return caches[-1]
    monkeypatch.setattr(farm_run, "PhotoCache", recording)
    out = tmp_path / "out"
    assert main(["bake", str(scene_dir), "-o", str(out)]) == 0
    merged = _files(out / qa.QA_FOLDER)
    assert any(name.startswith("thumbs/") for name in merged) and any(name.startswith("delivered/") for name in merged)
    # the same folder's QA page made from its pages and quality layers, as `write_qa_report(OUT)` reads them
    qa.write_qa_report(out)
    assert _files(out / qa.QA_FOLDER) == merged
    # one chunk: the bake's photo cache kept no decoded photo (each is decoded once, one ahead)
    bake_caches = [c for c in caches if c.stats.misses]
    assert bake_caches and all(c.stats.peak_bytes == 0 and c.stats.hits == 0 for c in bake_caches)


def test_post_passes_take_the_samples_over(gl, scene_dir):
    from fxtex.pipeline import bake
    from fxtex.scene.load import load_scene

    scene = load_scene(scene_dir)
    off = BakeSettings(texel_size=scene.settings.texel_size, trim=False, balance=False, consensus=False, blend=False)
    result = bake(scene, off, keep_samples=True)
    samples = {i: list(result.samples[fid]) for i, fid in enumerate(result.atlas_facades)}
    masks = [result.textures[fid].mask for fid in result.atlas_facades]
    before = {i: [s.rgba.copy() for s in v] for i, v in samples.items()}
    on = BakeSettings(texel_size=scene.settings.texel_size)

    class Timer:
        def stage(self, name):
            import contextlib
            return contextlib.nullcontext()
    given = dict(samples)
    out = post_passes(gl, given, masks, on, len(scene.photos), None, Timer())
    assert given == {}                  # nothing of the input is held by the caller's dict any more
    assert sorted(out) == sorted(samples)
    for i, v in samples.items():        # the input arrays themselves are not written to
        for s, b in zip(v, before[i]):
            assert np.array_equal(s.rgba, b)


def test_passes_run_by_building_groups_give_the_one_group_result(gl, scene_dir, monkeypatch):
    """post_passes on groups of whole buildings (each building its own group here), and the mosaic
    on groups of facades, give the textures and kept samples of one group of all, bit for bit."""
    from fxtex import passes, pipeline
    from fxtex.scene.load import load_scene

    scene = load_scene(scene_dir)
    settings = BakeSettings(texel_size=scene.settings.texel_size, consensus_min_photos=2)
    groups = []
    real = passes.pass_groups

    def counting(samples, pools):
        got = real(samples, pools)
        if pools is not None:       # the passes' (the mosaic's groups are of facades)
            groups.append(got)
        return got
    monkeypatch.setattr(passes, "pass_groups", counting)
    whole = pipeline.bake(scene, settings, keep_samples=True)
    assert len(groups[-1]) == 1
    monkeypatch.setattr(passes, "PASS_GROUP_BYTES", 1)
    split = pipeline.bake(scene, settings, keep_samples=True)
    assert len(groups[-1]) == len({f.building for f in whole.facades if f.id in whole.textures}) > 1
    for fid, tex in whole.textures.items():
        other = split.textures[fid]
        assert np.array_equal(tex.rgba, other.rgba) and np.array_equal(tex.source, other.source)
        assert np.array_equal(tex.quality, other.quality)
        assert [s.photo for s in whole.samples[fid]] == [s.photo for s in split.samples[fid]]
        for a, b in zip(whole.samples[fid], split.samples[fid]):
            assert np.array_equal(a.rgba, b.rgba) and a.coverage == b.coverage


def test_api_export_thumbnails_are_those_of_the_written_pages(gl, scene_dir, tmp_path):
    """bake(out=...) hands the QA page its in-memory pages: the thumbnails are those the written
    pages and quality layers give."""
    from fxtex.pipeline import bake
    from fxtex.scene.load import load_scene

    out = tmp_path / "api"
    bake(load_scene(scene_dir), out=out)
    made = _files(out / qa.QA_FOLDER)
    assert any(name.startswith("thumbs/") for name in made)
    qa.write_qa_report(out)
    assert _files(out / qa.QA_FOLDER) == made
