"""The ``fxtex synth`` subcommand: ``register_cli(sub)`` adds it to an argparse subparsers object
(fxtex.cli_commands calls it); the command builds a ``SynthSpec`` from the preset and the options
and calls ``write_synthetic_scene``."""
from __future__ import annotations

from pathlib import Path

from ..errors import FxtexError
from .scene_files import write_synthetic_scene
from .spec import PRESETS, SynthSpec


def register_cli(sub) -> None:
    """Add ``fxtex synth OUT [--size S | --buildings N] [--photos-per-direction N] [--seed N] [--overwrite]``."""
    p = sub.add_parser("synth", help="write a synthetic city scene with known textures (the test oracle)",
                       description="Write a synthetic scene folder (scene.toml, buildings.obj, calibration.xml, exterior.txt, "
                                   "images/) with its ground truth in OUT/truth/. Needs OpenCV: pip install \"fxtex[synth]\".")
    p.add_argument("out", type=Path, metavar="OUT", help="scene folder to write")
    p.add_argument("--size", choices=sorted(PRESETS), default="small",
                   help="small: 6 buildings, 8 photos 1000x750; medium: 9, 12 of 1600x1200; large: 16, 12 (default small)")
    p.add_argument("--buildings", type=int, metavar="N", help="number of buildings (overrides the size's)")
    p.add_argument("--photos-per-direction", type=int, metavar="N", help="stations per view direction N/E/S/W")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--overwrite", action="store_true", help="replace an existing non-empty OUT")
    p.set_defaults(func=_cli_synth)


def _cli_synth(args) -> int:
    over = {"seed": args.seed}
    if args.buildings is not None:
        over["n_buildings"] = args.buildings
    if args.photos_per_direction is not None:
        over["photos_per_direction"] = args.photos_per_direction
    try:
        spec = SynthSpec.preset(args.size, **over)
    except ValueError as exc:
        raise FxtexError(str(exc)) from None
    out = write_synthetic_scene(args.out, spec, overwrite=args.overwrite)
    print(out)
    return 0
