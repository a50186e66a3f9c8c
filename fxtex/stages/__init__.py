"""The bake's stages, in pipeline order (``fxtex.pipeline.bake`` calls them):

  atlas        chart packing: every facade's place on the atlas pages (resample pages and output)
  visibility   per photo: facades that face the camera and touch the frame (paper 2.2, 2.3)
  render       depth + facade-ID z-buffer per photo, lens distortion per vertex (replaces 2.4)
  resample     texture-space resampling of the visible charts, per-texel status in alpha
  trim         NCC trimming of wrong texels along occlusion borders (paper 2.5)
  balance      per-photo linear-RGB gains solved over the scene
  consensus    rejection of samples that disagree with the CIELAB median of 3+ photos
  distance     capped GPU distance to an area (used by trim and blend)
  blend        inverse-distance-weighted seamless mosaicking (paper 2.6)
  mosaic       photo score, master + fill (the plain bake; blend's ordering)

Each GPU pass has a numpy twin its tests compare it against.
"""
