"""``fxtex register SCENE -o FILE``: refine every photo's orientation against the building model
and write them in the scene's own Omega-Phi-Kappa format (same PhotoIDs, columns and header
lines: a file to feed back into the photogrammetry software, or to ``fxtex bake --exterior``).

Prints per photo the correction (dX dY dZ in metres, d-omega d-phi d-kappa in degrees) and the
image-space residual before and after; a photo whose refinement the fit refused or did not try
(it keeps its published orientation: its line is written as it was) is a ``fxtex: warning:`` line
and the exit status is 3. Bad input exits 2. (``fxtex bake`` names such photos too, but they are
no warning there: they are baked from their published orientation, as without registration.)"""
from __future__ import annotations

import math
import os
import sys
from dataclasses import fields, replace
from pathlib import Path

from .. import farm
from ..errors import OutputError
from ..output.outdir import scene_inputs
from ..registration import fit
from ..scene.formats.opk import write_opk
from ..settings import BakeSettings, help_of
from .bake import EXIT_WARNINGS, _progress, settings_from_flags


def register(sub) -> None:
    """Add ``fxtex register``."""
    p = sub.add_parser("register", help="refine the photos' orientations against the model; write them as Omega Phi Kappa",
                       description="Fit every photo's exterior orientation to the building model and write the refined "
                                   "orientations in the scene's Omega-Phi-Kappa format (same PhotoIDs and columns, "
                                   "r11..r33 included). Use the file with `fxtex bake --exterior FILE`.")
    p.add_argument("scene", help="scene folder (scene.toml)")
    p.add_argument("-o", "--out", required=True, metavar="FILE", help="Omega-Phi-Kappa file to write (atomically)")
    p.add_argument("--overwrite", action="store_true", help="replace FILE if it exists")
    for f in fields(BakeSettings):
        if f.name.startswith("register_"):
            p.add_argument(f"--{f.name.replace('_', '-')}", dest=f.name, default=None, metavar=f.name.upper(),
                           help=f"{help_of(f.name)} (default: scene.toml [bake], else {f.default:g})")
    p.set_defaults(func=run_register)


def _num(x, spec: str) -> str:
    return format(x, spec) if x is not None and math.isfinite(x) else "-"


def format_registration(result) -> list[str]:
    """The table ``fxtex register`` prints: a header, then one line per photo."""
    header = ("photo                        dX m     dY m     dZ m  domega deg  dphi deg  dkappa deg  "
              "residual px before -> after  kept")
    lines = [header]
    for p in result.photos:
        dx, dy, dz = p.d_position_m
        do, dp, dk = p.d_angles_deg
        kept = "yes" if p.kept else f"no ({p.reason or 'refused'})"
        lines.append(f"{p.photo:<24} {dx:+8.3f} {dy:+8.3f} {dz:+8.3f}  {do:+10.4f} {dp:+9.4f} {dk:+11.4f}  "
                     f"{_num(p.residual_before_px, '12.3f')} -> {_num(p.residual_after_px, '<8.3f')}  {kept}")
    return lines


def run_register(args) -> int:
    overrides, _ = settings_from_flags(args)          # bad values fail before the scene is read
    out = Path(args.out)
    scene, skipped = farm.load_scene_lenient(args.scene)
    template = scene.files.get("exterior")
    files, _ = scene_inputs(scene)
    real = os.path.realpath(out)
    if any(os.path.realpath(f) == real for f in files):
        raise OutputError(f"{out}: is an input of the scene; fxtex never writes into its inputs: choose another file")
    if out.is_dir():
        raise OutputError(f"{out}: is a folder; expected the Omega-Phi-Kappa file to write")
    if (out.exists() or out.is_symlink()) and not args.overwrite:
        raise OutputError(f"{out}: exists; pass --overwrite to replace it")
    if not out.parent.is_dir():
        raise OutputError(f"{out.parent}: no such folder")
    settings = replace(scene.settings, **overrides)
    result = fit.register(scene, settings, progress=_progress())
    write_opk(out, result.orientations, template=template)
    sys.stdout.write("\n".join(format_registration(result)) + "\n")
    warnings = [f"{s['file']}: {s['reason']} (photo {s['photo']} skipped; its line is written unchanged)" for s in skipped]
    warnings += [f"registration: photo {p.photo} keeps its published orientation ({p.reason or 'refused'})"
                 for p in result.refused]
    for w in warnings:
        print(f"fxtex: warning: {w}", file=sys.stderr)
    print(f"registered {len(result.photos) - len(result.refused)} of {len(result.photos)} photos in "
          f"{result.seconds:.1f} s -> {out}")
    return EXIT_WARNINGS if warnings else 0
