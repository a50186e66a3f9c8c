"""Image-diff test: the demo scene's baked facade textures against committed golden PNGs.

Tolerance, chosen to survive another rasterizer / GPU (different rasterization rules at chart and
occlusion edges, different mip and anisotropic filtering), per facade:
- alpha (supplied or not) differs on at most ALPHA_MISMATCH_MAX of the texels;
- where both are supplied: mean absolute difference <= MEAN_ABS_MAX levels (of 255), and at most
  FAR_OFF_MAX of the texels have a channel off by more than FAR_OFF_LEVELS.
On failure the baked texture and a diff image are written to test-output/golden/ and named.

Regenerate the goldens on purpose (say why in the commit):
    FXTEX_REGENERATE_GOLDENS=1 .venv/bin/python -m pytest tests/test_golden.py
"""
import os
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fxtex.pipeline import bake
from fxtex.scene.load import load_scene

ROOT = Path(__file__).resolve().parent.parent
DEMO = ROOT / "scenes" / "demo"
GOLDEN = Path(__file__).resolve().parent / "golden" / "demo"
FAILURES = ROOT / "test-output" / "golden"

ALPHA_MISMATCH_MAX = 0.01
MEAN_ABS_MAX = 2.0
FAR_OFF_LEVELS = 24
FAR_OFF_MAX = 0.02


#: The goldens pin the plain bake (issue 3: master + fill), with every later pass switched off,
#: so that adding or tuning a pass does not silently move them.
PLAIN = dict(trim=False, balance=False, consensus=False, blend=False)


@pytest.fixture(scope="module")
def demo_bake(gl):
    scene = load_scene(DEMO)
    return bake(scene, replace(scene.settings, **PLAIN), gl=gl)


def compare(got: np.ndarray, want: np.ndarray) -> dict:
    a_got, a_want = got[..., 3] == 255, want[..., 3] == 255
    both = a_got & a_want
    diff = np.abs(got[..., :3].astype(np.int32) - want[..., :3].astype(np.int32))
    return {
        "alpha_mismatch": float((a_got != a_want).mean()),
        "mean_abs": float(diff[both].mean()) if both.any() else 0.0,
        "far_off": float((diff[both].max(axis=1) > FAR_OFF_LEVELS).mean()) if both.any() else 0.0,
    }


def test_demo_textures_match_the_goldens(demo_bake):
    textures = demo_bake.textures
    if os.environ.get("FXTEX_REGENERATE_GOLDENS"):
        GOLDEN.mkdir(parents=True, exist_ok=True)
        for old in GOLDEN.glob("facade_*.png"):
            old.unlink()
        for fid, tex in textures.items():
            Image.fromarray(tex.rgba, "RGBA").save(GOLDEN / f"facade_{fid:04d}.png", optimize=True)
        pytest.skip(f"goldens regenerated in {GOLDEN}")
    goldens = sorted(GOLDEN.glob("facade_*.png"))
    assert goldens, f"no goldens in {GOLDEN}"
    assert {int(p.stem.split("_")[1]) for p in goldens} == set(textures), "baked facades differ from the goldens' set"
    failures = []
    for path in goldens:
        fid = int(path.stem.split("_")[1])
        got = textures[fid].rgba
        want = np.asarray(Image.open(path).convert("RGBA"))
        assert got.shape == want.shape, f"{path.name}: shape {got.shape} != golden {want.shape}"
        m = compare(got, want)
        if m["alpha_mismatch"] > ALPHA_MISMATCH_MAX or m["mean_abs"] > MEAN_ABS_MAX or m["far_off"] > FAR_OFF_MAX:
            FAILURES.mkdir(parents=True, exist_ok=True)
            Image.fromarray(got, "RGBA").save(FAILURES / f"facade_{fid:04d}.png")
            diff = np.abs(got.astype(np.int16) - want.astype(np.int16)).astype(np.uint8)
            diff[..., 3] = 255
            Image.fromarray(np.clip(diff * 4, 0, 255).astype(np.uint8), "RGBA").save(FAILURES / f"facade_{fid:04d}_diff.png")
            failures.append(f"{path.name}: {m} (baked and x4 diff in {FAILURES})")
    assert not failures, "\n".join(failures)


def test_the_comparison_catches_a_shifted_texture(demo_bake):
    """Sensitivity: a texture shifted by two texels fails the tolerance."""
    fid, tex = max(demo_bake.textures.items(), key=lambda kv: kv[1].rgba.shape[0] * kv[1].rgba.shape[1])
    shifted = np.roll(tex.rgba, 2, axis=1)
    m = compare(shifted, tex.rgba)
    assert m["mean_abs"] > MEAN_ABS_MAX or m["far_off"] > FAR_OFF_MAX
