"""``fxtex tiles OUT``: 3D Tiles 1.1 of a finished output folder (fxtex.output.tiles.write_tiles)."""
from __future__ import annotations

import sys

from ..output.tiles import write_tiles


def register(sub) -> None:
    p = sub.add_parser("tiles", help="write OUT/tiles/tileset.json (3D Tiles 1.1) of a finished output folder",
                       description="3D Tiles 1.1 of a baked output folder, from its own files: a glTF tile per "
                                   "render-farm chunk with per-building feature ids and properties, placed on the "
                                   "globe from the scene's coordinate reference system.")
    p.add_argument("out", help="output folder of fxtex bake / fxtex merge")
    p.add_argument("--crs", default=None, metavar="CRS",
                   help="the buildings' CRS (EPSG:25832, WKT, PROJ) when the scene gave none (default: report.json's)")
    p.set_defaults(func=run)


def say(line: str) -> None:
    print(f"fxtex: {line}", file=sys.stderr, flush=True)


def run(args) -> int:
    print(write_tiles(args.out, crs=args.crs, say=say))
    return 0
