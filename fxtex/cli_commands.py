"""One function per subcommand; each only parses, converts and calls the API.

Bad input raises FxtexError (SceneError for files); ``cli.main`` prints it as one line
``fxtex: error: <file>:<line>: <what>`` and exits with status 2."""
from __future__ import annotations

import importlib
import importlib.util
import logging
import sys
from collections import Counter

import numpy as np

from .errors import FxtexError

log = logging.getLogger(__name__)

#: Modules that add their own subcommands when present: each defines ``register_cli(sub)``.
OPTIONAL_COMMAND_MODULES = ("fxtex.synth", "fxtex.pipeline", "fxtex.farm", "fxtex.figures")
#: ``fxtex info`` lists this many warnings, then a count of the rest.
INFO_MAX_WARNINGS = 20


def register(sub) -> None:
    """Add every subcommand's parser to ``sub`` (argparse subparsers)."""
    p = sub.add_parser("info", help="summarise a scene folder: sensors, photos, buildings, facades, origin",
                       description="Load a scene folder and print what fxtex sees in it.")
    p.add_argument("scene", help="scene folder (or its scene.toml)")
    p.set_defaults(func=cmd_info)

    p = sub.add_parser("project", help="project world points into one photo (Metashape pixels)",
                       description="Print 'U V' in Metashape pixels (centre of the top-left pixel = 0.5 0.5) for each "
                                   "world point X Y Z (projected metres). Put '--' before the coordinates if one "
                                   "is written like -1e3.")
    p.add_argument("scene", help="scene folder (or its scene.toml)")
    p.add_argument("photo", help="PhotoID (with or without the image file's extension)")
    p.add_argument("coords", nargs="+", metavar="X Y Z", help="world coordinates, three per point")
    p.set_defaults(func=cmd_project)

    # ---- synth, bake: added by their own modules (fxtex.synth, fxtex.pipeline) -----------------
    _register_optional(sub)


def _register_optional(sub) -> None:
    """Let fxtex.synth and fxtex.pipeline add their subcommands (``register_cli(sub)``) when the
    modules exist. A module whose own dependency is missing is skipped with a warning, so the
    other commands keep working."""
    for name in OPTIONAL_COMMAND_MODULES:
        if importlib.util.find_spec(name) is None:
            continue
        try:
            module = importlib.import_module(name)
        except ImportError as exc:
            log.warning("%s is unavailable (%s); its subcommands are not offered", name, exc)
            continue
        register_cli = getattr(module, "register_cli", None)
        if register_cli is not None:
            register_cli(sub)


# ---------------------------------------------------------------------------------------------
# info


def cmd_info(args) -> int:
    from .scene import load_scene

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
    kinds = Counter(f.kind for f in scene.facades)
    out.append(f"facades: {sum(kinds.values())} (walls {kinds.get('wall', 0)}, roofs {kinds.get('roof', 0)}, "
               f"floors {kinds.get('floor', 0)}) at texel size {scene.settings.texel_size:g} m")
    from .estimate import check_estimate, estimate_bake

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
    from .camera import in_frame, project, world_to_camera_cv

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
    from .scene import load_scene

    points = _parse_coords(args.coords)
    scene = load_scene(args.scene)
    photo = scene.find_photo(args.photo)
    if photo is None:
        where = scene.files.get("exterior", args.scene)
        sample = ", ".join(p.id for p in scene.photos[:5]) + (", ..." if len(scene.photos) > 5 else "")
        raise FxtexError(f"{where}: no photo {args.photo!r} (photos: {sample or 'none'})")
    sys.stdout.write("\n".join(format_projection(points, photo.camera)) + "\n")
    return 0
