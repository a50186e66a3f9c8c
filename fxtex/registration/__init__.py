"""Registration (issue 12): refine each photo's exterior orientation against the building model
before the bake, so textures stay sharp when the published orientations are decimetres off.

``result.py`` holds the plain result types (shared by the fit, the CLI, the farm and report.json)."""
