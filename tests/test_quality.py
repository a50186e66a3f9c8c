"""The per-texel quality layer computed for many facades at once (issue 14 point 3): the same
bytes as facade by facade, whatever the batch, and the incidence and GSD of fxtex.camera."""
from pathlib import Path

import numpy as np
import pytest

from fxtex.camera import ground_sampling_distance, incidence_angle
from fxtex.output import quality
from fxtex.scene.facades import extract_facades
from fxtex.scene.load import load_scene
from fxtex.stages.mosaic import NO_PHOTO, FacadeTexture

DEMO = Path(__file__).resolve().parent.parent / "scenes" / "demo"


@pytest.fixture(scope="module")
def textures():
    """The demo's facades at 0.2 m with made-up mosaics: each texel's source a random photo (or
    none), so every facade mixes photos and holes."""
    scene = load_scene(DEMO)
    facades = [f for f in extract_facades(scene.buildings, 0.2) if f.kind != "floor"][:40]
    rng = np.random.default_rng(7)
    texs = []
    for f in facades:
        w, h = f.size
        source = rng.integers(-1, len(scene.photos), (h, w)).astype(np.int32)
        rgba = np.zeros((h, w, 4), np.uint8)
        rgba[..., 3] = np.where(source != NO_PHOTO, 255, 0)
        texs.append(FacadeTexture(rgba, source, np.ones((h, w), bool)))
    return scene, facades, texs


def test_a_batch_gives_each_facade_the_bytes_it_gets_alone(textures, monkeypatch):
    scene, facades, texs = textures
    together = quality.facades_quality(facades, texs, scene.photos)
    monkeypatch.setattr(quality, "BATCH_TEXELS", 500)      # many small batches, split anywhere
    small = quality.facades_quality(facades, texs, scene.photos)
    for f, tex, a, b in zip(facades, texs, together, small):
        alone = quality.facade_quality(f, tex, scene.photos)
        assert a.dtype == np.uint16 and a.shape == tex.source.shape + (4,)
        assert np.array_equal(a, alone) and np.array_equal(b, alone)


def test_incidence_and_gsd_are_those_of_the_camera_model(textures):
    """The layer's codes equal encode() of fxtex.camera's incidence_angle and
    ground_sampling_distance at the texel centres (per photo, as the layer was computed before)."""
    scene, facades, texs = textures
    got = quality.facades_quality(facades, texs, scene.photos)
    checked = 0
    for f, tex, q in zip(facades, texs, got):
        centres = f.texel_centres()
        inc = np.full(tex.source.shape, np.nan)
        gsd = np.full(tex.source.shape, np.nan)
        for p in np.unique(tex.source[tex.source >= 0]).tolist():
            sel = tex.source == p
            cam = scene.photos[p].camera
            inc[sel] = incidence_angle(centres[sel], f.normal, cam.exterior.position)
            gsd[sel] = ground_sampling_distance(centres[sel], cam, normals=f.normal)
        want = quality.encode(tex.source, inc, gsd, np.zeros(inc.shape, np.uint8) + 1 * (tex.source >= 0),
                              np.zeros(inc.shape, np.uint8))
        assert np.array_equal(q[..., :3], want[..., :3])
        checked += int((tex.source >= 0).sum())
    assert checked > 10000


def test_too_many_photos_for_the_layer_are_refused(textures):
    scene, facades, texs = textures
    tex = texs[0]
    bad = FacadeTexture(tex.rgba, np.full(tex.source.shape, 70000, np.int32), tex.mask)
    with pytest.raises(ValueError, match="65534 photos"):
        quality.facades_quality([facades[0]], [bad], scene.photos * 2000)
