"""``fxtex info``, ``project``, ``figure`` and ``synth``: one function per subcommand; each only
parses, converts and calls the API (``fxtex bake`` and ``merge``: fxtex.cli.bake).

Bad input raises FxtexError (SceneError for files); ``cli.main`` prints it as one line
``fxtex: error: <file>:<line>: <what>`` and exits with status 2."""
from __future__ import annotations

import logging
import sys
from collections import Counter
from pathlib import Path

import numpy as np

from ..camera import in_frame, project, world_to_camera_cv
from ..errors import FxtexError, OutputError
from ..estimate import check_estimate, estimate_bake
from ..figures import strip_for_scene, write_png
from ..scene.load import load_scene
from ..synth.scene_files import write_synthetic_scene
from ..synth.spec import PRESETS, SynthSpec

log = logging.getLogger(__name__)

#: ``fxtex info`` lists this many warnings, then a count of the rest.
INFO_MAX_WARNINGS = 20


def register(sub) -> None:
    """Add every subcommand's parser to ``sub`` (argparse subparsers)."""
    p = sub.add_parser("info", help="summarise a scene folder: sensors, photos, buildings, facades, origin",
                       description="Load a scene folder and print what fxtex sees in it; for a city model "
                                   "(CityJSON, CityGML): format, version, CRS, objects, surfaces, holes, LODs.")
    p.add_argument("scene", help="scene folder (or its scene.toml), or a city model file")
    p.set_defaults(func=cmd_info)

    p = sub.add_parser("project", help="project world points into one photo (Metashape pixels)",
                       description="Print 'U V' in Metashape pixels (centre of the top-left pixel = 0.5 0.5) for each "
                                   "world point X Y Z (projected metres). Put '--' before the coordinates if one "
                                   "is written like -1e3.")
    p.add_argument("scene", help="scene folder (or its scene.toml)")
    p.add_argument("photo", help="PhotoID (with or without the image file's extension)")
    p.add_argument("coords", nargs="+", metavar="X Y Z", help="world coordinates, three per point")
    p.set_defaults(func=cmd_project)

    register_figure(sub)
    register_synth(sub)


# ---------------------------------------------------------------------------------------------
# info


def cmd_info(args) -> int:
    path = Path(args.scene)
    if path.is_file() and path.suffix.lower() != ".toml":     # a city model on its own (issue 13)
        # on use: only `fxtex info MODEL` reads a city model on its own
        from ..scene.formats.citymodel import summary_lines
        from ..scene.formats.mesh import read_model   # (same reason)
        model = read_model(path)[1]
        if model is None:
            raise FxtexError(f"{path}: fxtex info takes a scene folder, its scene.toml or a city model file")
        print("\n".join(summary_lines(model.summary())))
        return 0
    scene = load_scene(args.scene)
    print(format_info(scene))
    return 0


def format_info(scene) -> str:
    """The ``fxtex info`` text of a Scene."""
    out = []
    if scene.files.get("scene"):
        out.append(f"scene: {scene.files['scene']}")
    per_sensor = Counter(p.sensor for p in scene.photos)
    out.append(f"sensors: {len(scene.sensors)}")
    for i, s in enumerate(scene.sensors):
        c = s.calibration
        out.append(f"  {s.label}: {c.width} x {c.height} px, f {c.f:.3f} px, {per_sensor.get(i, 0)} photos, "
                   f"calibration {s.source}")
    ext = f" (orientations from {scene.files['exterior']})" if scene.files.get("exterior") else ""
    out.append(f"photos: {len(scene.photos)}{ext}")
    n_tri = sum(len(b.faces) for b in scene.buildings)
    n_vert = sum(len(b.vertices) for b in scene.buildings)
    src = f" from {scene.files['buildings']}" if scene.files.get("buildings") else ""
    out.append(f"buildings: {len(scene.buildings)} ({n_vert} vertices, {n_tri} triangles){src}")
    if getattr(scene, "source_model", None) is not None:          # CityJSON / CityGML (issue 13)
        from ..scene.formats.citymodel import summary_lines   # on use: city-model scenes only
        out.extend("  " + line for line in summary_lines(scene.source_model.summary()))
    kinds = Counter(f.kind for f in scene.facades)
    out.append(f"facades: {sum(kinds.values())} (walls {kinds.get('wall', 0)}, roofs {kinds.get('roof', 0)}, "
               f"floors {kinds.get('floor', 0)}) at texel size {scene.settings.texel_size:g} m")
    est = estimate_bake(scene.facades, scene.settings)
    out.append(f"bake estimate: {est.line()}")
    try:
        check_estimate(est, scene.settings, "  fxtex bake would refuse it")
    except FxtexError as exc:
        out.append(str(exc))
    lo, hi = scene.bounds
    out.append("bounding box (world, m): " + ", ".join(f"{a} {l:.3f} .. {h:.3f}" for a, l, h in zip("ENH", lo, hi)))
    out.append("local origin (world, m): " + " ".join(f"{v:.0f}" for v in scene.origin))
    out.append(f"warnings: {len(scene.warnings)}")
    out.extend(f"  {w}" for w in scene.warnings[:INFO_MAX_WARNINGS])
    if len(scene.warnings) > INFO_MAX_WARNINGS:
        out.append(f"  ... and {len(scene.warnings) - INFO_MAX_WARNINGS} more")
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# project


def _parse_coords(raw: list[str]) -> np.ndarray:
    """["X", "Y", "Z", ...] -> (n, 3) float64 world metres; FxtexError on a bad count or number."""
    if len(raw) % 3:
        raise FxtexError(f"project: {len(raw)} coordinates given; expected X Y Z per point (a multiple of 3)")
    values = []
    for k, text in enumerate(raw):
        try:
            v = float(text)
        except ValueError:
            raise FxtexError(f"project: coordinate {k + 1} is not a number: {text!r}") from None
        if not np.isfinite(v):
            raise FxtexError(f"project: coordinate {k + 1} must be finite, got {text!r}")
        values.append(v)
    return np.asarray(values, dtype=np.float64).reshape(-1, 3)


def format_projection(points, camera) -> list[str]:
    """One line per world point (n, 3) float64: ``U V`` (Metashape pixels, %.4f), with
    ``  # outside frame`` when outside the image, or ``nan nan  # behind camera`` /
    ``nan nan  # beyond lens fold-back`` where the point cannot be projected."""
    uv = project(points, camera)
    z = world_to_camera_cv(points, camera.exterior)[:, 2]
    inside = in_frame(uv, camera.calibration)
    lines = []
    for (u, v), zc, ok in zip(uv, z, inside):
        if not zc > 0:
            lines.append("nan nan  # behind camera")
        elif not np.isfinite(u):
            lines.append("nan nan  # beyond lens fold-back")
        else:
            lines.append(f"{u:.4f} {v:.4f}" + ("" if ok else "  # outside frame"))
    return lines


def cmd_project(args) -> int:
    points = _parse_coords(args.coords)
    scene = load_scene(args.scene)
    photo = scene.find_photo(args.photo)
    if photo is None:
        where = scene.files.get("exterior", args.scene)
        sample = ", ".join(p.id for p in scene.photos[:5]) + (", ..." if len(scene.photos) > 5 else "")
        raise FxtexError(f"{where}: no photo {args.photo!r} (photos: {sample or 'none'})")
    sys.stdout.write("\n".join(format_projection(points, photo.camera)) + "\n")
    return 0


# ---------------------------------------------------------------------------------------------
# figure, synth


def register_figure(sub) -> None:
    """Adds ``fxtex figure``."""
    p = sub.add_parser("figure", help="write the paper's Figure-14 sequence for one facade as a PNG strip",
                       description="Bake one facade (trimming, consensus and blending off) and write master, "
                                   "occlusions marked, trimmed, slave, direct fill and blended fill side by side.")
    p.add_argument("scene", help="scene folder (scene.toml)")
    p.add_argument("facade", type=int, help="facade id (as `fxtex info` and report.json number them)")
    p.add_argument("-o", "--out", required=True, help="PNG file to write")
    p.add_argument("--scale", type=int, default=2, help="pixels per texel (default: 2)")
    p.add_argument("--overwrite", action="store_true", help="replace OUT if it exists")
    p.set_defaults(func=_cli_figure)


def _cli_figure(args) -> int:
    out = Path(args.out)
    if out.exists() and not args.overwrite:
        raise OutputError(f"{out}: exists; pass --overwrite to replace it")
    try:
        image = strip_for_scene(load_scene(args.scene), args.facade, scale=args.scale)
    except ValueError as exc:
        raise FxtexError(str(exc)) from None
    write_png(out, image, overwrite=args.overwrite)
    print(f"{out}: {image.shape[1]} x {image.shape[0]} pixels, facade {args.facade}")
    return 0


def register_synth(sub) -> None:
    """Add ``fxtex synth OUT [--size S | --buildings N] [--photos-per-direction N] [--seed N] [--overwrite]``."""
    p = sub.add_parser("synth", help="write a synthetic city scene with known textures (the test oracle)",
                       description="Write a synthetic scene folder (scene.toml, buildings.obj, calibration.xml, exterior.txt, "
                                   "images/) with its ground truth in OUT/truth/. Needs OpenCV: pip install \"fxtex[synth]\".")
    p.add_argument("out", type=Path, metavar="OUT", help="scene folder to write")
    p.add_argument("--size", choices=sorted(PRESETS), default="small",
                   help="small: 6 buildings, 8 photos 1000x750; medium: 9, 12 of 1600x1200; large: 16, 12 (default small)")
    p.add_argument("--buildings", type=int, metavar="N", help="number of buildings (overrides the size's)")
    p.add_argument("--photos-per-direction", type=int, metavar="N", help="stations per view direction N/E/S/W")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--pose-sigma", metavar="M,DEG", default=None,
                   help="perturb the published orientations (exterior.txt) by Gaussian errors of sigma M metres and DEG "
                        "degrees per angle, e.g. 0.3,0.02; the true ones stay in truth/truth.json (seeded)")
    p.add_argument("--gross-error", type=int, metavar="K", default=None,
                   help="give photo K (0-based, exterior.txt order) a gross orientation error: 5 m and 1 degree")
    p.add_argument("--model-format", choices=("obj", "cityjson", "citygml"), default="obj",
                   help="cityjson / citygml: the city also as buildings.city.json (CityJSON 2.0; vertices on its "
                        "millimetre grid) / buildings.gml (CityGML 2.0), named by scene.toml; default obj")
    p.add_argument("--overwrite", action="store_true", help="replace an existing non-empty OUT")
    p.set_defaults(func=_cli_synth)


def _cli_synth(args) -> int:
    over = {"seed": args.seed}
    if args.buildings is not None:
        over["n_buildings"] = args.buildings
    if args.photos_per_direction is not None:
        over["photos_per_direction"] = args.photos_per_direction
    if args.pose_sigma is not None:
        try:
            metres, degrees = (float(x) for x in args.pose_sigma.split(","))
        except ValueError:
            raise FxtexError(f"--pose-sigma: expected M,DEG (metres, degrees), e.g. 0.3,0.02; got {args.pose_sigma!r}") from None
        if not (np.isfinite(metres) and np.isfinite(degrees)):
            raise FxtexError(f"--pose-sigma: expected finite numbers, got {args.pose_sigma!r}")
        over["position_noise_m"], over["angle_noise_deg"] = metres, degrees
    if args.gross_error is not None:
        over["gross_error_photo"] = args.gross_error
    try:
        spec = SynthSpec.preset(args.size, **over)
    except ValueError as exc:
        raise FxtexError(str(exc)) from None
    model_format = getattr(args, "model_format", "obj")
    kw = {} if model_format == "obj" else {"model_format": model_format}
    out = write_synthetic_scene(args.out, spec, overwrite=args.overwrite, **kw)
    print(out)
    return 0
