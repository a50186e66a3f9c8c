"""Ranking before resampling (issue 14.2): each facade's photos are ranked from the depth + ID pass
at a few probed texels, and a photo resamples only the facades where it can be among the kept
samples. The bake must give the textures and kept samples of resampling everything, with fewer
(photo, facade) resamples; a ranked-in photo that cannot be decoded is replaced by the next."""
from dataclasses import replace

import numpy as np
import pytest

from fxtex import pipeline
from fxtex.camera import incidence_angle
from fxtex.errors import SceneError
from fxtex.scene.facades import extract_facades, texel_masks
from fxtex.scene.load import load_scene
from fxtex.scene.model import Photo
from fxtex.scene.topology import orient_faces
from fxtex.stages.atlas import pack_charts
from fxtex.stages.render import DepthIdRenderer, facade_mesh
from fxtex.stages.resample import STATUS_USABLE, RankProbe, Resampler, probe_texels
from fxtex.stages.visibility import facade_corners, visible_facades
from fxtex.synth import SynthSpec, write_synthetic_scene

PLAIN = {"trim": False, "balance": False, "consensus": False, "blend": False}


@pytest.fixture(scope="module")
def city(tmp_path_factory):
    """9 buildings, 16 photos of 640 x 480, 4 kept a facade (so that ranking has photos to leave out)."""
    root = tmp_path_factory.mktemp("rank") / "city"
    write_synthetic_scene(root, SynthSpec(n_buildings=9, width=640, height=480, photos_per_direction=4,
                                          supersample=1, seed=3))
    scene = load_scene(root)
    return scene, replace(scene.settings, max_photos_per_facade=4, **PLAIN)


def bake(scene, settings, gl, rank: bool, monkeypatch, **kw):
    monkeypatch.setattr(pipeline, "RANK_PHOTOS", rank)
    return pipeline.bake(scene, settings, gl=gl, keep_samples=True, **kw)


def assert_same(a, b):
    for fid in a.textures:
        assert [s.photo for s in a.samples[fid]] == [s.photo for s in b.samples[fid]], f"facade {fid}: kept photos"
        assert np.array_equal(a.textures[fid].rgba, b.textures[fid].rgba), f"facade {fid}: texture"


def test_ranked_bake_keeps_the_same_samples_with_fewer_resamples(city, gl, monkeypatch):
    scene, settings = city
    every = bake(scene, settings, gl, False, monkeypatch)
    ranked = bake(scene, settings, gl, True, monkeypatch)
    assert_same(every, ranked)
    n_every = sum(p.facades_served for p in every.photos)
    n_ranked = sum(p.facades_served for p in ranked.photos)
    kept = sum(len(v) for v in every.samples.values())
    assert kept <= n_ranked < 0.8 * n_every, (kept, n_ranked, n_every)
    assert [p.facades_visible for p in every.photos] == [p.facades_visible for p in ranked.photos]


def test_probe_marks_texels_as_the_resample_does(city, gl):
    """The probe's STATUS_* at its texels against the resample pass's alpha there, one photo."""
    scene, settings = city
    photo = scene.photos[0]
    facades = [f for f in extract_facades(scene.buildings, settings.texel_size) if f.kind != "floor"]
    local = [replace(f, id=i) for i, f in enumerate(facades)]
    layout = pack_charts(np.array([f.size for f in local]))
    masks = texel_masks(local, [b.vertices for b in scene.buildings], [orient_faces(b) for b in scene.buildings])
    depth_ids = np.array([f.id for f in facades])
    cam = photo.camera
    vis = visible_facades(local, cam)
    probes = [probe_texels(m) for m in masks]
    centres = [f.texel_centres(scene.origin).reshape(-1, 3) for f in local]
    with DepthIdRenderer(gl, facade_mesh(scene.buildings, extract_facades(scene.buildings, settings.texel_size),
                                         scene.origin)) as depth, \
            Resampler(gl, local, layout, scene.origin, depth_ids=depth_ids) as rs:
        depth.render(cam, scene.origin)
        probe = RankProbe(gl, [centres[i][probes[i]] for i in range(len(local))],
                          np.array([f.normal for f in local]), depth_ids)
        try:
            status = probe.status(cam, scene.origin, depth, vis, settings.max_incidence_deg)
        finally:
            probe.release()
        rs.upload_photo(Photo.load(photo))
        tex = rs.resample(cam, scene.origin, depth, vis, settings.max_incidence_deg)
    got = np.concatenate(status)
    want = np.concatenate([tex[int(f)][..., 3].ravel()[probes[f]] for f in vis])
    assert len(got) > 3000 and (want == STATUS_USABLE).mean() > 0.2
    assert (got == want).mean() > 0.995
    assert ((got == STATUS_USABLE) == (want == STATUS_USABLE)).mean() > 0.995


def test_a_ranked_in_photo_that_cannot_be_decoded_is_replaced_by_the_next(city, gl, monkeypatch):
    scene, settings = city
    ranked = bake(scene, settings, gl, True, monkeypatch)
    victim = max(ranked.photos, key=lambda p: p.facades_served).id

    def load(photo):
        if photo.id == victim:
            raise SceneError(f"{photo.id}: cannot be decoded (test)")
        return Photo.load(photo)

    class Loader:
        get = staticmethod(load)

    every = bake(scene, settings, gl, False, monkeypatch, photo_cache=Loader())
    ranked = bake(scene, settings, gl, True, monkeypatch, photo_cache=Loader())
    assert [s["photo"] for s in ranked.skipped_photos] == [victim] == [s["photo"] for s in every.skipped_photos]
    assert_same(every, ranked)


def test_footprint_filter_is_trilinear_only_where_round_and_stays_within_tolerance(city, gl, monkeypatch):
    """ISO_MAX_RATIO (opt-in): a chart seen about head-on takes one trilinear lookup, one seen
    obliquely the anisotropic filter; the bake's texels stay within 3 levels on average of the
    anisotropic bake and its PSNR against the synthetic truth does not drop by more than 0.1 dB."""
    from pathlib import Path

    from fxtex.stages import resample
    from fxtex.synth.evaluate import evaluate_bake
    from fxtex.synth.truth import load_truth

    scene, settings = city
    facades = [f for f in extract_facades(scene.buildings, settings.texel_size) if f.kind != "floor"]
    local = [replace(f, id=i) for i, f in enumerate(facades)]
    layout = pack_charts(np.array([f.size for f in local]))
    cam = scene.photos[0].camera
    vis = visible_facades(local, cam)
    with Resampler(gl, local, layout, scene.origin) as rs:
        assert not rs.isotropic(cam, vis).any()              # default: the anisotropic filter everywhere
        monkeypatch.setattr(resample, "ISO_MAX_RATIO", 1.5)
        iso = rs.isotropic(cam, vis)
    inc = np.array([incidence_angle(facade_corners(local[i])[4], local[i].normal, cam.exterior.position)[0]
                    for i in vis])
    assert iso.any() and iso[inc < 20].all() and not iso[inc > 60].any()
    monkeypatch.setattr(resample, "ISO_MAX_RATIO", 1.5)
    footprint = bake(scene, settings, gl, True, monkeypatch)
    monkeypatch.setattr(resample, "ISO_MAX_RATIO", 0.0)
    anisotropic = bake(scene, settings, gl, True, monkeypatch)
    diffs = [np.abs(footprint.textures[f].rgba[..., :3].astype(int) - anisotropic.textures[f].rgba[..., :3])[
        footprint.textures[f].rgba[..., 3] == 255] for f in footprint.textures]
    assert 0 < np.concatenate(diffs).mean() <= 3.0
    truth = load_truth(Path(scene.root) / "truth")
    assert evaluate_bake(footprint, truth).psnr_db >= evaluate_bake(anisotropic, truth).psnr_db - 0.1
