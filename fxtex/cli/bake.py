"""``fxtex bake SCENE -o OUT`` and ``fxtex merge OUT``: parse, call fxtex.farm, print a summary.

Every bake goes through the farm (fxtex.farm): the city in chunks of nearby buildings, each written
to OUT/chunks/ and merged into the output folder, so a run can be split (--chunk K/N on a scheduler's
array job, then ``fxtex merge``), spread (--workers N, --scheduler URL), killed and resumed.

Exit status: 0 success, 3 completed with warnings (unreadable photos skipped; report.json lists
them), 2 bad input, 1 failure (a chunk failed after its retries; run the command again to resume)."""
from __future__ import annotations

import json
import re
import sys
import time
from dataclasses import fields, replace
from pathlib import Path

from .. import farm
from ..errors import FxtexError, SceneError
from ..estimate import check_size
from ..farm.cache import parse_bytes
from ..output.export import REPORT_FILE
from ..progress import ProgressPrinter
from ..settings import BakeSettings, help_of, validate_settings

#: exit status of a run that completed but skipped input (cli.EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT: 0, 1, 2)
EXIT_WARNINGS = 3



def register(sub) -> None:
    p = sub.add_parser("bake", help="bake facade and roof textures into a textured model")
    p.add_argument("scene", help="scene folder (scene.toml)")
    p.add_argument("-o", "--out", required=True, help="output folder (written atomically)")
    p.add_argument("--overwrite", action="store_true", help="replace OUT if it exists")
    for f in fields(BakeSettings):
        flag = f.name.replace("_", "-")
        if isinstance(f.default, bool):
            p.add_argument(f"--no-{flag}", dest=f.name, action="store_const", const=False, default=None,
                           help=f"switch off: {help_of(f.name)}")
        else:
            # parsed and range-checked in run() by settings.check_setting: one line, exit 2
            shown = (f.default or "empty") if isinstance(f.default, str) else format(f.default, "g")
            p.add_argument(f"--{flag}", dest=f.name, default=None, metavar=f.name.upper(),
                           help=f"{help_of(f.name)} (default: scene.toml [bake], else {shown})")
    p.add_argument("--facades", default=None, help="comma-separated facade ids to bake (default: all)")
    p.add_argument("--photos", default=None, help="comma-separated PhotoIDs to use (default: all)")
    p.add_argument("--facade-pngs", action="store_true", help="also write facades/<id>.png")
    p.add_argument("--tiles", action="store_true",
                   help="also write OUT/tiles/tileset.json, 3D Tiles 1.1 (the scene needs a CRS; later: fxtex tiles OUT)")
    reg = p.add_argument_group("registration (each photo's orientation refined against the model first)")
    reg.add_argument("--exterior", default=None, metavar="FILE",
                     help="take the orientations from this Omega-Phi-Kappa file (e.g. `fxtex register`'s) instead of "
                          "the scene's; registration is then off unless --register is given")
    reg.add_argument("--register", dest="register", action="store_const", const=True, default=None,
                     help="refine the orientations (the default, except with --exterior); --no-register: do not")
    farm = p.add_argument_group("render farm")
    farm.add_argument("--chunk", default=None, metavar="K/N",
                      help="bake only chunk K of N into OUT/chunks/ (array jobs); then run `fxtex merge OUT`")
    farm.add_argument("--stats-wait", type=float, default=None, metavar="SECONDS",
                      help="--chunk with colour balance: wait at most this long for the other tasks' colour statistics, "
                           "then leave this chunk's bake to `fxtex merge` (default: 1800)")
    farm.add_argument("--chunks", type=int, default=None, metavar="N",
                      help="split the city into N chunks of nearby buildings (default: the resumed OUT's, else "
                           "one per 16.8 M texels, at least one per Dask worker)")
    farm.add_argument("--workers", type=int, default=None, metavar="N",
                      help='bake the chunks on a local Dask cluster of N processes (pip install "fxtex[farm]")')
    farm.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                      help="bake the chunks on an existing Dask cluster (OUT must be on a filesystem its workers share)")
    farm.add_argument("--photo-cache", default="2GB", metavar="SIZE",
                      help="decoded photos kept per process, e.g. 2GB, 512MiB, 0 (default: 2GB)")
    p.set_defaults(func=run)


def register_merge(sub) -> None:
    p = sub.add_parser("merge", help="assemble the chunks baked with --chunk K/N into the textured model",
                       description="Merge OUT/chunks/*-of-N into model.obj/mtl, atlas pages, model.glb and "
                                   "report.json (the same pages as one unchunked bake).")
    p.add_argument("out", help="output folder the chunks were baked into")
    p.set_defaults(func=run_merge)


def _say(line: str) -> None:
    print(f"fxtex: {line}", file=sys.stderr, flush=True)


def _progress():
    """One ProgressPrinter per stage (photos, chunks), each with its own ETA."""

    printers = {}

    def progress(stage, done, total, detail=""):
        printers.setdefault(stage, ProgressPrinter())(stage, done, total, detail)
    return progress


def _finish(summary, scene_warnings: list[str] = (), settings: BakeSettings | None = None) -> int:
    """Print the warnings (the scene loader's, then the run's) and the summary; the exit status:
    1 a chunk failed, 3 completed with any warning, 0 otherwise."""
    warnings = list(scene_warnings) + list(summary.warnings)
    if not summary.pending and summary.texels and not summary.covered:
        why = ""
        if settings is not None and settings.max_incidence_deg < 45:
            why = (f"; max_incidence_deg = {settings.max_incidence_deg:g}: oblique photos see walls and roofs "
                   f"at 30-70 degrees, so few texels or none are usable (the default is 80)")
        warnings.append(f"no photo supplied a single texel (0 of {summary.texels} covered){why}")
    for w in warnings:
        print(f"fxtex: warning: {w}", file=sys.stderr)
    for name, why in summary.failed:
        print(f"fxtex: error: chunk {name.replace('-of-', '/')} failed: {why}", file=sys.stderr)
    if summary.pending:     # a --chunk run of a balanced city that left its bake to the merge
        return EXIT_WARNINGS if warnings else 0
    print(summary.line())
    if summary.failed:
        print("fxtex: the other chunks are done; run the same command again to retry the failed ones",
              file=sys.stderr)
        return 1
    return EXIT_WARNINGS if warnings else 0


def scene_only_warnings(scene) -> list[str]:
    """``scene.warnings`` less the skipped photos' lines (the run reports those itself, once)."""
    return _less_skipped(scene.warnings, scene.skipped)


def _less_skipped(warnings, skipped) -> list[str]:
    names = [f"photo {s['photo']!r}" for s in skipped]
    return [w for w in warnings if not (w.endswith("skipped") and any(p in w for p in names))]


def merged_scene_warnings(out) -> list[str]:
    """The scene's warnings a merge recorded in OUT/report.json ("warnings", the loader's), less
    the skipped photos' lines (reported from "skipped"); [] where it has none or cannot be read."""
    try:
        report = json.loads((Path(out) / REPORT_FILE).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return []
    warnings = report.get("warnings") if isinstance(report, dict) else None
    if not isinstance(warnings, list):
        return []
    return _less_skipped([str(w) for w in warnings], report.get("skipped") or [])


def merged_registration(out) -> dict | None:
    """The registration record of a merged OUT, rebuilt from report.json ("registration" and each
    photo's "registration"), for its warnings; None where there is none."""
    try:
        report = json.loads((Path(out) / REPORT_FILE).read_text(encoding="utf-8"))
        top = report["registration"]
        photos = {p["id"]: p.get("registration") for p in report.get("photos", [])}
        return {"photos_refused": list(top.get("photos_refused") or []), "photos": photos}
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None


def settings_from_flags(args, base: BakeSettings | None = None) -> tuple[dict, BakeSettings]:
    """The bake settings given on the command line: ({field: value}, ``base`` with them applied).
    Each is checked by the validator of every source (settings.check_setting); a bad one raises
    SceneError "--texel-size: ...". Checked before the scene is read: a typo fails at once."""

    values = {}
    for f in fields(BakeSettings):
        raw = getattr(args, f.name, None)
        if raw is None:
            continue
        flag = "--" + ("no-" if isinstance(f.default, bool) else "") + f.name.replace("_", "-")
        if not isinstance(f.default, (bool, str)) and isinstance(raw, str):     # words: checked as they are
            kind, what = (float, "a number") if isinstance(f.default, float) else (int, "a whole number")
            try:
                raw = kind(raw.strip())
            except ValueError:
                raise SceneError(f"{flag}: expected {what}, got {raw!r}") from None
        values[f.name] = raw
    flag_of = {f.name: "--" + ("no-" if isinstance(f.default, bool) else "") + f.name.replace("_", "-")
               for f in fields(BakeSettings)}
    return values, validate_settings(values, lambda key: flag_of[key], base)


def run(args) -> int:
    cache_bytes = parse_bytes(args.photo_cache)
    chunk = None
    if args.chunk:
        m = re.fullmatch(r"\s*(\d+)\s*/\s*(\d+)\s*", args.chunk)
        if not m or not 1 <= int(m.group(1)) <= int(m.group(2)):
            raise FxtexError(f"--chunk: expected K/N with 1 <= K <= N, got {args.chunk!r}")
        chunk = int(m.group(1)), int(m.group(2))
        if args.chunks is not None or args.workers or args.scheduler:
            raise FxtexError("--chunk bakes one chunk here; it takes no --chunks, --workers or --scheduler")
    if args.workers is not None and args.scheduler:
        raise FxtexError("--workers starts a local cluster, --scheduler names an existing one: give one of them")
    if args.stats_wait is not None and not (args.stats_wait >= 0 and args.chunk):
        raise FxtexError("--stats-wait: expected seconds >= 0, with --chunk K/N" if args.chunk else
                         "--stats-wait is for --chunk K/N (a whole run solves the gains itself)")
    for name in ("chunks", "workers"):
        if getattr(args, name) is not None and getattr(args, name) < 1:
            raise FxtexError(f"--{name}: expected a positive number, got {getattr(args, name)}")
    overrides, _ = settings_from_flags(args)         # bad values fail before the scene is read
    if args.exterior is not None:
        overrides.setdefault("register", False)     # a refined file is used as it is, unless --register
    facade_ids = None
    if args.facades:
        try:
            facade_ids = [int(x) for x in args.facades.split(",") if x.strip()]
        except ValueError:
            raise SceneError(f"--facades: expected comma-separated integers, got {args.facades!r}") from None
    scene, load_skipped = farm.load_scene_lenient(args.scene)
    settings = replace(scene.settings, **overrides)
    check_size(scene, settings, facade_ids, "--texel-size" if "texel_size" in overrides else
               ("--max-texels" if "max_texels" in overrides else scene.files.get("scene") or args.scene))
    from ..output.export import model_formats      # here, as the checks above: bake's own import list is the farm's
    model_formats(settings, scene)                 # --formats cityjson of an OBJ scene fails before the bake
    if args.tiles:      # no CRS, or one pyproj cannot use: exit 2 before anything is baked
        if chunk is not None:
            raise FxtexError("--tiles: the tiles are made of the merged output: run `fxtex tiles OUT` after `fxtex merge OUT`")
        from ..output.tiles import crs_frame      # here: only --tiles needs the tiles module
        crs_frame(scene.crs, scene.origin, str(scene.files.get("scene") or args.scene))
    photo_ids = [x.strip() for x in args.photos.split(",")] if args.photos else None
    if photo_ids:
        photo_ids = [scene.find_photo(x).id if scene.find_photo(x) else x for x in photo_ids]
    common = dict(facade_ids=facade_ids, photo_ids=photo_ids, overwrite=args.overwrite, photo_cache_bytes=cache_bytes,
                  facade_pngs=args.facade_pngs, progress=_progress(), say=_say, scene=scene, load_skipped=load_skipped,
                  exterior=args.exterior)
    if chunk is not None:
        summary = farm.run_chunk(args.scene, args.out, *chunk, settings, stats_wait=args.stats_wait, **common)
    else:
        summary = farm.run_bake(args.scene, args.out, settings, chunks=args.chunks, workers=args.workers,
                                scheduler=args.scheduler, **common)
    status = _finish(summary, scene_only_warnings(scene), settings)
    if args.tiles and summary.merged and not summary.failed:
        from ..output.tiles import write_tiles    # here: only --tiles needs the tiles module
        write_tiles(args.out, say=_say)
    return status


def run_merge(args) -> int:


    t0 = time.perf_counter()
    totals = farm.merge(args.out, say=_say)
    summary = farm.FarmSummary(Path(args.out), 0, facades=totals["facades"], texels=totals["texels"],
                               covered=totals["covered_texels"], photos=totals["photos"],
                               skipped_photos=totals["skipped"], seconds=time.perf_counter() - t0, merged=True,
                               registration=merged_registration(args.out))
    return _finish(summary, merged_scene_warnings(args.out))
