"""NCC border trimming against the ground truth: leak in the border band and coverage, without and
with trimming, and what the pass costs.

    .venv/bin/python benchmarks/trim_quality.py [--cache DIR] [--seed N] [--size small|test]

A synthetic scene (fxtex.synth) whose exterior.txt carries orientation errors (positions off by
0.3 m, angles by 0.02 degrees, Gaussian per axis; the photos were taken from the true poses) is
baked twice with every other issue-4 pass off: trim=False and trim=True. Figures:

band     the polygon texels that the bake *without* trimming covers from a photo whose sample has
         an occluded polygon texel within BAND_TEXELS (10) texels (distance.py's exact reference);
         the same texels are scored in both bakes.
leak     (the figure trimming is judged by) a covered band texel whose luminance differs by more
         than evaluate.LEAK_LUMINANCE (0.25) from the true texture *at the point its photo shows
         there*: the written pose projects the texel centre to a pixel; the true pose's ray through
         that pixel meets the facade plane at X'; the truth is sampled (low-passed as in
         evaluate.py) at X'. So a texture that is merely shifted by the orientation error is not a
         leak, and a texel showing another surface (an occluder's edge) that looks different is.
plain    evaluate.py's leak definition on the same texels: against the truth at the texel itself.
         Under orientation errors every texture is shifted by ~2 texels, so every shifted window
         edge counts here, inside the band or not; trimming cannot change that floor (even an
         oracle that removes exactly the texels showing another surface moves it by < 10 %).
other    share of covered band texels whose photo shows another surface there (X' hidden in the
         true photo by the ray-cast oracle, or on another face), whatever its colour.
coverage evaluate_bake's coverage (covered / seeable texels, seeded sample of 400 per facade).
time     the trim stage of bake() (GPU pass, seconds) and the plain bake's total, both warm."""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from fxtex.camera import Camera, ExteriorOrientation, pixel_to_ray, project  # noqa: E402
from fxtex.pipeline import bake  # noqa: E402
from fxtex.stages.distance import distance_to_area_reference  # noqa: E402
from fxtex.stages.mosaic import NO_PHOTO  # noqa: E402
from fxtex.stages.resample import STATUS_OCCLUDED  # noqa: E402
from fxtex.synth.evaluate import LEAK_LUMINANCE, evaluate_bake  # noqa: E402

#: width of the border band that is scored, texels
BAND_TEXELS = 10
#: the orientation errors of the experiment (issue 4, "Done when")
POSITION_NOISE_M = 0.3
ANGLE_NOISE_DEG = 0.02
#: every other post-resample pass off: the experiment isolates trimming
PLAIN = dict(trim=False, balance=False, consensus=False, blend=False)
_LUMA = np.array([0.2126, 0.7152, 0.0722])

SIZES = {
    # the test's scene (tests/test_trim.py): ~7 s to write, ~1 s per bake
    "test": dict(n_buildings=6, width=800, height=600, photos_per_direction=2),
    "small": dict(n_buildings=9, width=1600, height=1200, photos_per_direction=3),
}


def spec_for(size: str, seed: int):
    from fxtex.synth import SynthSpec

    return SynthSpec(**SIZES[size], seed=seed, position_noise_m=POSITION_NOISE_M, angle_noise_deg=ANGLE_NOISE_DEG)


def border_band(result, band_texels: int = BAND_TEXELS) -> dict[int, np.ndarray]:
    """{facade id: (h, w) bool}: covered polygon texels within band_texels of an occluded polygon
    texel of the sample that supplied them. result : a BakeResult with keep_samples."""
    out = {}
    for fid, tex in result.textures.items():
        band = np.zeros(tex.mask.shape, bool)
        for s in result.samples[fid]:
            occ = (s.rgba[..., 3] == STATUS_OCCLUDED) & tex.mask
            if occ.any():
                d = distance_to_area_reference(occ, band_texels + 1)
                band |= (tex.source == s.photo) & (d <= band_texels) & tex.mask
        if band.any():
            out[fid] = band
    return out


def _shown_point(scene, truth, facade, photo: int, points: np.ndarray):
    """X' (n, 3): where the true pose's ray through the pixel that the written pose projects
    ``points`` to meets the facade plane; and whether the true photo shows X' on the same face."""
    ph = scene.photos[photo]
    written = ph.camera
    tc = truth.camera(ph.id)
    true_cam = Camera(written.calibration, ExteriorOrientation(tc.position, tc.rotation))
    uv = project(points, written)[:, :2]
    c, d = pixel_to_ray(uv, true_cam)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = ((points - c) @ facade.normal) / (d @ facade.normal)
    shown = c + d * t[:, None]
    normals = np.broadcast_to(facade.normal, shown.shape)
    ok = np.isfinite(shown).all(axis=1)
    same = np.zeros(len(points), bool)
    if ok.any():
        idx = np.flatnonzero(ok)
        same[idx] = (truth.visible(shown[idx], ph.id, normals[idx])
                     & (truth.face_at(shown[idx], normals[idx]) == truth.face_at(points[idx], normals[idx])))
    return shown, same


def band_figures(result, truth, band: dict[int, np.ndarray], max_texels: int | None = None, seed: int = 0) -> dict:
    """leak / plain / other (module docstring) over the covered texels of ``band`` in ``result``;
    max_texels : score a seeded random subset of at most this many band texels per facade."""
    rng = np.random.default_rng(seed)
    facades = {f.id: f for f in result.facades}
    n = leak = plain = other = 0
    for fid in sorted(band):
        fa, tex = facades[fid], result.textures[fid]
        rows, cols = np.nonzero(band[fid])
        if max_texels is not None and rows.size > max_texels:
            pick = np.sort(rng.choice(rows.size, max_texels, replace=False))
            rows, cols = rows[pick], cols[pick]
        covered = tex.source[rows, cols] != NO_PHOTO
        rows, cols = rows[covered], cols[covered]
        gsds = [g for (_, g) in (result.photo_means or {}).get(fid, {}).values() if np.isfinite(g)]
        sigma = 0.5 * max(fa.texel_size, float(np.mean(gsds)) if gsds else fa.texel_size)
        pts = fa.texel_centres()[rows, cols]
        normals = np.broadcast_to(fa.normal, pts.shape)
        lum = tex.rgba[rows, cols, :3].astype(np.float64) @ _LUMA / 255.0
        at_texel = truth.sample_lowpass(pts, normals, sigma) @ _LUMA / 255.0
        src = tex.source[rows, cols]
        for p in np.unique(src):
            sel = src == p
            shown, same = _shown_point(result.scene, truth, fa, int(p), pts[sel])
            at_shown = truth.sample_lowpass(shown, normals[sel], sigma) @ _LUMA / 255.0
            ok = np.isfinite(at_shown) & np.isfinite(at_texel[sel])
            n += int(ok.sum())
            leak += int((ok & (np.abs(lum[sel] - at_shown) > LEAK_LUMINANCE)).sum())
            plain += int((ok & (np.abs(lum[sel] - at_texel[sel]) > LEAK_LUMINANCE)).sum())
            other += int((ok & ~same).sum())
    return {"texels": n, "leak": leak / n if n else float("nan"), "plain": plain / n if n else float("nan"),
            "other": other / n if n else float("nan")}


def measure(scene, truth, gl, max_texels: int | None = None, timing: bool = False, **trim_settings) -> dict:
    """Bake ``scene`` without and with trimming (other passes off); the figures of both. timing :
    bake both once more, warm (shaders compiled), for bake_s (plain bake) and trim_s (trim stage)."""
    base_settings = replace(scene.settings, **PLAIN)
    trim_settings = replace(base_settings, trim=True, **trim_settings)
    base = bake(scene, base_settings, keep_samples=True, gl=gl)
    trimmed = bake(scene, trim_settings, gl=gl)
    band = border_band(base)
    out = {"band_texels": int(sum(b.sum() for b in band.values())), "bake_s": float("nan"),
           "trim_s": trimmed.timings.get("trim", float("nan"))}
    if timing:
        t = time.perf_counter()
        bake(scene, base_settings, gl=gl)
        out["bake_s"] = time.perf_counter() - t
        out["trim_s"] = bake(scene, trim_settings, gl=gl).timings["trim"]
    for name, res in (("without", base), ("with", trimmed)):
        out[name] = band_figures(res, truth, band, max_texels)
        out[name]["coverage"] = evaluate_bake(res, truth, texels_per_facade=400, seed=1).coverage
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "fxtex-bench"))
    ap.add_argument("--size", default="small", choices=sorted(SIZES))
    ap.add_argument("--seed", type=int, default=11)
    args = ap.parse_args()
    from common import cached_scene

    from fxtex.gl import GLContext
    from fxtex.scene.load import load_scene
    from fxtex.synth import load_truth

    root = cached_scene(Path(args.cache) / f"trim-{args.size}-seed{args.seed}", spec_for(args.size, args.seed))
    gl = GLContext.shared()
    scene, truth = load_scene(root), load_truth(root / "truth")
    r = measure(scene, truth, gl, timing=True)
    print(f"renderer: {gl.renderer}; {os.cpu_count()} CPUs; scene {root.name}: {len(scene.photos)} photos, "
          f"orientation errors {POSITION_NOISE_M} m / {ANGLE_NOISE_DEG} deg")
    print(f"band: {r['band_texels']} texels within {BAND_TEXELS} texels of an occluded area")
    print(f"{'':10s} {'leak':>8s} {'plain':>8s} {'other':>8s} {'coverage':>9s}")
    for name in ("without", "with"):
        f = r[name]
        print(f"{name:10s} {100 * f['leak']:7.3f}% {100 * f['plain']:7.2f}% {100 * f['other']:7.2f}% {100 * f['coverage']:8.2f}%")
    w, t = r["without"], r["with"]
    print(f"leak cut by {100 * (1 - t['leak'] / w['leak']):.0f}%; coverage {100 * (t['coverage'] - w['coverage']):+.2f} points")
    print(f"time (warm): trim pass {r['trim_s']:.2f} s; the plain bake {r['bake_s']:.2f} s "
          f"(+{100 * r['trim_s'] / r['bake_s']:.0f}%)")


if __name__ == "__main__":
    main()
