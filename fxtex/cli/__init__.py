"""The ``fxtex`` command: a thin layer over the Python API (parse, call, print). The only package
that imports argparse; nothing in the library imports it.

  main       the parser and ``main()``: exit 0 ok, 3 done with warnings, 2 bad input, 1 failure
  commands   fxtex info, project, figure, synth
  bake       fxtex bake, fxtex merge (through fxtex.farm)
  register   fxtex register (fxtex.registration; the refined orientations as Omega Phi Kappa)
"""
from .main import EXIT_BAD_INPUT, EXIT_FAILURE, EXIT_OK, build_parser, main

__all__ = ["EXIT_BAD_INPUT", "EXIT_FAILURE", "EXIT_OK", "build_parser", "main"]
