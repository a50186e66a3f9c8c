"""Unseen-through-occluder marking (issue 15 point 3, fxtex/stages/occluder.py steps 6-8): the
colours the vote rejects on a building mark the same colours elsewhere on it, where no vote can
help (every photo shows the tree, or only one or two photos see the texel)."""
from dataclasses import replace

import numpy as np
import pytest

from fxtex.errors import SceneError
from fxtex.settings import BakeSettings, validate_settings
from fxtex.stages import cielab, consensus, consensus_common, occluder
from fxtex.stages.cielab import N_LAB_BINS, lab_bins, occluder_share_table
from fxtex.stages.consensus import consensus_samples
from fxtex.stages.mosaic import FacadeSample
from fxtex.stages.resample import STATUS_OCCLUDED, STATUS_REJECTED, STATUS_USABLE

ON = BakeSettings(consensus=True, consensus_occluder_holes=True)
OFF = replace(ON, consensus_occluder_holes=False)
TREE = (40, 86, 34)     # foliage green, CIE76 > 50 from the wall


def _wall(rng, h=40, w=60):
    yy, xx = np.mgrid[0:h, 0:w]
    base = np.array([196.0, 178.0, 150.0])
    return base + 14 * np.sin(xx / 4.0)[..., None] + 10 * np.cos(yy / 5.0)[..., None]


def _photos(rng, wall, k, noise=2.5):
    h, w = wall.shape[:2]
    out = np.empty((k, h, w, 4), np.uint8)
    out[..., :3] = np.clip(np.rint(wall[None] + rng.normal(0, noise, (k, h, w, 3))), 0, 255)
    out[..., 3] = STATUS_USABLE
    return out


def _disc(shape, centre, radius):
    yy, xx = np.mgrid[0:shape[0], 0:shape[1]]
    return (yy - centre[0]) ** 2 + (xx - centre[1]) ** 2 <= radius ** 2


def _tree(stack, k, where, rng):
    """Paint a foliage blob (a little texture) into photo k's sample at ``where``."""
    n = int(where.sum())
    stack[k, where, :3] = np.clip(np.array(TREE) * (1 + 0.1 * rng.standard_normal((n, 1))), 0, 255)


def _samples(stacks):
    return {fid: [FacadeSample(i, s.copy(), 1.0, 30.0, 0.1) for i, s in enumerate(st)] for fid, st in stacks.items()}


def _rejected(out, fid):
    return np.stack([s.rgba[..., 3] == STATUS_REJECTED for s in out[fid]])


def _scene(rng):
    """Facade 0, four photos: at A one photo shows a tree (the vote rejects it: the evidence); at B
    every photo shows the tree (the vote keeps it); at C three of four show it (the vote elects
    it, the one wall sample is rejected). Facade 1 (same building), two photos: at D one shows it.
    The trees cover a few per cent of the building, as in a street (OCCLUDER_BASE_FACTOR)."""
    wall = _wall(rng, 80, 120)
    shape = wall.shape[:2]
    a, b, c = _disc(shape, (12, 12), 7), _disc(shape, (26, 44), 7), _disc(shape, (28, 16), 5)
    s0 = _photos(rng, wall, 4)
    _tree(s0, 1, a, rng)
    for k in range(4):
        _tree(s0, k, b, rng)
    for k in (0, 2, 3):
        _tree(s0, k, c, rng)
    s1 = _photos(rng, wall, 2)
    d = _disc(shape, (20, 30), 6)
    _tree(s1, 0, d, rng)
    masks = {0: np.ones(shape, bool), 1: np.ones(shape, bool)}
    return {0: s0, 1: s1}, masks, {"a": a, "b": b, "c": c, "d": d}


def test_texels_every_photo_sees_through_a_tree_become_holes(gl_clean):
    rng = np.random.default_rng(1)
    stacks, masks, r = _scene(rng)
    off = consensus_samples(gl_clean, _samples(stacks), masks, OFF, pools={0: 0, 1: 0})
    on = consensus_samples(gl_clean, _samples(stacks), masks, ON, pools={0: 0, 1: 0})
    rej_off, rej_on = _rejected(off, 0), _rejected(on, 0)
    # the vote alone: A rejected in photo 1, B kept in every photo, C: the wall sample rejected
    assert rej_off[1][r["a"]].mean() > 0.9 and not rej_off[:, r["b"]].any()
    assert rej_off[1][r["c"]].mean() > 0.9 and not rej_off[[0, 2, 3]][:, r["c"]].any()
    # with the marking: B has no usable sample left (a hole for the hole policy) ...
    usable_on = np.stack([s.rgba[..., 3] == STATUS_USABLE for s in on[0]])
    inner_b = _disc(r["b"].shape, (26, 44), 5)
    assert not usable_on[:, inner_b].any()
    # ... at C the tree samples go and the one wall sample comes back ...
    inner_c = _disc(r["c"].shape, (28, 16), 3)
    assert rej_on[[0, 2, 3]][:, inner_c].all() and usable_on[1][inner_c].all()
    # ... and the wall elsewhere is untouched (a little halo at the blobs' outline at most)
    near = np.zeros_like(r["a"])
    for key in "abc":
        near |= _disc(r[key].shape, *{"a": ((12, 12), 9), "b": ((26, 44), 9), "c": ((28, 16), 7)}[key])
    assert not rej_on[:, ~near].any()
    # coverage recomputed
    assert on[0][0].coverage == pytest.approx(usable_on[0].mean())


def test_a_texel_two_photos_see_loses_the_tree_and_keeps_the_wall(gl_clean):
    """Facade 1 has no vote (two photos); its building's other facade taught the tree's colour."""
    rng = np.random.default_rng(2)
    stacks, masks, r = _scene(rng)
    on = consensus_samples(gl_clean, _samples(stacks), masks, ON, pools={0: 0, 1: 0})
    rej = _rejected(on, 1)
    inner = _disc(r["d"].shape, (20, 30), 4)
    assert rej[0][inner].all() and not rej[1].any()
    assert not rej[0][~_disc(r["d"].shape, (20, 30), 8)].any()
    # in another building (pool) the same facade has nothing to learn from: unchanged
    alone = consensus_samples(gl_clean, _samples(stacks), masks, ON, pools={0: 0, 1: 1})
    for s, before in zip(alone[1], stacks[1]):
        np.testing.assert_array_equal(s.rgba, before)


def test_without_rejections_to_learn_from_nothing_changes(gl_clean):
    rng = np.random.default_rng(3)
    wall = _wall(rng)
    stack = _photos(rng, wall, 4)
    other = _photos(rng, wall, 2)
    mask = np.ones(wall.shape[:2], bool)
    stack[..., 3] = np.where(rng.random(stack.shape[:3]) < 0.9, STATUS_USABLE, STATUS_OCCLUDED)
    on = consensus_samples(gl_clean, _samples({0: stack, 1: other}), {0: mask, 1: mask}, ON)
    off = consensus_samples(gl_clean, _samples({0: stack, 1: other}), {0: mask, 1: mask}, OFF)
    for fid in (0, 1):
        for a, b in zip(on[fid], off[fid]):
            np.testing.assert_array_equal(a.rgba, b.rgba)
            assert a.coverage == b.coverage


def test_the_share_table_needs_evidence_and_measures_the_share():
    colours = np.array([TREE, (196, 178, 150)], np.uint8)
    tree, wall = lab_bins(colours)
    rejected = np.zeros(N_LAB_BINS, np.int64)
    kept = np.zeros(N_LAB_BINS, np.int64)
    rejected[tree], kept[tree] = 40, 60
    rejected[wall], kept[wall] = 5, 100_000
    share = occluder_share_table(rejected, kept)
    assert share[tree] == pytest.approx(0.4)
    assert share[wall] == 0.0                 # 5 < OCCLUDER_MIN_EVIDENCE
    rejected[wall] = 50
    assert occluder_share_table(rejected, kept)[wall] == pytest.approx(50 / 100_050)
    # the 3 x 3 x 3 bins around count too
    assert occluder_share_table(rejected, kept, min_evidence=1)[tree + 1] == pytest.approx(0.4)


def test_lab_bins_are_the_documented_cells():
    lab = cielab.srgb_to_lab(np.array([TREE], np.uint8))[0]
    q = np.floor(lab / cielab.OCCLUDER_BIN_DELTA_E).astype(int)
    want = (q[0] * 26 + q[1] + 13) * 26 + q[2] + 13
    assert lab_bins(np.array([TREE], np.uint8))[0] == want
    assert lab_bins(np.array([[0, 255, 0], [0, 0, 255], [255, 255, 255]], np.uint8)).max() < N_LAB_BINS


def test_the_share_setting_is_checked():
    with pytest.raises(SceneError, match="consensus_occluder_share"):
        validate_settings({"consensus_occluder_share": 0.0}, lambda k: "scene.toml:3")
    with pytest.raises(SceneError, match="consensus_occluder_share"):
        validate_settings({"consensus_occluder_share": 1.5}, lambda k: "scene.toml:3")
    assert validate_settings({"consensus_occluder_share": 0.1}, lambda k: "x").consensus_occluder_share == 0.1


def test_a_misregistered_photo_does_not_turn_the_walls_colours_foreign(gl_clean):
    """Photo 3 is shifted by 4 texels on a wall of strong stripes: the vote rejects it along every
    stripe edge, wall colours and all; the marking rejects nothing more (the pool's own rate of
    rejection raises the bar) and leaves no texel without a sample."""
    rng = np.random.default_rng(5)
    h, w = 60, 90
    xx = np.mgrid[0:h, 0:w + 8][1]
    wall = np.where(((xx // 6) % 2)[..., None] == 1, [200.0, 190.0, 170.0], [60.0, 60.0, 70.0])
    stack = _photos(rng, wall[:, 4:4 + w], 4)
    stack[3, ..., :3] = _photos(rng, wall[:, 0:w], 1)[0, ..., :3]
    mask = np.ones((h, w), bool)
    off = consensus_samples(gl_clean, _samples({0: stack}), {0: mask}, OFF)
    on = consensus_samples(gl_clean, _samples({0: stack}), {0: mask}, ON)
    assert _rejected(off, 0)[3].mean() > 0.3
    np.testing.assert_array_equal(_rejected(on, 0), _rejected(off, 0))


@pytest.mark.parametrize("k", [1, 2, 3, 5, 8, 33])
def test_gpu_pass_equals_numpy_reference(gl_clean, k):
    """Steps 7-8 on random stacks (random shares, statuses, vote rejections, polygon mask): the
    GPU's final rejections equal occluder_reference's wherever no sample's 3 x 3 mean share lies
    within OCCLUDER_GPU_TOLERANCE of the limit."""
    rng = np.random.default_rng(200 + k)
    h, w = 23, 37
    rgba = rng.integers(0, 256, (k, h, w, 4)).astype(np.uint8)
    rgba[..., 3] = np.where(rng.random((k, h, w)) < 0.8, STATUS_USABLE, STATUS_OCCLUDED)
    mask = rng.random((h, w)) < 0.9
    usable = (rgba[..., 3] == STATUS_USABLE) & mask[None]
    vote = usable & (rng.random((k, h, w)) < 0.2)
    share = rng.random(N_LAB_BINS) ** 3
    limit = 0.2
    ref, _ = occluder.occluder_reference(rgba, mask, vote, share, limit)
    bins = cielab.sample_bins(rgba, usable)
    score = np.where(bins >= 0, share[np.maximum(bins, 0)], -1.0).astype(np.float32)
    got = occluder.occluder_gpu(gl_clean, {7: (score, vote, limit)})[7]
    mean = consensus_common._box_mean(np.where(usable, share[np.maximum(bins, 0)], 0.0), usable, 1)
    clear = ~(np.abs(mean - limit) <= occluder.OCCLUDER_GPU_TOLERANCE).any(axis=0)
    assert clear.mean() > 0.99
    np.testing.assert_array_equal(got[:, clear], ref[:, clear])
    assert ref.any() and (~ref & usable).any()     # the stacks exercise both outcomes


def test_gpu_pass_in_bands_and_batches_gives_each_facade_its_own_result(gl_clean, monkeypatch):
    rng = np.random.default_rng(9)
    inputs, want = {}, {}
    for key, (k, h, w) in enumerate([(4, 61, 37), (2, 9, 13), (9, 20, 20)]):
        rgba = rng.integers(0, 256, (k, h, w, 4)).astype(np.uint8)
        rgba[..., 3] = STATUS_USABLE
        mask = np.ones((h, w), bool)
        vote = rng.random((k, h, w)) < 0.2
        share = rng.random(N_LAB_BINS) ** 3
        want[key] = occluder.occluder_reference(rgba, mask, vote, share, 0.25)[0]
        bins = cielab.sample_bins(rgba, np.ones((k, h, w), bool))
        inputs[key] = (share[bins].astype(np.float32), vote, 0.25)
    monkeypatch.setattr(consensus_common, "MAX_DISPATCH_SAMPLE_TEXELS", 4 * 37 * 9)   # facade 0 in bands
    got = occluder.occluder_gpu(gl_clean, inputs)
    for key in inputs:
        np.testing.assert_array_equal(got[key], want[key])


def _steps_one_by_one(gl, stacks, masks, pools, settings):
    """consensus_samples' final alphas the long way, from the public pieces: the vote of every
    facade with enough photos (consensus_gpu: pass 2 on every tile), its building's histograms
    (sample_bins, vote_histograms), and the occluder pass on every tile of every facade
    (occluder_gpu)."""
    votes, hists = {}, {}
    for fid, stack in stacks.items():
        usable = (stack[..., 3] == STATUS_USABLE) & masks[fid][None]
        vote = (consensus.consensus_gpu(gl, stack, masks[fid], settings.consensus_min_photos,
                                        settings.consensus_max_delta_e).reject
                if len(stack) >= settings.consensus_min_photos else np.zeros(usable.shape, bool))
        bins = cielab.sample_bins(stack, usable)
        o, w = cielab.vote_histograms(bins, usable, vote, settings.consensus_min_photos)
        acc = hists.setdefault(pools[fid], [0, 0])
        acc[0], acc[1] = acc[0] + o, acc[1] + w
        votes[fid] = (vote, bins)
    inputs = {}
    for fid, (vote, bins) in votes.items():
        o, w = hists[pools[fid]]
        share = occluder_share_table(o, w)
        limit = max(settings.consensus_occluder_share, cielab.OCCLUDER_BASE_FACTOR * o.sum() / max(o.sum() + w.sum(), 1))
        score = np.where(bins >= 0, share[np.maximum(bins, 0)], -1.0).astype(np.float32)
        inputs[fid] = (score, vote, limit)
    final = occluder.occluder_gpu(gl, inputs)
    return {fid: np.where(final[fid], STATUS_REJECTED, stacks[fid][..., 3]) for fid in stacks}


def test_consensus_samples_equals_its_steps_done_one_by_one(gl_clean):
    """The bake's path (the vote's pass 2 and the occluder pass only on the tiles that can change,
    histograms from one bincount per facade, the vote's bits never unpacked and packed again) gives
    the same alphas, bit for bit, as the steps done one by one on every tile; with facades of one
    and two words of vote bits (33 photos), some without a vote, two buildings."""
    rng = np.random.default_rng(31)
    stacks, masks, _ = _scene(rng)
    pools = {0: 0, 1: 0}
    for fid, (k, h, w) in enumerate([(33, 30, 41), (5, 50, 70), (3, 19, 23), (2, 30, 30)], start=2):
        stack = _photos(rng, _wall(rng, h, w), k)
        for j in range(0, k, 4):     # trees in some photos: evidence, and where the vote keeps them
            _tree(stack, j, _disc((h, w), (rng.integers(h), rng.integers(w)), 4), rng)
        stack[..., 3] = np.where(rng.random((k, h, w)) < 0.9, STATUS_USABLE, STATUS_OCCLUDED)
        stacks[fid], masks[fid], pools[fid] = stack, rng.random((h, w)) < 0.95, fid % 2
    want = _steps_one_by_one(gl_clean, stacks, masks, pools, ON)
    got = consensus_samples(gl_clean, _samples(stacks), masks, ON, pools=pools)
    for fid, stack in stacks.items():
        alpha = np.stack([s.rgba[..., 3] for s in got[fid]])
        np.testing.assert_array_equal(alpha, want[fid])
        np.testing.assert_array_equal(np.stack([s.rgba[..., :3] for s in got[fid]]), stack[..., :3])
    changed = [fid for fid in stacks if (want[fid] != stacks[fid][..., 3]).any()]
    assert len(changed) >= 3 and not all((want[f] == STATUS_REJECTED).any(axis=0).all() for f in changed)


def test_texel_bins_are_lab_bins_of_every_texel():
    rng = np.random.default_rng(32)
    rgba = rng.integers(0, 256, (3, 17, 29, 4)).astype(np.uint8)
    usable = rng.random((3, 17, 29)) < 0.7
    bins = cielab.texel_bins(rgba)
    assert bins.dtype == np.int16 and bins.shape == usable.shape
    np.testing.assert_array_equal(bins.astype(np.int64), lab_bins(rgba[..., :3].reshape(-1, 3)).reshape(usable.shape))
    np.testing.assert_array_equal(np.where(usable, bins, -1), cielab.sample_bins(rgba, usable))
