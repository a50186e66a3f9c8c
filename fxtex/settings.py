"""Bake settings: one dataclass whose defaults also drive the CLI help and scene.toml's [bake].

Every field can be set in scene.toml's [bake] table, as a keyword of ``bake()``'s settings and on
the command line (``--texel-size 0.1``; booleans as ``--no-trim``). They are recorded in report.json."""
from __future__ import annotations

from dataclasses import dataclass, field, fields


def _knob(default, help: str):
    """A setting: its default, and the one line that documents it (CLI help, report readers)."""
    return field(default=default, metadata={"help": help})


def help_of(name: str) -> str:
    """The documentation line of a BakeSettings field."""
    return next(f.metadata.get("help", name) for f in fields(BakeSettings) if f.name == name)


@dataclass(frozen=True)
class BakeSettings:
    texel_size: float = _knob(0.10, "metres per texel on the facade")
    max_incidence_deg: float = _knob(80.0, "texels seen at a larger incidence angle are unusable (paper 2.3)")
    max_photos_per_facade: int = _knob(8, "best-scored photos kept per facade for the passes (bounds memory)")

    # Passes after resampling (issue 4); with all four off the result is the plain master + fill bake.
    trim: bool = _knob(True, "NCC trimming of wrong texels along occlusion borders (paper 2.5, trim.py)")
    balance: bool = _knob(True, "per-photo linear-RGB gains solved jointly over the scene (balance.py)")
    consensus: bool = _knob(True, "reject samples that disagree with the consensus of 3+ photos (consensus.py)")
    blend: bool = _knob(True, "inverse-distance-weighted seamless mosaicking (paper 2.6, blend.py)")

    # NCC border trimming
    trim_band_texels: int = _knob(10, "B: rows 1 .. B-1 of texels (by distance to an occluded area) are examined")
    trim_window_texels: int = _knob(7, "W: texels along the border (W x W square, one row) over which each NCC is taken")
    trim_min_ncc: float = _knob(0.5, "rows k, k+1 correlating less are inconsistent (trim.py defines it all)")
    trim_stable_rows: int = _knob(4, "S: a row is stable when the S row pairs outward from it are consistent (1..6)")
    trim_max_step: float = _knob(0.05, "luminance step (of 1 = white) between two rows' means that makes them inconsistent")
    trim_flat_std: float = _knob(0.02, "luminance std under which both rows are flat: judged by the step alone")

    # Seamless mosaicking
    blend_band_texels: int = _knob(8, "B: width of the buffer zone around each filled area, texels (0: direct fill)")

    # Consensus of 3+ photos
    consensus_min_photos: int = _knob(3, "below this many photos the paper's master + fill rule applies")
    consensus_max_delta_e: float = _knob(20.0, "CIE76 distance to the per-texel median beyond which a sample is rejected")

    @classmethod
    def keys(cls) -> set[str]:
        return {f.name for f in fields(cls)}
