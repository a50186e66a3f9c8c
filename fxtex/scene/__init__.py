"""Stage 0, the input: a scene folder or Python objects -> ``Scene`` (buildings in float64 world
metres, sensors with their calibrations, photos with exterior orientations, the local origin),
and the planar facades the bake textures.

  model      Building, Sensor, Photo, Scene, local_origin: plain dataclasses
  load       load_scene(path) (scene.toml, shared/scene-format.md), make_scene(...) from Python objects
  images     photo headers and decodes, with caps against hostile files
  checks     warnings a user can act on (distortion that folds the frame, far-away buildings)
  formats/   readers: building meshes (OBJ, PLY, glTF), Metashape calibration XML, Omega-Phi-Kappa
  topology   welding, components, outward winding of building meshes
  facades    planar regions -> Facade (plane, kind, texture frame, size, texel masks)
"""
from .building import Building
from .facades import Facade, extract_facades
from .images import decode_image, read_image_size
from .load import SCENE_FILE, load_scene, make_scene
from .model import Photo, Scene, Sensor, local_origin

__all__ = ["SCENE_FILE", "Building", "Facade", "Photo", "Scene", "Sensor", "decode_image", "extract_facades",
           "load_scene", "local_origin", "make_scene", "read_image_size"]
