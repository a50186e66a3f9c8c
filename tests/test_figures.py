"""The Figure-14 strip (fxtex/figures.py): six panels of the facade's size under captions, the panels
showing what each step did, deterministic; the demo scene's strip and the ``fxtex figure`` command."""
import argparse
from pathlib import Path

import numpy as np
import pytest

from fxtex import figures
from fxtex.cli.commands import register_figure
from fxtex.errors import OutputError
from fxtex.figures import CAPTION_PX, GAP_PX, HOLE_RGB, OUTSIDE_RGB, figure14_panels, figure14_strip, strip_for_scene
from fxtex.scene.load import load_scene
from fxtex.settings import BakeSettings
from fxtex.stages.mosaic import FacadeSample
from fxtex.stages.resample import STATUS_OCCLUDED, STATUS_OUTSIDE, STATUS_USABLE

DEMO = Path(__file__).resolve().parent.parent / "scenes" / "demo"
#: a facade of the demo scene that a neighbour's roof partly hides from its master photo
DEMO_FACADE = 33
SETTINGS = BakeSettings(texel_size=0.15)


def _facade(h=30, w=44):
    """Three photos of a striped wall; the master (most coverage) has an occluded block that the
    second photo sees; the polygon leaves out a corner."""
    rng = np.random.default_rng(0)
    yy, xx = np.mgrid[0:h, 0:w]
    wall = np.stack([150 + 60 * ((xx // 4) % 2), 120 + 40 * ((yy // 5) % 2), 90 + 0 * xx], axis=-1)
    samples = []
    for k in range(3):
        rgba = np.empty((h, w, 4), np.uint8)
        rgba[..., :3] = np.clip(wall + rng.normal(0, 2, wall.shape), 0, 255)
        rgba[..., 3] = STATUS_USABLE
        samples.append(FacadeSample(k, rgba, 1.0, 30.0 + 5 * k, 0.15))
    occluded = (yy >= 18) & (xx >= 20)
    samples[0].rgba[occluded, :3] = (60, 60, 70)          # the neighbour's roof the photo shows
    samples[0].rgba[occluded, 3] = STATUS_OCCLUDED
    samples[1].rgba[xx < 16, 3] = STATUS_OUTSIDE          # the slave sees the right part
    samples[2].rgba[h // 2:, :, 3] = STATUS_OCCLUDED       # photo 2 cannot fill the hole
    mask = ~((yy < 6) & (xx < 8))
    for s in samples:
        s.coverage = float(((s.rgba[..., 3] == STATUS_USABLE) & mask).sum() / mask.sum())
    return samples, mask, occluded


def test_strip_has_six_facade_sized_panels_under_captions(gl_clean):
    samples, mask, occluded = _facade()
    h, w = mask.shape
    for scale in (1, 2):
        img = figure14_strip(samples, 0, gl_clean, SETTINGS, mask=mask, scale=scale)
        assert img.dtype == np.uint8
        assert img.shape == (CAPTION_PX + h * scale, 6 * w * scale + 5 * GAP_PX, 3)
        for i in range(6):
            x = i * (w * scale + GAP_PX)
            caption = img[:CAPTION_PX, x:x + w * scale]
            assert (caption < 128).any(), f"panel {i} has no caption text"
            panel = img[CAPTION_PX:, x:x + w * scale]
            assert (panel[::scale, ::scale][~mask] == OUTSIDE_RGB).all()


def test_panels_show_master_occlusion_slave_and_fills(gl_clean):
    samples, mask, occluded = _facade()
    panels = figure14_panels(samples, 0, gl_clean, SETTINGS, mask=mask)
    names = [c for c, _ in panels]
    assert names[0].startswith("(A)") and names[3].startswith("(D)") and names[4].startswith("(E)")
    a, b, c, d, e, f = (p for _, p in panels)
    inside = mask & ~occluded
    np.testing.assert_array_equal(a[mask], samples[0].rgba[mask, :3])  # what the photo shows
    assert (b[occluded & mask] == HOLE_RGB).all()
    np.testing.assert_array_equal(b[inside], samples[0].rgba[inside, :3])
    seen = mask & (samples[1].rgba[..., 3] == STATUS_USABLE)
    np.testing.assert_array_equal(d[seen], samples[1].rgba[seen, :3])  # photo 1 fills the hole, photo 2 cannot
    assert (d[mask & ~seen] == HOLE_RGB).all()
    assert "photo 1" in names[3]
    if names[2].startswith("(C)"):  # trimming took nothing from this clean border, or marked it
        assert (c[occluded & mask] == HOLE_RGB).all()
    # direct fill: master where it can, the slave in the hole; blended: the same texels covered
    np.testing.assert_array_equal(e[inside & (c == a).all(-1)], samples[0].rgba[inside & (c == a).all(-1), :3])
    np.testing.assert_array_equal(e[occluded & mask], samples[1].rgba[occluded & mask, :3])
    if names[5].startswith("(F)"):
        np.testing.assert_array_equal((f == HOLE_RGB).all(-1) & mask, (e == HOLE_RGB).all(-1) & mask)
        assert (f[inside] != e[inside]).any()  # the buffer zone, on the master's side, blends


def test_strip_is_deterministic(gl_clean):
    samples, mask, _ = _facade()
    one = figure14_strip(samples, 0, gl_clean, SETTINGS, mask=mask, scale=2)
    two = figure14_strip(_facade()[0], 0, gl_clean, SETTINGS, mask=mask, scale=2)
    np.testing.assert_array_equal(one, two)


def test_failing_trim_and_blend_show_not_available(gl_clean, monkeypatch):
    def fail(*args, **kwargs):
        raise RuntimeError("injected")

    monkeypatch.setattr(figures, "trim_samples", fail)
    monkeypatch.setattr(figures, "blend_facade", fail)
    samples, mask, _ = _facade()
    names = [c for c, _ in figure14_panels(samples, 0, gl_clean, SETTINGS, mask=mask)]
    assert names[2] == "trim: n/a" and names[5] == "blend: n/a"
    img = figure14_strip(samples, 0, gl_clean, SETTINGS, mask=mask)
    assert img.shape[1] == 6 * mask.shape[1] + 5 * GAP_PX


def test_bad_input_is_refused(gl_clean):
    samples, mask, _ = _facade()
    with pytest.raises(ValueError, match="mask"):
        figure14_strip(samples, 0, gl_clean, SETTINGS)
    with pytest.raises(ValueError, match="scale"):
        figure14_strip(samples, 0, gl_clean, SETTINGS, mask=mask, scale=0)
    with pytest.raises(ValueError, match="no photo"):
        figure14_strip([], 0, gl_clean, SETTINGS, mask=mask)


def test_demo_strip_comes_from_a_bake_of_the_facade(gl_clean):
    scene = load_scene(DEMO)
    img = strip_for_scene(scene, DEMO_FACADE, gl_clean)
    from fxtex.scene.facades import extract_facades

    fa = next(f for f in extract_facades(scene.buildings, scene.settings.texel_size) if f.id == DEMO_FACADE)
    w, h = fa.size
    assert img.shape == (CAPTION_PX + h, 6 * w + 5 * GAP_PX, 3)
    panel_b = img[CAPTION_PX:, w + GAP_PX:2 * w + GAP_PX]
    assert (panel_b == HOLE_RGB).all(-1).mean() > 0.1  # the neighbour's roof is marked


def _cli(argv):
    parser = argparse.ArgumentParser(prog="fxtex")
    register_figure(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    return args.func(args)


def test_cli_writes_the_strip_and_refuses_to_overwrite(tmp_path, gl, capsys):
    from PIL import Image

    out = tmp_path / "strip.png"
    assert _cli(["figure", str(DEMO), str(DEMO_FACADE), "-o", str(out), "--scale", "1"]) == 0
    with Image.open(out) as im:
        assert im.mode == "RGB" and im.size[1] > CAPTION_PX
    assert "strip.png" in capsys.readouterr().out
    with pytest.raises(OutputError):
        _cli(["figure", str(DEMO), str(DEMO_FACADE), "-o", str(out)])
    assert _cli(["figure", str(DEMO), str(DEMO_FACADE), "-o", str(out), "--overwrite"]) == 0
