"""The base of every config section: unknown keys are errors, assignments are validated."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class Section(BaseModel):
    # strict: a config is a control surface; "1.5" is not a number and "yes" is not a bool
    # (pydantic's lax mode would accept both). An int still counts as a float.
    model_config = ConfigDict(extra="forbid", validate_assignment=True, strict=True)
