"""The bake against ground truth, and its API and CLI behaviour.

Ground truth: a synthetic scene (fxtex.synth: pinhole GL render + OpenCV lens, not fxtex's camera
code) with known textures; visibility from a numpy ray cast (Truth.visible), not fxtex's renderer."""
import json
import re

import numpy as np
import pytest

from fxtex.cli.main import main
from fxtex.pipeline import bake
from fxtex.scene.load import load_scene
from fxtex.stages.resample import STATUS_OCCLUDED, STATUS_USABLE
from fxtex.synth import SynthSpec, load_truth, write_synthetic_scene
from fxtex.synth.evaluate import evaluate_bake

# issue 3 "Done when": exact orientations
MIN_COVERAGE = 0.97
MIN_PSNR_DB = 28.0
MAX_LEAK = 0.005


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory):
    root = tmp_path_factory.mktemp("synth") / "scene"
    write_synthetic_scene(root, SynthSpec(n_buildings=6, width=800, height=600, photos_per_direction=2, seed=11))
    return root


@pytest.fixture(scope="module")
def baked(synthetic, gl):
    return bake(load_scene(synthetic), keep_samples=True, gl=gl)


@pytest.fixture(scope="module")
def truth(synthetic):
    return load_truth(synthetic / "truth")


@pytest.fixture(scope="module")
def evaluation(baked, truth):
    return evaluate_bake(baked, truth, texels_per_facade=300, seed=1)


def test_covers_what_the_photos_can_see(evaluation):
    assert evaluation.seeable > 3000
    assert evaluation.coverage >= MIN_COVERAGE, evaluation.summary()


def test_covered_texels_match_the_true_texture(evaluation):
    assert evaluation.psnr_db >= MIN_PSNR_DB, evaluation.summary()


def test_covered_texels_do_not_show_other_surfaces(evaluation):
    assert evaluation.leak_rate <= MAX_LEAK, evaluation.summary()


def test_occlusion_marks_agree_with_the_ray_cast_oracle(baked, truth):
    """Per photo: texels the bake calls usable are visible to the oracle, and those it marks
    occluded are hidden (sampled; a thin disagreement along occlusion edges is expected)."""
    rng = np.random.default_rng(5)
    facades = {f.id: f for f in baked.facades}
    agree_usable, n_usable, agree_occ, n_occ = 0, 0, 0, 0
    for fid, samples in baked.samples.items():
        fa = facades[fid]
        tex = baked.textures[fid]
        for s in samples:
            label = baked.scene.photos[s.photo].id
            for status, hidden_expected in ((STATUS_USABLE, False), (STATUS_OCCLUDED, True)):
                rows, cols = np.nonzero((s.rgba[..., 3] == status) & tex.mask)
                if rows.size == 0:
                    continue
                pick = rng.choice(rows.size, size=min(40, rows.size), replace=False)
                pts = fa.texel_centres()[rows[pick], cols[pick]]
                vis = truth.visible(pts, label, np.broadcast_to(fa.normal, pts.shape))
                if hidden_expected:
                    agree_occ += int((~vis).sum()); n_occ += len(pts)
                else:
                    agree_usable += int(vis.sum()); n_usable += len(pts)
    assert n_occ > 200 and n_usable > 1000  # the scene has real occlusions
    assert agree_usable / n_usable >= 0.99
    assert agree_occ / n_occ >= 0.95


def test_every_covered_texel_names_its_photo(baked):
    for tex in baked.textures.values():
        covered = tex.rgba[..., 3] == 255
        assert ((tex.source >= 0) == covered).all()
        if covered.any():
            assert tex.master == tex.ranking[0] and tex.master in set(np.unique(tex.source[covered]))


def test_uncovered_texels_have_alpha_zero(baked):
    for tex in baked.textures.values():
        assert set(np.unique(tex.rgba[..., 3])) <= {0, 255}


def test_subsets_of_facades_and_photos(baked, gl):
    scene = baked.scene
    fids = sorted(baked.textures)[:3]
    one = bake(scene, facade_ids=fids, photo_ids=[scene.photos[0].id], gl=gl)
    assert sorted(one.textures) == fids
    assert all(set(t.ranking) <= {0} for t in one.textures.values())


def test_unknown_photo_subset_is_bad_input(baked, gl):
    with pytest.raises(ValueError, match="unknown photo"):
        bake(baked.scene, photo_ids=["NO_SUCH_PHOTO"], gl=gl)


def test_bake_writes_nothing_unless_asked(baked, tmp_path):
    assert not any(tmp_path.iterdir())


def test_cli_bake_writes_the_output_folder(synthetic, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["bake", str(synthetic), "-o", str(out), "--facade-pngs"]) == 0
    names = {p.name for p in out.iterdir()}
    assert {"model.obj", "model.mtl", "model.glb", "report.json", "facades"} <= names
    assert any(re.fullmatch(r"atlas_\d+\.png", n) for n in names)
    report = json.loads((out / "report.json").read_text())
    assert report["facades"] and report["photos"]
    err = capsys.readouterr().err
    assert "photos 8/8" in err  # plain progress lines when stderr is not a terminal
    assert not [p for p in tmp_path.iterdir() if p.name != "out"]  # no temporary folder left


def test_cli_bake_refuses_to_overwrite(synthetic, tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("user data")
    assert main(["bake", str(synthetic), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--overwrite" in err[0] and str(out) in err[0]
    assert (out / "keep.txt").read_text() == "user data"


def test_cli_bake_overwrites_when_asked(synthetic, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "stale.txt").write_text("old")
    photo = load_scene(synthetic).photos[0].id
    # fxtex never deletes a file it did not write, even with --overwrite (issue 9.1)
    assert main(["bake", str(synthetic), "-o", str(out), "--overwrite", "--photos", photo]) == 2
    assert (out / "stale.txt").read_text() == "old"
    (out / "stale.txt").unlink()
    assert main(["bake", str(synthetic), "-o", str(out), "--photos", photo]) == 0
    assert main(["bake", str(synthetic), "-o", str(out), "--overwrite", "--photos", photo]) == 0
    assert (out / "model.obj").exists()


def test_cli_bake_options_reach_the_settings(synthetic, tmp_path):
    out = tmp_path / "out"
    assert main(["bake", str(synthetic), "-o", str(out), "--texel-size", "0.5", "--max-incidence-deg", "70"]) == 0
    settings = json.loads((out / "report.json").read_text())["settings"]
    assert settings["texel_size"] == 0.5 and settings["max_incidence_deg"] == 70.0


def test_a_subset_is_still_occluded_by_the_rest(baked, gl):
    """Baking one facade alone marks the same texels occluded as baking all of them."""
    busiest = max(baked.samples, key=lambda f: sum(int((s.rgba[..., 3] == STATUS_OCCLUDED).sum()) for s in baked.samples[f]))
    alone = bake(baked.scene, facade_ids=[busiest], keep_samples=True, gl=gl)
    full = {s.photo: s.rgba[..., 3] for s in baked.samples[busiest]}
    part = {s.photo: s.rgba[..., 3] for s in alone.samples[busiest]}
    assert full.keys() == part.keys()
    assert any((a == STATUS_OCCLUDED).any() for a in full.values())
    for k in full:
        assert (full[k] == part[k]).mean() > 0.999
