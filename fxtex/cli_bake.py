"""``fxtex bake SCENE -o OUT``: parse, call fxtex.pipeline.bake, print a summary."""
from __future__ import annotations

import sys
from dataclasses import fields, replace

from .settings import BakeSettings

_HELP = {
    "texel_size": "metres per texel on the facade",
    "max_incidence_deg": "texels seen at a larger incidence angle are unusable",
    "trim": "NCC trimming of wrong texels along occlusion borders",
    "balance": "per-photo colour balancing solved over the scene",
    "consensus": "rejection of samples that disagree with 3+ photos (trees, cars)",
    "blend": "distance-weighted seamless mosaicking",
}


def register(sub) -> None:
    p = sub.add_parser("bake", help="bake facade and roof textures into a textured model")
    p.add_argument("scene", help="scene folder (scene.toml)")
    p.add_argument("-o", "--out", required=True, help="output folder (written atomically)")
    p.add_argument("--overwrite", action="store_true", help="replace OUT if it exists")
    for f in fields(BakeSettings):
        flag = f.name.replace("_", "-")
        if isinstance(f.default, bool):
            p.add_argument(f"--no-{flag}", dest=f.name, action="store_const", const=False, default=None,
                           help=f"switch off: {_HELP.get(f.name, f.name)}")
        else:
            p.add_argument(f"--{flag}", dest=f.name, type=type(f.default), default=None,
                           help=f"{_HELP.get(f.name, f.name)} (default: scene.toml [bake], else {f.default})")
    p.add_argument("--facades", default=None, help="comma-separated facade ids to bake (default: all)")
    p.add_argument("--photos", default=None, help="comma-separated PhotoIDs to use (default: all)")
    p.add_argument("--facade-pngs", action="store_true", help="also write facades/<id>.png")
    p.set_defaults(func=run)


def run(args) -> int:
    from .errors import SceneError
    from .pipeline import bake
    from .progress import ProgressPrinter
    from .scene import load_scene

    scene = load_scene(args.scene)
    overrides = {f.name: getattr(args, f.name) for f in fields(BakeSettings) if getattr(args, f.name) is not None}
    settings = replace(scene.settings, **overrides)
    facade_ids = None
    if args.facades:
        try:
            facade_ids = [int(x) for x in args.facades.split(",") if x.strip()]
        except ValueError:
            raise SceneError(f"--facades: expected comma-separated integers, got {args.facades!r}") from None
    photo_ids = [x.strip() for x in args.photos.split(",")] if args.photos else None
    if photo_ids:
        photo_ids = [scene.find_photo(x).id if scene.find_photo(x) else x for x in photo_ids]
    result = bake(scene, settings, facade_ids=facade_ids, photo_ids=photo_ids, out=args.out, overwrite=args.overwrite,
                  write_facade_pngs=args.facade_pngs, progress=ProgressPrinter())
    tex = result.textures
    n_mask = sum(int(t.mask.sum()) for t in tex.values())
    n_cov = sum(int((t.source[t.mask] >= 0).sum()) for t in tex.values())
    print(f"baked {len(tex)} facades from {len(result.photos)} photos: {n_cov}/{n_mask} texels covered "
          f"({100.0 * n_cov / max(n_mask, 1):.1f}%) in {result.timings.get('total', 0):.1f} s -> {args.out}")
    return 0
