"""Scores a bake against the ground truth of a synthetic scene (fxtex.synth), with oracles that do
not use fxtex's renderer: visibility by ray casting (``Truth.visible``), true colours from the
truth textures (``Truth.sample_lowpass``).

Takes a BakeResult (fxtex.pipeline.bake) and the scene's ``Truth`` (load_truth); gives an
``Evaluation`` (``evaluate_bake``).

Figures, over a seeded random sample of polygon texels of every baked wall and roof:
- coverage: covered texels / texels that some photo can see (oracle: in frame, facing, incidence
  below the bake's max_incidence_deg, unhidden by any scene triangle);
- PSNR (dB) of covered texels against the true texture low-pass filtered to the photos'
  resolution (Gaussian, sigma = 0.5 x max(texel size, the facade's mean ground sampling distance));
- leak: share of covered texels whose luminance differs from the truth's by more than
  LEAK_LUMINANCE (they show another surface)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..camera import incidence_angle
from ..mosaic import NO_PHOTO
from .truth import Truth

if TYPE_CHECKING:  # annotation only: pipeline -> consensus imports LEAK_LUMINANCE from here, so no runtime import back
    from ..pipeline import BakeResult

#: luminance difference (of 1.0 = white) above which a covered texel counts as a leak
LEAK_LUMINANCE = 0.25
_LUMA = np.array([0.2126, 0.7152, 0.0722])


@dataclass
class Evaluation:
    texels: int = 0                 # sampled polygon texels (with a truth face)
    seeable: int = 0                # ... that some photo can see
    covered: int = 0                # ... that the bake covers
    covered_seeable: int = 0
    psnr_db: float = float("nan")
    leak_rate: float = float("nan")
    per_facade: dict[int, dict] = field(default_factory=dict)

    @property
    def coverage(self) -> float:
        return self.covered_seeable / self.seeable if self.seeable else float("nan")

    def summary(self) -> str:
        return (f"coverage {100 * self.coverage:.2f}% of {self.seeable} seeable texels, "
                f"PSNR {self.psnr_db:.2f} dB, leak {100 * self.leak_rate:.3f}% of {self.covered} covered")


def evaluate_bake(result: BakeResult, truth: Truth, texels_per_facade: int = 400, seed: int = 0,
                  facade_ids=None) -> Evaluation:
    """Evaluate ``result`` (from bake()) against ``truth`` (fxtex.synth.load_truth)."""
    rng = np.random.default_rng(seed)
    settings = result.settings
    ev = Evaluation()
    sq_err, n_err, leaks = 0.0, 0, 0
    facades = {f.id: f for f in result.facades}
    ids = sorted(result.textures) if facade_ids is None else facade_ids
    for fid in ids:
        fa = facades[fid]
        tex = result.textures[fid]
        rows, cols = np.nonzero(tex.mask)
        if rows.size == 0:
            continue
        pick = rng.choice(rows.size, size=min(texels_per_facade, rows.size), replace=False)
        rows, cols = rows[pick], cols[pick]
        pts = fa.texel_centres()[rows, cols]
        normals = np.broadcast_to(fa.normal, pts.shape)
        has_truth = truth.face_at(pts, normals) >= 0
        seeable = np.zeros(len(pts), bool)
        for c in truth.cameras:
            inc = incidence_angle(pts, fa.normal, c.position)
            cand = has_truth & (inc < settings.max_incidence_deg) & ~seeable
            if cand.any():
                idx = np.flatnonzero(cand)
                seeable[idx] = truth.visible(pts[idx], c.label, normals[idx])
        covered = (tex.source[rows, cols] != NO_PHOTO) & has_truth
        gsds = [g for (_, g) in (result.photo_means or {}).get(fid, {}).values() if np.isfinite(g)]
        sigma = 0.5 * max(fa.texel_size, float(np.mean(gsds)) if gsds else fa.texel_size)
        ref = truth.sample_lowpass(pts[covered], normals[covered], sigma)
        got = tex.rgba[rows[covered], cols[covered], :3].astype(np.float64)
        ok = np.isfinite(ref).all(axis=1)
        err = got[ok] - ref[ok]
        sq_err += float((err ** 2).sum())
        n_err += int(err.size)
        leak = np.abs((err @ _LUMA) / 255.0) > LEAK_LUMINANCE
        leaks += int(leak.sum())
        ev.texels += int(has_truth.sum())
        ev.seeable += int(seeable.sum())
        ev.covered += int(ok.sum())
        ev.covered_seeable += int((covered & seeable).sum())
        ev.per_facade[fid] = {"seeable": int(seeable.sum()), "covered_seeable": int((covered & seeable).sum()),
                              "covered": int(ok.sum()), "leaks": int(leak.sum()),
                              "rmse": float(np.sqrt((err ** 2).mean())) if err.size else float("nan")}
    if n_err:
        mse = sq_err / n_err
        ev.psnr_db = float(10 * np.log10(255.0 ** 2 / mse)) if mse > 0 else float("inf")
        ev.leak_rate = leaks / ev.covered
    return ev
