"""``python -m fxtex.synth OUT [options]``: the ``fxtex synth`` subcommand without the installed
entry point (options as ``fxtex synth``, plus -v for progress logging)."""
from __future__ import annotations

import argparse
import logging
import sys

from ..errors import FxtexError
from .cli import register_cli


def main() -> None:
    parser = argparse.ArgumentParser(prog="python -m fxtex.synth")
    parser.add_argument("-v", "--verbose", action="store_true")
    sub = parser.add_subparsers(dest="command")
    register_cli(sub)
    argv = sys.argv[1:]
    args = parser.parse_args(["synth", *[a for a in argv if a not in ("-v", "--verbose")]])
    logging.basicConfig(level=logging.INFO if ("-v" in argv or "--verbose" in argv) else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    try:
        sys.exit(args.func(args))
    except FxtexError as exc:
        print(f"fxtex synth: error: {exc}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
