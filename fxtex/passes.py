"""``post_passes``: the passes over every photo's samples between the resample and the mosaic
(trim, colour balance, consensus; issue 4), run on groups of whole buildings so that a pass's input
and output are never both the whole city's (issue 14 point 5), with the result of each pass run on
every facade at once. ``pipeline.bake`` calls it; its mosaic stage uses the same groups."""
from __future__ import annotations

import logging

import numpy as np

from .gl.context import GLContext
from .heap import release_free_heap
from .settings import BakeSettings
from .stages.balance import balance_samples, overlap_statistics, solve_gains
from .stages.consensus import consensus_samples
from .stages.mosaic import FacadeSample
from .stages.trim import trim_samples

log = logging.getLogger(__name__)

#: post_passes runs each pass on groups of whole buildings holding about this many bytes of samples
#: (rgba), freeing a group's input once its output exists: a pass's input and output are never both
#: the whole city's (issue 14 point 5; a facade's samples depend on its building's only, the same
#: fact that keeps chunked bakes identical)
PASS_GROUP_BYTES = 48 << 20     # realistic city: 8 groups; 96 MiB peaked 115 MiB higher, at the same CPU


def post_passes(gl: GLContext, samples: dict[int, list[FacadeSample]], masks: list[np.ndarray],
                settings: BakeSettings, n_photos: int, gains, timer,
                pools: dict[int, int] | None = None) -> dict[int, list[FacadeSample]]:
    """The passes over every photo's samples (issue 4), in order, each switchable; all off leaves
    the samples as resampled (master + fill). Each takes and returns {facade: [FacadeSample]}
    (new arrays; STATUS_* alphas updated). Blending, the fourth, is the mosaic itself. pools :
    {facade: building}, over which the consensus learns occluder colours (consensus.py).

    Peak memory (issue 14 point 5): ``samples`` is taken over (the caller's dict is left empty), and
    each pass runs on groups of whole pools (``pass_groups``, PASS_GROUP_BYTES), a group's input
    dropped once its output exists; the colour gains are solved over every facade first (as
    balance_samples does), so the result is that of each pass run on all facades at once."""
    order = list(samples)
    samples, given = dict(samples), samples
    given.clear()
    groups = pass_groups(samples, pools)
    if settings.trim:
        with timer.stage("trim"):
            samples = _by_group(groups, samples, lambda part: trim_samples(gl, part, masks, settings))
    if settings.balance and gains is None:
        with timer.stage("balance"):
            stats = overlap_statistics(samples, masks)
            gains = solve_gains(stats, n_photos)
            log.info("colour balance: %d overlaps, gains %.3f .. %.3f", len(stats), float(gains.min()), float(gains.max()))

    def balance_consensus(part: dict[int, list[FacadeSample]]) -> dict[int, list[FacadeSample]]:
        if settings.balance:
            with timer.stage("balance"):
                part = balance_samples(gl, part, masks, settings, n_photos=n_photos, gains=gains)
        if settings.consensus:
            with timer.stage("consensus"):
                part = consensus_samples(gl, part, masks, settings, pools=pools)
        return part

    if settings.balance or settings.consensus:
        samples = _by_group(groups, samples, balance_consensus)
    return {fid: samples[fid] for fid in order}


def pass_groups(samples: dict[int, list[FacadeSample]], pools: dict[int, int] | None) -> list[list[int]]:
    """The facades of ``samples`` in groups of whole pools (a facade alone without ``pools``), in
    first-seen order, a pool joining the current group unless that would take it past
    PASS_GROUP_BYTES of rgba (a larger pool is a group of its own)."""
    by_pool: dict[int, list[int]] = {}
    for fid in samples:
        by_pool.setdefault(fid if pools is None else pools[fid], []).append(fid)
    groups: list[list[int]] = []
    size = 0
    for fids in by_pool.values():
        n = sum(int(s.rgba.nbytes) for fid in fids for s in samples[fid])
        if not groups or (size + n > PASS_GROUP_BYTES and groups[-1]):
            groups.append([])
            size = 0
        groups[-1] += fids
        size += n
    return groups


def _by_group(groups: list[list[int]], samples: dict[int, list[FacadeSample]], run) -> dict[int, list[FacadeSample]]:
    """``run`` on each group's samples in turn, emptying ``samples`` as it goes; the union of the results."""
    out: dict[int, list[FacadeSample]] = {}
    for group in groups:
        part = {fid: samples.pop(fid) for fid in group}
        out.update(run(part))
        del part
        release_free_heap()     # the group's freed arrays: holes the next group's may not fit
    return out
