"""The app factory: FastAPI over the :class:`~app.live.runtime.Runtime`, one router per concern.

Every handler is a thin view: it reads the runtime's latest snapshot, its event bus or its config,
or hands validated input to it. The runtime reaches handlers through the
:func:`~app.api.deps.get_runtime` dependency; ``app.state`` also holds the server's URLs and the
WebSocket counters ``/api/health`` reports.
"""

from __future__ import annotations

from pathlib import Path

from fastapi import FastAPI
from fastapi.responses import FileResponse, JSONResponse
from fastapi.staticfiles import StaticFiles
from fastapi_offline import FastAPIOffline

from app.access import AccessPolicy
from app.api import config, events, frames, recordings, robot, status
from app.api.guard import AccessGuard
from app.api.ingest_parsing import ParseWorker
from app.live.runtime import Runtime

STATIC_DIR = Path(__file__).resolve().parent.parent.parent / "static"


def create_api(
    runtime: Runtime, static_dir: Path | None = STATIC_DIR, policy: AccessPolicy | None = None
) -> FastAPI:
    """The FastAPI app over ``runtime``; ``app.state.viser_url`` is set by the server.

    ``policy`` (default: loopback names only, no token) is enforced by :class:`AccessGuard`.
    """
    # FastAPIOffline serves Swagger UI's assets itself: FastAPI's default loads them from a
    # CDN, which leaves /docs blank on a robot or lab network without internet access.
    api = FastAPIOffline(
        title="pointbot",
        version="0.1.0",
        description="Steer a robot by pointing: live state, gesture events, config and frame "
        "ingest. The 3D view is the viser server (see `GET /api/info`).",
    )
    api.state.runtime = runtime
    api.state.viser_url = None
    api.state.api_url = None
    api.state.ws_dropped = 0
    api.state.ws_replies_dropped = 0
    api.state.scene_stats = None
    api.state.publishers = []
    api.state.ws_closers = set()
    api.state.ws_ingest = set()
    api.state.parse_worker = ParseWorker()
    api.state.policy = policy or AccessPolicy()
    api.state.access_refused = {}
    api.add_middleware(
        AccessGuard,  # type: ignore[arg-type]
        policy=api.state.policy,
        refused=api.state.access_refused,
    )
    for module in (status, events, config, frames, robot, recordings):
        api.include_router(module.router)
    _landing_page(api, static_dir)
    return api


def _landing_page(api: FastAPI, static_dir: Path | None) -> None:
    if static_dir is not None and static_dir.is_dir():
        api.mount("/static", StaticFiles(directory=static_dir), name="static")
        index = static_dir / "index.html"

        @api.get("/", include_in_schema=False)
        def landing() -> FileResponse:
            return FileResponse(index)

    else:

        @api.get("/", include_in_schema=False)
        def landing_missing() -> JSONResponse:
            return JSONResponse(
                {"message": "pointbot API; see /docs", "viser_url": api.state.viser_url}
            )
