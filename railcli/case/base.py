"""Shared pydantic base for every case section."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class Section(BaseModel):
    """A case-file table: unknown keys are errors, values are validated on assignment too, and
    infinite or NaN numbers are refused."""

    model_config = ConfigDict(
        extra="forbid", validate_assignment=True, populate_by_name=True, allow_inf_nan=False
    )
