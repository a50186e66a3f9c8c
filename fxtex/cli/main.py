"""The ``fxtex`` command: a thin layer over the Python API (parse, call, print).

Exit status: 0 success, 3 completed with warnings (bake/merge skipped unreadable photos: fxtex.cli.bake.EXIT_WARNINGS),
2 bad input (one line naming the file and line at fault), 1 other failure."""
from __future__ import annotations

import argparse
import logging
import sys

from ..errors import FxtexError
from . import bake, commands, tiles
from . import register as register_cmd

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_BAD_INPUT = 2


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="fxtex", description="Facade and roof textures for city models from oblique photos.")
    parser.add_argument("-v", "--verbose", action="store_true", help="log details to stderr")
    sub = parser.add_subparsers(dest="command", required=True)
    commands.register(sub)
    bake.register(sub)
    bake.register_merge(sub)
    tiles.register(sub)
    register_cmd.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    try:
        return int(args.func(args) or EXIT_OK)
    except FxtexError as exc:
        print(f"fxtex: error: {exc}", file=sys.stderr)
        return getattr(exc, "exit_status", EXIT_BAD_INPUT)     # errors.WriteError (disk full, ...): 1
    except KeyboardInterrupt:
        print("fxtex: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
