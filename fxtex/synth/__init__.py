"""Synthetic LOD2 city scenes with known textures: fxtex's independent ground truth.

fxtex is checked against scenes whose true facade and roof textures, poses and visibility are
known exactly. They are made here by code that shares nothing with the pipeline it checks: the
photographer renders with its own GL program and OpenCV's lens model, never fxtex.camera; the
truth's oracles are cv2.projectPoints and a numpy ray cast. So a bake that agrees with this truth
is right, not merely consistent with itself. Its modules import nothing of fxtex but fxtex.errors
and the GL context (tests/test_synth.py checks); ``fxtex.synth.evaluate`` (scores a bake against
the truth) is the one module that meets the pipeline, and this __init__ does not import it.

``write_synthetic_scene(out, spec)`` writes a scene folder exactly as shared/scene-format.md
describes (scene.toml, buildings.obj, calibration.xml, exterior.txt, images/*.jpg) and the ground
truth beside it in ``out/truth/`` (truth.json and one PNG per textured planar face).
``load_truth(path)`` reads that truth back as a ``Truth``: the true texture at any world point
(``sample``, ``sample_lowpass``), a projection oracle (``project``) and a visibility oracle
(``visible``). Needs OpenCV: ``pip install "fxtex[synth]"``.

Photos are unlit: a photo pixel is the texture seen there (times the photo's gain, 1 by default),
so a baked texture compares directly with ``Truth.sample_lowpass``.

Modules, in the order a scene is made:
  spec          SynthSpec and presets; seeded random streams, the optional OpenCV import
  city          buildings (closed polygon meshes), their styles, the ground, trees and cars
  textures      procedural facade, roof, ground and occluder textures
  photographer  camera placement, GL pinhole render + OpenCV distortion, JPEG photos
  truth         truth.json and Truth (texture, projection and visibility oracles)
  scene_files   write_synthetic_scene: the scene folder, written atomically
  __main__      python -m fxtex.synth: the ``fxtex synth`` subcommand (fxtex.cli.commands)
  evaluate      evaluate_bake: a BakeResult scored against a Truth (coverage, PSNR, leaks)
"""
from __future__ import annotations

from .scene_files import write_synthetic_scene
from .spec import PRESETS, SynthSpec
from .truth import Truth, TruthCamera, TruthFace, TruthPose, load_truth

__all__ = [
    "SynthSpec", "PRESETS", "write_synthetic_scene", "load_truth", "Truth", "TruthFace", "TruthCamera", "TruthPose",
]
