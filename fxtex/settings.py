"""Bake settings: one dataclass whose defaults also drive the CLI help and scene.toml's [bake].

Every field can be set in scene.toml's [bake] table, as a keyword of ``bake()``'s settings and on
the command line (``--texel-size 0.1``; booleans as ``--no-trim``). They are recorded in report.json.

Validation is one path for every source (issue 9): ``check_setting`` checks one value's type,
finiteness and range (``RANGES``) and ``validate_settings`` a mapping of them; ``BakeSettings``
runs ``check_setting`` on every field in ``__post_init__``, so ``BakeSettings(texel_size=0)``,
``replace(settings, ...)``, scene.toml's [bake] and the command line all raise the same
SceneError, prefixed by where the value came from ("scene.toml:12", "--texel-size", "BakeSettings")."""
from __future__ import annotations

import difflib
import math
import numbers
from dataclasses import dataclass, field, fields, replace
from typing import Any, Callable, Mapping

from .errors import SceneError


def _knob(default, help: str):
    """A setting: its default, and the one line that documents it (CLI help, report readers)."""
    return field(default=default, metadata={"help": help})


def help_of(name: str) -> str:
    """The documentation line of a BakeSettings field."""
    return next(f.metadata.get("help", name) for f in fields(BakeSettings) if f.name == name)


#: Valid range of each numeric setting: (lowest, highest, lowest allowed itself, highest allowed
#: itself, why). The bounds are those the passes themselves need (trim.check_settings,
#: blend._band, consensus_samples), so a value accepted here never fails in a chunk.
RANGES: dict[str, tuple[float, float, bool, bool, str]] = {
    "texel_size": (0.0, math.inf, False, False, "metres per texel"),
    # 0 would make every texel unusable; at 90 a texel seen edge-on still counts
    "max_incidence_deg": (0.0, 90.0, False, True, "degrees from the facade normal"),
    "max_photos_per_facade": (1, math.inf, True, False, "photos"),
    "max_texels": (0.0, math.inf, False, False, "texels"),
    "trim_band_texels": (2, 64, True, True, "texels"),
    "trim_window_texels": (1, 31, True, True, "texels, odd"),
    "trim_min_ncc": (-1.0, 1.0, True, True, "a correlation"),
    "trim_stable_rows": (1, 6, True, True, "row pairs"),
    "trim_max_step": (0.0, math.inf, False, False, "luminance, 1 = white"),
    "trim_flat_std": (0.0, math.inf, True, False, "luminance, 1 = white"),
    "blend_band_texels": (0, math.inf, True, False, "texels"),
    "consensus_min_photos": (2, math.inf, True, False, "photos"),
    "consensus_max_delta_e": (0.0, math.inf, False, False, "CIE76 delta E"),
    "consensus_occluder_share": (0.0, 1.0, False, True, "a share of a colour's samples"),
    "register_max_shift_m": (0.0, math.inf, False, False, "metres"),
    "register_max_rotation_deg": (0.0, 45.0, False, True, "degrees"),
    "register_edge_spacing_px": (1.0, 256.0, True, True, "pixels"),
    "register_max_iterations": (1, 200, True, True, "iterations per pyramid level"),
}

#: What the delivered model shows where no photo supplied a texel (issue 15, fxtex.stages.holes):
#: the valid values of setting ``holes``.
HOLE_POLICIES = ("fill", "colour", "mask", "complete")
#: Settings whose value is one of a few words.
#: Image formats of the atlas pages (setting ``texture_format``; issue 14.5): PNG and JPEG are glTF core,
#: WebP goes through EXT_texture_webp.
TEXTURE_FORMATS = ("png", "jpeg", "webp")
CHOICES: dict[str, tuple[str, ...]] = {"holes": HOLE_POLICIES, "texture_format": TEXTURE_FORMATS}


def _hole_colour(value: Any, where: str) -> str:
    """``hole_colour`` as "R,G,B" (0-255 each) or "" (each facade's own mean colour), from such a
    string or a sequence of three integers (TOML ``[200, 200, 200]``, the API's tuple)."""
    if isinstance(value, str):
        parts = [p.strip() for p in value.split(",")] if value.strip() else []
    elif isinstance(value, (list, tuple)):
        parts = list(value)
    else:
        raise SceneError(f"{where}: bake setting hole_colour must be \"R,G,B\" (0-255 each), got {value!r}")
    if not parts:
        return ""
    try:
        rgb = [None if isinstance(p, (bool, float)) else int(p) for p in parts]
    except (TypeError, ValueError):
        rgb = [None]
    if len(rgb) != 3 or any(c is None or not 0 <= c <= 255 for c in rgb):
        raise SceneError(f"{where}: bake setting hole_colour must be \"R,G,B\" with three whole numbers "
                         f"0-255, got {value!r}")
    return ",".join(str(c) for c in rgb)


#: model formats a bake can write (setting ``formats``; issue 13)
OUTPUT_FORMATS = ("obj", "glb", "cityjson", "citygml")


def _formats(value: Any, where: str) -> str:
    """``formats`` as "obj,glb,cityjson" (each of OUTPUT_FORMATS, once, in that order) or "" (the
    default: obj, glb and the input city model's own format), from such a string or a sequence."""
    if isinstance(value, str):
        parts = [p.strip().lower() for p in value.split(",") if p.strip()]
    elif isinstance(value, (list, tuple)) and all(isinstance(p, str) for p in value):
        parts = [p.strip().lower() for p in value]
    else:
        raise SceneError(f"{where}: bake setting formats must be a comma-separated list of "
                         f"{', '.join(OUTPUT_FORMATS)}, got {value!r}")
    bad = [p for p in parts if p not in OUTPUT_FORMATS]
    if bad:
        close = difflib.get_close_matches(bad[0], OUTPUT_FORMATS, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise SceneError(f"{where}: bake setting formats: {bad[0]!r} is not one of {', '.join(OUTPUT_FORMATS)}{hint}")
    return ",".join(f for f in OUTPUT_FORMATS if f in parts)


def _range_text(lo, hi, lo_ok, hi_ok) -> str:
    return f"{'[' if lo_ok else '('}{lo:g}, {hi:g}{']' if hi_ok else ')'}"


def check_setting(key: str, value: Any, where: str) -> Any:
    """``value`` of setting ``key`` checked and converted (an int for a float field becomes a
    float, a numpy scalar a Python one). Raises SceneError "<where>: bake setting <key> ..." for
    an unknown key, a wrong type, a non-finite number or a value outside RANGES."""
    defaults = {f.name: f.default for f in fields(BakeSettings)}
    if key not in defaults:
        close = difflib.get_close_matches(key, sorted(defaults), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise SceneError(f"{where}: unknown bake setting {key!r} (known: {', '.join(sorted(defaults))}){hint}")
    default = defaults[key]
    if key == "hole_colour":
        return _hole_colour(value, where)
    if key == "formats":
        return _formats(value, where)
    is_bool = isinstance(value, bool) or type(value).__name__ == "bool_"
    if isinstance(default, bool):
        ok = is_bool
        value = bool(value) if ok else value
    elif isinstance(default, float):
        ok = isinstance(value, numbers.Real) and not is_bool
        value = float(value) if ok else value
    elif isinstance(default, int):
        ok = isinstance(value, numbers.Integral) and not is_bool
        value = int(value) if ok else value
    else:
        ok = isinstance(value, type(default))
    if not ok:
        raise SceneError(f"{where}: bake setting {key} must be a {type(default).__name__}, got {value!r}")
    if isinstance(value, float) and not math.isfinite(value):
        raise SceneError(f"{where}: bake setting {key} must be finite, got {value!r}")
    if key in RANGES:
        lo, hi, lo_ok, hi_ok, unit = RANGES[key]
        if not ((value >= lo if lo_ok else value > lo) and (value <= hi if hi_ok else value < hi)):
            raise SceneError(f"{where}: bake setting {key} = {value!r} is outside "
                             f"{_range_text(lo, hi, lo_ok, hi_ok)} ({unit})")
    if key in CHOICES and value not in CHOICES[key]:
        close = difflib.get_close_matches(value, CHOICES[key], n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise SceneError(f"{where}: bake setting {key} = {value!r} is not one of {', '.join(CHOICES[key])}{hint}")
    if key == "trim_window_texels" and value % 2 == 0:
        # the window is centred on its texel (W // 2 each side): an even W would act as W + 1
        raise SceneError(f"{where}: bake setting trim_window_texels = {value} must be odd "
                         f"(the window is W // 2 texels each side of its texel: {value - 1} or {value + 1})")
    return value


def validate_settings(values: Mapping[str, Any], where: Callable[[str], str],
                      base: "BakeSettings | None" = None) -> "BakeSettings":
    """``base`` (default: BakeSettings()) with ``values`` ({field: value}) applied, each checked by
    ``check_setting``; ``where(key)`` is the message prefix of a bad value ("scene.toml:12",
    "--texel-size"). Raises SceneError."""
    out = {key: check_setting(key, value, where(key)) for key, value in values.items()}
    base = base if base is not None else BakeSettings()
    both = {k: out.get(k, getattr(base, k)) for k in ("texture_format", "holes")}
    if both["texture_format"] == "jpeg" and both["holes"] == "mask":
        raise SceneError(_jpeg_mask_message(where("texture_format" if "texture_format" in out else "holes")))
    return replace(base, **out)


def _jpeg_mask_message(where: str) -> str:
    # a JPEG has no alpha: the glTF material's alphaMode MASK would have nothing to cut with
    return (f"{where}: bake setting texture_format = 'jpeg' cannot carry the alpha of holes = 'mask' "
            "(JPEG has no alpha channel); use texture_format png or webp")


@dataclass(frozen=True)
class BakeSettings:
    texel_size: float = _knob(0.10, "metres per texel on the facade")
    max_incidence_deg: float = _knob(80.0, "texels seen at a larger incidence angle are unusable (paper 2.3)")
    max_photos_per_facade: int = _knob(8, "best-scored photos kept per facade for the passes (bounds memory)")
    max_texels: float = _knob(2e9, "refuse a bake whose estimate (fxtex.estimate) exceeds this many texels "
                                   "(a unit slip in texel_size)")

    # Passes after resampling (issue 4); with all four off the result is the plain master + fill bake.
    trim: bool = _knob(True, "NCC trimming of wrong texels along occlusion borders (paper 2.5, trim.py)")
    balance: bool = _knob(True, "per-photo linear-RGB gains solved jointly over the scene (balance.py)")
    consensus: bool = _knob(True, "reject samples that disagree with the consensus of 3+ photos (consensus.py)")
    blend: bool = _knob(True, "inverse-distance-weighted seamless mosaicking (paper 2.6, blend.py)")

    # NCC border trimming
    trim_band_texels: int = _knob(10, "B: rows 1 .. B-1 of texels (by distance to an occluded area) are examined")
    trim_window_texels: int = _knob(7, "W (odd): texels along the border (W x W square, one row) over which each NCC is taken")
    trim_min_ncc: float = _knob(0.5, "rows k, k+1 correlating less are inconsistent (trim.py defines it all)")
    trim_stable_rows: int = _knob(4, "S: a row is stable when the S row pairs outward from it are consistent (1..6)")
    trim_max_step: float = _knob(0.05, "luminance step (of 1 = white) between two rows' means that makes them inconsistent")
    trim_flat_std: float = _knob(0.02, "luminance std under which both rows are flat: judged by the step alone")

    # Seamless mosaicking
    blend_band_texels: int = _knob(8, "B: width of the buffer zone around each filled area, texels (0: direct fill)")

    # Consensus of 3+ photos
    consensus_min_photos: int = _knob(3, "below this many photos the paper's master + fill rule applies")
    consensus_max_delta_e: float = _knob(20.0, "CIE76 distance to the per-texel median beyond which a sample is rejected")
    consensus_occluder_holes: bool = _knob(True, "samples showing a colour the building's vote rejects as an occluder's are "
                                                 "rejected everywhere: texels every photo sees through a tree become holes (consensus.py)")
    consensus_occluder_share: float = _knob(0.03, "a colour is an occluder's when more than this share of its samples "
                                                  "the vote judged were rejected")

    # Registration (issue 12): each photo's exterior orientation refined against the model before the bake
    register: bool = _knob(True, "refine each photo's orientation against the model's edges before the bake (fxtex.registration)")
    # caps at 4 sigma of the harder case (1 m / 0.1 deg per axis); 2 m / 0.3 deg refused 2 of 8 photos there
    register_max_shift_m: float = _knob(4.0, "a refinement moving the perspective centre further is refused (published kept)")
    register_max_rotation_deg: float = _knob(0.5, "a refinement turning the camera further is refused (published kept)")
    register_edge_spacing_px: float = _knob(6.0, "pixels between the model-edge points matched to the photo's edges")
    register_max_iterations: int = _knob(20, "Gauss-Newton iterations per pyramid level (most photos need 3-8)")

    # What the delivered model shows where no photo supplied a texel (issue 15, stages/holes.py)
    holes: str = _knob("fill", "unseen texels: fill (pull-push of the facade's colours), colour (one flat colour "
                               "per facade), mask (transparent in viewers), complete (copied from the facade's "
                               "repeated storeys and window columns)")
    hole_colour: str = _knob("", "holes = colour: R,G,B (0-255) for every facade; empty: each facade's mean seen colour")

    # Output models (issue 13): which files carry the textures, and the city models' theme name
    formats: str = _knob("", "models written, comma-separated: obj, glb, cityjson, citygml; empty: obj, glb and "
                             "the input city model's own format (model.city.json / model.gml)")
    theme: str = _knob("fxtex", "appearance theme of the textures written into CityJSON / CityGML output")
    texture_format: str = _knob("png", "atlas page images: png (lossless, alpha), jpeg (quality 90, no alpha: not "
                                       "with holes = mask) or webp (lossy, quality 90, alpha kept; glTF EXT_texture_webp)")

    def __post_init__(self):
        # every construction path (API, replace(), TOML, CLI) is checked here, with one message
        for f in fields(self):
            object.__setattr__(self, f.name, check_setting(f.name, getattr(self, f.name), "BakeSettings"))
        if self.texture_format == "jpeg" and self.holes == "mask":
            raise SceneError(_jpeg_mask_message("BakeSettings"))

    @classmethod
    def keys(cls) -> set[str]:
        return {f.name for f in fields(cls)}
