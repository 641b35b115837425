"""``/api/config``: the one config model every slider and flag reads and writes."""

from __future__ import annotations

from fastapi import APIRouter, Request
from pydantic import ValidationError

from app.api.deps import RuntimeDep, read_limited, reject, strict_json
from app.config import PointbotConfig
from app.validation import field_problems

MAX_CONFIG_BYTES = 64 * 1024

router = APIRouter(tags=["config"])


@router.get("/api/config", response_model=PointbotConfig)
def get_config(runtime: RuntimeDep) -> PointbotConfig:
    """The one config model every slider and flag reads and writes."""
    return runtime.config


@router.patch(
    "/api/config",
    response_model=PointbotConfig,
    openapi_extra={
        "requestBody": {
            "required": True,
            "content": {
                "application/json": {
                    "schema": {"type": "object"},
                    "example": {"detection": {"hold_s": 0.5}, "speed": {"v_max": 5.0}},
                }
            },
            "description": 'A nested partial config; `{"preset": "paper"}` applies a '
            "preset. Every open GUI follows the change.",
        }
    },
)
async def patch_config(request: Request, runtime: RuntimeDep) -> PointbotConfig:
    """Validates and applies a partial config; 422 names each wrong field."""
    body = await read_limited(request, MAX_CONFIG_BYTES, runtime)
    try:
        patch = strict_json(body, "body")
    except ValueError as error:
        raise reject(runtime, 422, "json", str(error)) from None
    if not isinstance(patch, dict):
        raise reject(runtime, 422, "config", "body: a config patch must be a JSON object")
    try:
        return runtime.patch_config(patch, origin="api")
    except ValidationError as error:
        problems = field_problems(error)
        message = "; ".join(f"{p['field']}: {p['message']}" for p in problems)
        raise reject(runtime, 422, "config", message, errors=problems) from None
