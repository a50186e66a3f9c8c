"""Texture-space resampling: filtering neither aliases when a texel covers many photo pixels nor
when a photo pixel covers many texels; texels map to the right photo pixels (orientation of rows,
columns, half-pixel convention)."""

import numpy as np
from buildings import box

from fxtex.camera import Calibration, ExteriorOrientation, project
from fxtex.pipeline import bake
from fxtex.scene.load import make_scene

E0, N0 = 500000.0, 4400000.0
CAL = Calibration(width=400, height=300, f=400.0)
PLAIN = dict(trim=False, balance=False, consensus=False, blend=False)


def front_camera():
    """100 m south of the box's south wall, looking north, horizontal: GSD 0.25 m on the wall."""
    r_cv = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])  # rows: right, down, forward
    return ExteriorOrientation([E0, N0 - 100.0, 10.0], np.diag([1.0, -1.0, -1.0]) @ r_cv)


def scene_with(photo: np.ndarray, texel_size: float):
    b = box(origin=(E0 - 20.0, N0, 0.0), size=(40.0, 10.0, 20.0))
    return make_scene([(b.vertices, b.faces)], [("P", CAL, front_camera(), photo)],
                      settings={"texel_size": texel_size, **PLAIN})


def south_wall(result):
    fa = next(f for f in result.facades if f.kind == "wall" and f.normal[1] < -0.99)
    return fa, result.textures[fa.id]


def test_minified_noise_averages_over_the_texel_footprint(gl):
    """1 m texels on a 0.25 m/pixel photo of white noise: each texel spans 4 x 4 pixels, so its
    value must average about 16 of them (std 74 / 4 = 18), not pick one (nearest: 74) or four
    (bilinear without mipmaps: 37)."""
    rng = np.random.default_rng(0)
    photo = np.repeat(rng.integers(0, 256, (300, 400), dtype=np.uint8)[..., None], 3, axis=2)
    fa, tex = south_wall(bake(scene_with(photo, 1.0), gl=gl))
    inner = tex.rgba[2:-2, 2:-2]
    assert (inner[..., 3] == 255).all()
    grey = inner[..., 0].astype(float)
    assert abs(grey.mean() - 127.5) < 6
    assert grey.std() < 28


def test_magnified_ramp_interpolates(gl):
    """0.05 m texels (5 per pixel) on a horizontal ramp photo: texels follow the ramp smoothly."""
    ramp = np.tile(np.linspace(0, 255, 400)[None, :, None], (300, 1, 3)).astype(np.uint8)
    fa, tex = south_wall(bake(scene_with(ramp, 0.05), gl=gl))
    row = tex.rgba[tex.rgba.shape[0] // 2, :, 0].astype(float)
    steps = np.diff(row[10:-10])
    assert (steps >= -1).all()          # monotone: no blocky nearest-pixel staircase back-steps
    assert np.abs(steps).max() <= 3     # and no jumps: one photo level per ~5 texels


def test_texels_sample_the_pixel_their_centre_projects_to(gl):
    """A photo whose every pixel encodes its own (col, row) in R and G: each texel's colour must
    be the pixel its centre projects into (columns left to right, row 0 at the top)."""
    yy, xx = np.mgrid[0:300, 0:400]
    photo = np.stack([xx % 256, yy % 256, np.zeros_like(xx)], axis=2).astype(np.uint8)
    # 0.25 m texels = 1 pixel each; nearest-like: compare with bilinear expectation
    result = bake(scene_with(photo, 0.25), gl=gl)
    fa, tex = south_wall(result)
    centres = fa.texel_centres()
    uv = project(centres.reshape(-1, 3), result.scene.photos[0].camera).reshape(*centres.shape[:2], 2)
    want_col = uv[..., 0] - 0.5   # bilinear sampling of a linear ramp returns the continuous value
    ok = (tex.rgba[..., 3] == 255) & (want_col > 1) & (want_col < 254)
    assert ok.sum() > 1000
    err = np.abs(tex.rgba[..., 0][ok].astype(float) - want_col[ok])
    assert np.median(err) < 0.6 and err.max() < 1.6
    want_row = uv[..., 1] - 0.5
    ok = (tex.rgba[..., 3] == 255) & (want_row > 1) & (want_row < 254)
    err = np.abs(tex.rgba[..., 1][ok].astype(float) - want_row[ok])
    assert np.median(err) < 0.6 and err.max() < 1.6
