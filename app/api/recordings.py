"""``/api/recordings``: record what the pipeline sees, list what was recorded."""

from __future__ import annotations

from fastapi import APIRouter, Query

from app.api.deps import RuntimeDep, reject
from app.api.models import RecordingFileOut, RecordingOut

router = APIRouter(tags=["recordings"])


@router.get("/api/recordings", response_model=list[RecordingFileOut])
def recordings(runtime: RuntimeDep) -> list[RecordingFileOut]:
    """Recorded JSONL files, newest first."""
    return [RecordingFileOut(**r) for r in runtime.recordings.list()]


@router.get("/api/recordings/status", response_model=RecordingOut)
def recording_status(runtime: RuntimeDep) -> RecordingOut:
    return RecordingOut(**runtime.recordings.status())


@router.post("/api/recordings/start", response_model=RecordingOut)
def recording_start(
    runtime: RuntimeDep,
    name: str | None = Query(None, description="File name stem; default: a timestamp."),
) -> RecordingOut:
    """Starts recording every frame the pipeline sees, in the frame format (JSON Lines)."""
    try:
        return RecordingOut(**runtime.recordings.start(name))
    except ValueError as error:
        raise reject(runtime, 422, "recording", str(error)) from None


@router.post("/api/recordings/stop", response_model=RecordingOut)
def recording_stop(runtime: RuntimeDep) -> RecordingOut:
    return RecordingOut(**runtime.recordings.stop())
