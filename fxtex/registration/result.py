"""What registration returns: the refined exterior orientation of every photo and, per photo, the
correction, the image-space residual before and after, and whether the refinement was kept.

Frames and units: positions are world metres (E, N, H); angles are the Omega-Phi-Kappa degrees of
conventions.md §1; residuals are pixels of the photo's own frame."""
from __future__ import annotations

from dataclasses import dataclass, field

from ..camera import ExteriorOrientation


@dataclass(frozen=True)
class PhotoRegistration:
    """One photo's refinement.

    photo : the PhotoID.
    published, refined : the input orientation and the one the bake uses (== published when not kept).
    d_position_m : (dX, dY, dZ) refined - published, metres.
    d_angles_deg : (d omega, d phi, d kappa) refined - published, degrees.
    residual_before_px, residual_after_px : the fit's robust image-space residual (median distance of
        the model's projected edges to the photo's edges, pixels) at the published and refined pose.
    kept : whether the fit's answer is used (False: refused, see ``reason``). Kept with refined ==
        published and a zero correction: the fit confirmed the published orientation (its
        correction, in tried_*, was under fit.MIN_MOVE_PX).
    reason : why it was refused ("" when kept): no lower cost, no convergence, over the cap, too few edges."""

    photo: str
    published: ExteriorOrientation
    refined: ExteriorOrientation
    d_position_m: tuple[float, float, float]
    d_angles_deg: tuple[float, float, float]
    residual_before_px: float
    residual_after_px: float
    kept: bool
    reason: str = ""
    iterations: int = 0
    #: the fit's correction, (dX, dY, dZ) metres and (d omega, d phi, d kappa) degrees, also where it
    #: was refused (then d_position_m / d_angles_deg are zeros); not in as_dict
    tried_position_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    tried_angles_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def as_dict(self) -> dict:
        """The report.json record (plain JSON types)."""
        return {"photo": self.photo, "kept": self.kept, "reason": self.reason,
                "d_position_m": [float(x) for x in self.d_position_m],
                "d_angles_deg": [float(x) for x in self.d_angles_deg],
                "residual_before_px": float(self.residual_before_px),
                "residual_after_px": float(self.residual_after_px), "iterations": int(self.iterations)}


@dataclass(frozen=True)
class RegistrationResult:
    """Every photo's refinement, in the scene's photo order, and the seconds it took."""

    photos: list[PhotoRegistration]
    seconds: float = 0.0
    settings: dict = field(default_factory=dict)

    @property
    def orientations(self) -> dict[str, ExteriorOrientation]:
        """PhotoID -> the orientation the bake uses."""
        return {p.photo: p.refined for p in self.photos}

    @property
    def refused(self) -> list[PhotoRegistration]:
        return [p for p in self.photos if not p.kept]
