"""The REST and WebSocket API, OpenAPI at /docs: one router per concern.

- :mod:`.status`: ``/api/health``, ``/api/info``, ``/api/state``;
- :mod:`.events`: ``/api/events``, ``/ws/events``;
- :mod:`.config`: ``/api/config`` (GET, PATCH);
- :mod:`.frames`: ``/api/frames``, ``/ws/frames`` (frame ingest);
- :mod:`.robot`: ``/api/robot`` and its reset and pause;
- :mod:`.recordings`: ``/api/recordings``;
- :mod:`.deps`: the shared ``get_runtime`` and ``require_robot`` dependencies, strict input.
"""

from app.api.app import STATIC_DIR, create_api
from app.api.events import close_event_sockets

__all__ = ["STATIC_DIR", "close_event_sockets", "create_api"]
