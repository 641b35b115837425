"""What every router shares: the runtime and robot dependencies, and parsing input strictly.

Input is parsed here, not by FastAPI's body binding, so that every kind of bad input (too large,
malformed JSON, NaN, a wrong field) gets one error shape that says what and where, and is counted
in ``/api/health``.
"""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import Depends, HTTPException, Request
from starlette.requests import HTTPConnection

from app.device import json_limits
from app.live.runtime import RobotLink, Runtime


def get_runtime(connection: HTTPConnection) -> Runtime:
    """The runtime the app was created over (HTTP and WebSocket routes alike)."""
    return connection.app.state.runtime


RuntimeDep = Annotated[Runtime, Depends(get_runtime)]


def require_robot(runtime: RuntimeDep) -> RobotLink:
    """The simulated robot, or the one ``no_robot`` 404 when the server runs without one."""
    if runtime.robot is None:
        raise HTTPException(404, detail={"error": "no_robot", "message": "no robot simulated"})
    return runtime.robot


RobotDep = Annotated[RobotLink, Depends(require_robot)]


def reject(runtime: Runtime, status: int, kind: str, message: str, **extra: Any) -> HTTPException:
    """An HTTP error for bad input, counted by kind in ``/api/health``."""
    runtime.input_errors.count(kind, message)
    return HTTPException(status, detail={"error": kind, "message": message, **extra})


def strict_json(text: bytes, where: str) -> Any:
    """JSON without NaN/Infinity (which Python's json accepts but JSON does not), nested at
    most :data:`~app.device.json_limits.MAX_DEPTH` deep; raises ValueError saying which."""
    try:
        return json_limits.loads(text, allow_nan=False)
    except json_limits.JsonLimitError as error:
        raise ValueError(f"{where}: {error}") from None


async def read_limited(request: Request, limit: int, runtime: Runtime) -> bytes:
    """The request body, refusing (413) before reading more than ``limit`` bytes."""
    declared = request.headers.get("content-length")
    if declared is not None and declared.isdigit() and int(declared) > limit:
        raise reject(
            runtime, 413, "too_large", f"body: {declared} bytes, over the limit of {limit}"
        )
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > limit:
            raise reject(runtime, 413, "too_large", f"body: over the limit of {limit} bytes")
        chunks.append(chunk)
    return b"".join(chunks)
