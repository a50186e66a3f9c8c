"""One function per subcommand; each only parses, converts and calls the API."""
from __future__ import annotations


def register(sub) -> None:
    """Add every subcommand's parser to ``sub`` (argparse subparsers)."""
    # Filled in per subcommand: info, project, synth, bake.
