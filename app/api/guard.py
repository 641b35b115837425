"""The API's front door: an ASGI middleware that applies :mod:`app.access` to every request.

Order of the checks, each answered with a JSON reason::

    403 {"detail": {"error": "forbidden_host",   "message": "Host 'evil.example' is not ..."}}
    403 {"detail": {"error": "forbidden_origin", "message": "Origin 'http://evil.example' ..."}}
    401 {"detail": {"error": "unauthorized",     "message": "a token is required ..."}}
    415 {"detail": {"error": "unsupported_media_type", "message": "POST /api/robot/reset ..."}}

The Host and Origin rules cover every path (the landing page too: a rebinding page must not read
it); the token covers ``/api`` and ``/ws`` (the landing page and the docs are static and hold no
data; the page passes the token on from its own ``?token=``). State-changing requests (POST, PUT,
PATCH, DELETE) must declare a JSON body (``application/json``; for ``/api/frames`` JSON Lines,
``application/x-ndjson``, too), even an empty one: an HTML form can only send
``application/x-www-form-urlencoded``, ``multipart/form-data`` or ``text/plain``, and a
cross-site ``fetch`` with JSON needs a CORS preflight pointbot never grants.

A WebSocket refused here gets an HTTP response to its handshake (403 or 401 with the reason) when
the server supports that, else a close with code 1008 (policy violation).

A client that hangs up while its request is being read is not an error: the middleware ends such
a request quietly instead of letting a traceback reach the log.
"""

from __future__ import annotations

import json
import logging
from typing import Any
from urllib.parse import parse_qs

from starlette.requests import ClientDisconnect
from starlette.types import ASGIApp, Receive, Scope, Send

from app.access import AccessPolicy, presented_token

log = logging.getLogger("pointbot.api")

STATE_CHANGING = frozenset({"POST", "PUT", "PATCH", "DELETE"})
JSON_TYPES = frozenset({"application/json"})
JSON_LINES_TYPES = frozenset(
    {"application/x-ndjson", "application/ndjson", "application/jsonl", "application/json-lines"}
)
#: Paths that accept JSON Lines besides JSON.
JSON_LINES_PATHS = frozenset({"/api/frames"})
PROTECTED_PREFIXES = ("/api", "/ws")


class AccessGuard:
    """Pure ASGI middleware (no body buffering, WebSockets included)."""

    def __init__(
        self, app: ASGIApp, policy: AccessPolicy, refused: dict[str, int] | None = None
    ) -> None:
        self.app = app
        self.policy = policy
        self.refused: dict[str, int] = refused if refused is not None else {}
        """Refusals by kind (shared with ``/api/health``)."""

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        problem = self._problem(scope)
        if problem is not None:
            status, kind, message = problem
            self.refused[kind] = self.refused.get(kind, 0) + 1
            if scope["type"] == "http":
                await _send_http(send, status, kind, message)
            else:
                await _refuse_websocket(scope, send, status, kind, message)
            return
        try:
            await self.app(scope, receive, send)
        except ClientDisconnect:
            log.debug("client hung up during %s %s", scope.get("method"), scope.get("path"))

    def _problem(self, scope: Scope) -> tuple[int, str, str] | None:
        headers = _headers(scope)
        host = headers.get("host")
        reason = self.policy.host_problem(host)
        if reason is not None:
            return 403, "forbidden_host", reason
        reason = self.policy.origin_problem(headers.get("origin"), host)
        if reason is not None:
            return 403, "forbidden_origin", reason
        path: str = scope.get("path", "")
        if path.startswith(PROTECTED_PREFIXES):
            query = {k: v[-1] for k, v in parse_qs(scope.get("query_string", b"").decode()).items()}
            reason = self.policy.token_problem(presented_token(headers, query))
            if reason is not None:
                return 401, "unauthorized", reason
        method = scope.get("method", "GET")
        if scope["type"] == "http" and method in STATE_CHANGING:
            media = headers.get("content-type", "").split(";", 1)[0].strip().lower()
            allowed = JSON_TYPES | (JSON_LINES_TYPES if path in JSON_LINES_PATHS else frozenset())
            if media not in allowed and not media.endswith("+json"):
                return (
                    415,
                    "unsupported_media_type",
                    f"{method} {path} needs Content-Type: {' or '.join(sorted(allowed))} "
                    f"(got {media or 'none'}); forms and plain text cannot change pointbot",
                )
        return None


def _headers(scope: Scope) -> dict[str, str]:
    out: dict[str, str] = {}
    for name, value in scope.get("headers", []):
        out[name.decode("latin-1").lower()] = value.decode("latin-1")
    return out


def _body(status: int, kind: str, message: str) -> bytes:
    return json.dumps({"detail": {"error": kind, "message": message}}).encode()


async def _send_http(send: Send, status: int, kind: str, message: str) -> None:
    body = _body(status, kind, message)
    headers: list[tuple[bytes, bytes]] = [
        (b"content-type", b"application/json"),
        (b"content-length", str(len(body)).encode()),
    ]
    if status == 401:
        headers.append((b"www-authenticate", b'Bearer realm="pointbot"'))
    await send({"type": "http.response.start", "status": status, "headers": headers})
    await send({"type": "http.response.body", "body": body})


async def _refuse_websocket(scope: Scope, send: Send, status: int, kind: str, message: str) -> None:
    extensions: dict[str, Any] = scope.get("extensions") or {}
    if "websocket.http.response" in extensions:
        body = _body(status, kind, message)
        await send(
            {
                "type": "websocket.http.response.start",
                "status": status,
                "headers": [
                    (b"content-type", b"application/json"),
                    (b"content-length", str(len(body)).encode()),
                ],
            }
        )
        await send({"type": "websocket.http.response.body", "body": body})
        return
    await send({"type": "websocket.close", "code": 1008, "reason": message[:120]})
