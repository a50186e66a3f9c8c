"""fxtex: facade and roof textures for LOD2 city models from aerial oblique photographs.

    scene = fxtex.load_scene("scenes/demo")        # or fxtex.make_scene(buildings, photos)
    result = fxtex.bake(scene, out="out")           # textures as numpy arrays; OUT written if asked
"""
from .errors import FxtexError, GLError, OutputError, SceneError
from .output.result import BakeResult
from .pipeline import bake
from .registration.fit import register
from .scene.load import load_scene, make_scene
from .settings import BakeSettings

__version__ = "0.1.0"
__all__ = ["bake", "register", "BakeResult", "load_scene", "make_scene", "BakeSettings", "FxtexError", "SceneError", "GLError",
           "OutputError"]
