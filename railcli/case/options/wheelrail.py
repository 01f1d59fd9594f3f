"""Options of ``[analysis.contact_geometry]`` and ``[analysis.creep]``."""

from __future__ import annotations

from pydantic import Field, model_validator

from railcli.case.base import Section


class ContactGeometryOptions(Section):
    y_max: float = Field(0.015, gt=0, le=0.05, description="largest lateral displacement, m")
    y_step: float = Field(1e-4, gt=0, description="lateral displacement step, m")
    conicity_amplitudes_max: float = Field(
        0.010, gt=0, description="largest amplitude of the equivalent-conicity curve, m"
    )


class CreepOptions(Section):
    creepage_max: float = Field(0.01, gt=0, le=1, description="largest creepage plotted, -")
    spin_max: float = Field(1.0, gt=0, description="largest spin creepage plotted, 1/m")
    n_points: int = Field(101, ge=3, le=100_000, description="points per curve")
    normal_load: float | None = Field(
        None, gt=0, description="normal load N, N (default: the static wheel load)"
    )

    @model_validator(mode="after")
    def _ok(self) -> CreepOptions:
        return self
