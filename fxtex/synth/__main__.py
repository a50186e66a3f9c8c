"""``python -m fxtex.synth OUT [options]``: the ``fxtex synth`` subcommand without the installed
entry point (options as ``fxtex synth``, plus -v for progress logging). An entry point, like
``fxtex/__main__.py``: the one place outside fxtex.cli that calls the CLI."""
from __future__ import annotations

import sys

from ..cli.main import main

if __name__ == "__main__":
    argv = sys.argv[1:]
    verbose = [a for a in argv if a in ("-v", "--verbose")][:1]
    sys.exit(main([*verbose, "synth", *[a for a in argv if a not in ("-v", "--verbose")]]))
