"""Bake settings: one dataclass whose defaults also drive the CLI help and scene.toml's [bake]."""
from __future__ import annotations

from dataclasses import dataclass, fields


@dataclass(frozen=True)
class BakeSettings:
    texel_size: float = 0.10          # metres per texel on the facade
    max_incidence_deg: float = 80.0   # texels seen at a larger incidence angle are unusable (paper 2.3)

    @classmethod
    def keys(cls) -> set[str]:
        return {f.name for f in fields(cls)}
