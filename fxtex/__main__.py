"""``python -m fxtex``: the ``fxtex`` command (fxtex.cli) without the installed entry point."""
import sys

from .cli.main import main

sys.exit(main())
