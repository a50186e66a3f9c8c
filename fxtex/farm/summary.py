"""The outcome of a farm command (``fxtex bake``, ``--chunk K/N``, ``merge``): chunks baked, up to
date and failed, texel and photo counts, skipped photos; its summary line and warnings."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path


@dataclass
class FarmSummary:
    """The outcome of a farm command, for its summary line and exit status."""

    out: Path
    chunks: int
    baked: list[str] = field(default_factory=list)
    up_to_date: list[str] = field(default_factory=list)
    failed: list[tuple[str, str]] = field(default_factory=list)
    facades: int = 0
    texels: int = 0
    covered: int = 0
    photos: int = 0
    skipped_photos: list[dict] = field(default_factory=list)
    seconds: float = 0.0
    merged: bool = False
    #: a --chunk run of a balanced city that wrote its statistics but left its bake to the merge (the
    #: others' did not come within --stats-wait)
    pending: bool = False
    #: where the orientations came from (Scene.registration: fxtex.registration.apply's record; its
    #: refused photos are named by the registration phase, not warnings: they are baked from their
    #: published orientation, as without registration)
    registration: dict | None = None

    @property
    def coverage(self) -> float:
        return self.covered / self.texels if self.texels else 0.0

    @property
    def warnings(self) -> list[str]:
        return [f"{s['file']}: {s['reason']} (photo {s['photo']} skipped)" for s in self.skipped_photos]

    def add(self, s: dict) -> None:
        """Count a baked or skipped chunk's summary ``s`` (bake_chunk's) in."""
        self.facades += s["facades"]
        self.texels += s["texels"]
        self.covered += s["covered"]
        self.photos += s["photos"]
        self.add_skipped(s)

    def add_skipped(self, s: dict) -> None:
        """Add the photos a chunk skipped (``s["skipped_photos"]``), each photo once."""
        seen = {x["photo"] for x in self.skipped_photos}
        self.skipped_photos += [x for x in s["skipped_photos"] if x["photo"] not in seen]

    def line(self) -> str:
        """The final summary line."""
        n_warn = len(self.skipped_photos) + len(self.failed)
        return (f"baked {self.facades} facades from {self.photos} photos: {self.covered}/{self.texels} texels covered "
                f"({100.0 * self.coverage:.1f}%) in {self.seconds:.1f} s, {n_warn} warning{'s' * (n_warn != 1)}"
                f" -> {self.out}")
