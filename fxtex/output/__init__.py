"""What a bake gives and writes: the result dataclasses, the output folder's files (OBJ/MTL, GLB,
atlas pages, report.json), the QA page, and the rules that keep an output folder safe.

  result    BakeResult, PhotoReport: what ``fxtex.bake`` returns
  export    OBJ/MTL, GLB, pages and report.json, written atomically
  outdir    output-folder rules: never a scene input, only fxtex's own files replaced, temporaries
  qa        OUT/report.html and its thumbnails; qa_page holds the page's HTML, CSS and script
"""
