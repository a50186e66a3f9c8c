"""Readers of the scene's input files: building meshes (mesh.py), the Metashape calibration XML
(metashape_xml.py) and the Omega-Phi-Kappa exterior file (opk.py). Each returns plain dataclasses and
raises SceneError naming the file and line."""
