"""The resample pass's occlusion test reads each texel's 2x2 block of the depth + ID buffers with
one textureGather per buffer (resample.glsl unoccluded4) and its page target is not cleared
between photos: the textures must be those of the per-pixel texelFetch test (the shader's
PER_PIXEL_OCCLUSION reference) byte for byte — occluder edges, frame borders and a target that
held another photo's charts included. This city's photo OBL_E02 sees a facade whose texels lie
mostly past the lens model's fold-back radius: before their texture coordinate was set to (0, 0)
there, llvmpipe's 16x anisotropic filter never finished that draw."""
from dataclasses import replace

import numpy as np
import pytest

from fxtex.scene.facades import extract_facades
from fxtex.scene.load import load_scene
from fxtex.scene.model import Photo
from fxtex.stages.atlas import pack_charts
from fxtex.stages.render import DepthIdRenderer, facade_mesh
from fxtex.stages.resample import (
    STATUS_OCCLUDED,
    STATUS_OUTSIDE,
    STATUS_USABLE,
    Resampler,
)
from fxtex.stages.visibility import visible_facades
from fxtex.synth import SynthSpec, write_synthetic_scene


@pytest.fixture(scope="module")
def city(tmp_path_factory):
    """9 buildings (they hide each other), 8 photos of 320 x 240 (facades cut by the frame's edges)."""
    root = tmp_path_factory.mktemp("gather") / "city"
    write_synthetic_scene(root, SynthSpec(n_buildings=9, width=320, height=240, photos_per_direction=2,
                                          supersample=1, seed=5))
    scene = load_scene(root)
    facades = extract_facades(scene.buildings, scene.settings.texel_size)
    targets = [f for f in facades if f.kind != "floor"]
    local = [replace(f, id=i) for i, f in enumerate(targets)]
    return scene, facades, targets, local, pack_charts(np.array([f.size for f in local]))


def resample_all(gl, city, photos, program=None, resampler=None):
    """{(photo index, chart): texture} of every chart each photo sees, depth pass of the whole frame."""
    scene, facades, targets, local, layout = city
    out = {}
    with DepthIdRenderer(gl, facade_mesh(scene.buildings, facades, scene.origin)) as depth:
        rs = resampler or Resampler(gl, local, layout, scene.origin, depth_ids=np.array([f.id for f in targets]))
        try:
            if program is not None:
                rs.program = program           # before the upload, which sets the photo's uniforms
            for k in photos:
                cam = scene.photos[k].camera
                depth.render(cam, scene.origin)
                rs.upload_photo(Photo.load(scene.photos[k]))
                vis = visible_facades(local, cam)
                for fid, tex in rs.resample(cam, scene.origin, depth, vis, scene.settings.max_incidence_deg).items():
                    out[k, fid] = tex
        finally:
            if resampler is None:
                rs.release()
    return out


def test_gathered_occlusion_test_gives_the_per_pixel_tests_texels(city, gl):
    photos = range(len(city[0].photos))
    gathered = resample_all(gl, city, photos)
    reference = resample_all(gl, city, photos, program=gl.program("resample", PER_PIXEL_OCCLUSION=1))
    assert gathered.keys() == reference.keys() and len(gathered) > 50
    for key, tex in gathered.items():
        assert np.array_equal(tex, reference[key]), f"photo {key[0]}, chart {key[1]}"
    alpha = np.concatenate([t[..., 3].ravel() for t in gathered.values()])
    # occluders and the frame's edges are there to be tested
    assert (alpha == STATUS_OCCLUDED).mean() > 0.01 and (alpha == STATUS_OUTSIDE).mean() > 0.01
    assert (alpha == STATUS_USABLE).mean() > 0.05
    cut = [t for t in gathered.values() if (t[..., 3] == STATUS_OUTSIDE).any() and (t[..., 3] == STATUS_USABLE).any()]
    assert len(cut) >= 5


def test_an_uncleared_target_leaves_nothing_of_the_previous_photo(city, gl):
    """Photo 1 after photo 0 in the same Resampler (its page target held photo 0's charts, which
    cover others than photo 1's) gives the textures of photo 1 in a fresh one."""
    scene, _, targets, local, layout = city
    rs = Resampler(gl, local, layout, scene.origin, depth_ids=np.array([f.id for f in targets]))
    try:
        after = resample_all(gl, city, [0, 1], resampler=rs)
    finally:
        rs.release()
    fresh = resample_all(gl, city, [1])
    assert {f for k, f in after if k == 1} == {f for _, f in fresh} and len(fresh) > 5
    assert {f for k, f in after if k == 0} != {f for _, f in fresh}
    for (k, fid), tex in fresh.items():
        assert np.array_equal(after[k, fid], tex), f"chart {fid}"
