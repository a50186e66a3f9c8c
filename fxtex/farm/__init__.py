"""Render farm: a city baked as chunks of nearby buildings, resumable, in one process or on Dask.

    partition     buildings sorted by the Morton key of their footprint centre, cut into N runs of
                  balanced facade texel counts (whole buildings; same scene and N, same chunks)
    photo index   per photo the facades it may see (visibility.visible_facades, the bake's own
                  test), so a chunk opens only the photos that can serve it
    bake_chunk    pipeline.bake of one chunk's facades, resampled at their charts' places in the
                  whole city's atlas layout -> OUT/chunks/K-of-N/ (temporary name, then renamed)
    merge         the chunks' charts pasted into the atlas a page at a time; model.obj/glb and
                  report.json through export.write_model_files / report_from_entries

Every facade is resampled at the same page position whether it is baked alone, in a chunk or in
one unchunked run, and the depth pass always draws every building: a chunk's textures are the
unchunked bake's, bit for bit, so "--chunk 1/3, 2/3, 3/3 then merge" equals one run.

OUT of a farm run:
    manifest.json              scene, N, settings, per finished chunk the hash of its inputs
    chunks/K-of-N/chunk.json   the chunk's facades, photos, report entries, skipped photos, hash
    chunks/K-of-N/textures.npz per facade id: rgba_<id>, source_<id>, mask_<id> (FacadeTexture)
                               and chart_<id> (the chart with its filled gutter, as on its page)
    model.obj, model.mtl, atlas_<k>.png, model.glb, report.json   (written by merge)

A chunk's hash covers what its texels depend on: its buildings and every building its photos may
see (occluders), its charts' places in the atlas, its photos (file path, size, modification
time, calibration, orientation), the settings, the local origin and fxtex's version.

Modules (each depends only on those above it):
    plan.py         Chunk, partition, Plan, plan_bake, the chunk hashes
    chunks.py       bake_chunk, chunk_is_current, the city-wide colour statistics and gains
    manifest.py     OUT/manifest.json under its lock, _claim (what an existing OUT is)
    merge.py        merge: the chunks -> model files, atlas pages, report
    dask_runner.py  the chunks as Dask tasks (optional dependency)
    run.py          run_bake, run_chunk, FarmSummary, the in-process chunk loop
"""
from __future__ import annotations

from .chunks import (
                     BALANCE_DIR,
                     CHUNK_DIR,
                     CHUNK_FILE,
                     CHUNK_RETRIES,
                     TEXTURES_FILE,
                     bake_chunk,
                     chart_block,
                     chunk_is_current,
                     chunk_stats,
                     solve_city_gains,
                     stats_are_current,
)
from .manifest import LOCK_FILE, MANIFEST_FILE, read_manifest, update_manifest
from .merge import merge
from .plan import (
                     AUTO_CHUNK_TEXELS,
                     MANIFEST_FORMAT,
                     MORTON_BITS,
                     Chunk,
                     Plan,
                     load_scene_lenient,
                     morton_keys,
                     partition,
                     plan_bake,
                     scene_file_of,
)
from .run import run_bake, run_chunk
from .summary import FarmSummary

__all__ = ["AUTO_CHUNK_TEXELS", "BALANCE_DIR", "CHUNK_DIR", "CHUNK_FILE", "CHUNK_RETRIES", "LOCK_FILE",
           "MANIFEST_FILE", "MANIFEST_FORMAT", "MORTON_BITS", "TEXTURES_FILE", "Chunk", "FarmSummary", "Plan",
           "bake_chunk", "chart_block", "chunk_is_current", "chunk_stats", "load_scene_lenient", "merge",
           "morton_keys", "partition", "plan_bake", "read_manifest", "run_bake", "run_chunk",
           "scene_file_of", "solve_city_gains", "stats_are_current", "update_manifest"]

