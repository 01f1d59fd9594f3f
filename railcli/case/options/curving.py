"""Options of ``[analysis.linear_curving]``, ``[analysis.nonlinear_curving]`` and
``[analysis.tradeoff]``."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from railcli.case.base import Section


class _CurvatureRange(Section):
    curvature_min_deg: float = Field(0.5, ge=0, description="first curvature, degrees (100 ft chord)")
    curvature_max_deg: float = Field(15.0, gt=0, description="last curvature, degrees (100 ft chord)")
    n_curvatures: int = Field(30, ge=2, le=10_000, description="curvatures in the range")

    @model_validator(mode="after")
    def _range(self):  # noqa: ANN202
        if self.curvature_max_deg <= self.curvature_min_deg:
            raise ValueError(
                f"curvature_max_deg ({self.curvature_max_deg}) must be greater than "
                f"curvature_min_deg ({self.curvature_min_deg})"
            )
        return self


class LinearCurvingOptions(_CurvatureRange):
    model: Literal["truck", "halfcar"] = Field(
        "halfcar", description="'truck': 4-DOF (eqs 4.2-4.3); 'halfcar': 8-DOF (App. C.7)"
    )
    saturation: bool = Field(True, description="saturate creep forces ([creep] law)")
    curvature_max_deg: float = Field(12.0, gt=0, description="last curvature, degrees")


class NonlinearCurvingOptions(_CurvatureRange):
    eval_curvature_deg: float = Field(
        12.0, gt=0, description="curvature whose results go into run.json, degrees"
    )
    tolerance: float = Field(1e-9, gt=0, description="residual tolerance (relative)")


class TradeoffOptions(Section):
    K_b_min: float = Field(1e5, gt=0, description="lowest bending stiffness, N·m/rad")
    K_b_max: float = Field(1e8, gt=0, description="highest bending stiffness, N·m/rad")
    K_s_min: float = Field(1e5, gt=0, description="lowest shear stiffness, N/m")
    K_s_max: float = Field(1e8, gt=0, description="highest shear stiffness, N/m")
    n_K_b: int = Field(40, ge=2, le=2000, description="grid points in K_b (log-spaced)")
    n_K_s: int = Field(40, ge=2, le=2000, description="grid points in K_s (log-spaced)")
    target_speed: float = Field(70.0, gt=0, description="design critical speed, m/s (Table 4.1)")

    @model_validator(mode="after")
    def _range(self) -> TradeoffOptions:
        for lo, hi in (("K_b_min", "K_b_max"), ("K_s_min", "K_s_max")):
            if getattr(self, hi) <= getattr(self, lo):
                raise ValueError(f"{hi} ({getattr(self, hi)}) must exceed {lo} ({getattr(self, lo)})")
        return self
