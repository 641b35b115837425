"""Who may talk to pointbot: the Host allow-list, same-origin, and the token.

pointbot steers a robot, so its API is a control surface, and a browser is the easiest way to
reach it by accident: any page the operator opens can send requests to ``127.0.0.1``. Three
rules close that, shared by the REST/WebSocket API (:mod:`app.api.guard`) and the viser 3D view
(:mod:`app.viser_guard`):

* **Host.** A request's ``Host`` must name this server: a loopback name, the bound address, the
  machine's own names when bound to all interfaces, or one given with ``--allow-host``. A page on
  ``evil.example`` that re-points its DNS name at 127.0.0.1 (DNS rebinding) sends
  ``Host: evil.example`` and is refused.
* **Origin.** When a request carries ``Origin`` (browsers send it on every WebSocket handshake and
  on cross-site POSTs), it must be the server itself (the same host and port as ``Host``) or one
  given with ``--allow-origin``. Programs that send no ``Origin`` are not affected.
* **Token.** With a token (``--token``, ``POINTBOT_TOKEN``, or generated when bound to a
  non-loopback address), every API and WebSocket request must present it, as
  ``Authorization: Bearer TOKEN``, ``X-Pointbot-Token: TOKEN`` or ``?token=TOKEN``.

The JSON content-type rule for state-changing requests is the API's (it has no meaning for
viser); see :mod:`app.api.guard`.
"""

from __future__ import annotations

import hmac
import ipaddress
import secrets
import socket
from collections.abc import Iterable
from dataclasses import dataclass, field
from urllib.parse import urlsplit

LOOPBACK_NAMES = frozenset({"localhost", "127.0.0.1", "::1"})
WILDCARD_HOSTS = frozenset({"", "0.0.0.0", "::"})


def is_loopback(host: str) -> bool:
    """Whether binding to ``host`` keeps a server reachable from this machine only."""
    if host in ("localhost",):
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def generate_token() -> str:
    """A fresh random token (32 URL-safe characters)."""
    return secrets.token_urlsafe(24)


def resolve_token(host: str, token: str | None) -> str | None:
    """The token in force: the one given, else a generated one when ``host`` is not loopback
    (a server reachable from the network is never left open)."""
    if token:
        return token
    return None if is_loopback(host) else generate_token()


def _host_name(value: str) -> str:
    """The host part of a ``Host`` header or netloc, lower-case, without port or brackets."""
    value = value.strip().lower()
    if value.startswith("["):
        return value[1 : value.find("]")] if "]" in value else value[1:]
    if value.count(":") == 1:
        return value.split(":", 1)[0]
    return value


def own_names(host: str) -> set[str]:
    """The names a server bound to ``host`` answers to (the machine's own when a wildcard)."""
    names = set(LOOPBACK_NAMES)
    if host not in WILDCARD_HOSTS:
        names.add(_host_name(host))
        return names
    for name in {socket.gethostname(), socket.getfqdn()}:
        if not name:
            continue
        names.add(name.lower())
        try:
            for info in socket.getaddrinfo(name, None):
                names.add(str(info[4][0]).lower())
        except OSError:
            pass
    return names


@dataclass(frozen=True)
class AccessPolicy:
    """The three rules; ``allowed_hosts`` holds lower-case host names (``*``: any)."""

    allowed_hosts: frozenset[str] = LOOPBACK_NAMES
    allowed_origins: frozenset[str] = field(default_factory=frozenset)
    """Extra origins (``scheme://host[:port]``) besides the server itself."""
    token: str | None = None

    @classmethod
    def for_server(
        cls,
        host: str,
        *,
        token: str | None = None,
        allow_hosts: Iterable[str] = (),
        allow_origins: Iterable[str] = (),
    ) -> AccessPolicy:
        hosts = own_names(host) | {_host_name(h) if h != "*" else "*" for h in allow_hosts}
        origins = frozenset(o.strip().rstrip("/").lower() for o in allow_origins if o.strip())
        return cls(frozenset(hosts), origins, token or None)

    # -- the checks: each returns None when fine, else the reason ------------------------------

    def host_problem(self, host_header: str | None) -> str | None:
        if "*" in self.allowed_hosts:
            return None
        if not host_header:
            return "the request has no Host header"
        if _host_name(host_header) not in self.allowed_hosts:
            return (
                f"Host {host_header[:100]!r} is not this server's "
                "(start pointbot with --allow-host NAME to allow it)"
            )
        return None

    def origin_problem(self, origin: str | None, host_header: str | None) -> str | None:
        if origin is None:
            return None
        normalized = origin.strip().rstrip("/").lower()
        if normalized in self.allowed_origins:
            return None
        parts = urlsplit(normalized)
        same = (
            parts.scheme in ("http", "https")
            and host_header is not None
            and parts.netloc == host_header.strip().lower()
        )
        if same:
            return None
        return (
            f"Origin {origin[:100]!r} is not this server: requests from other web pages are "
            "refused (start pointbot with --allow-origin ORIGIN to allow one)"
        )

    def token_problem(self, presented: str | None) -> str | None:
        if self.token is None:
            return None
        if not presented:
            return "a token is required (Authorization: Bearer TOKEN, or ?token=TOKEN)"
        if not hmac.compare_digest(presented.encode(), self.token.encode()):
            return "the token is wrong"
        return None


def presented_token(headers: dict[str, str], query: dict[str, str]) -> str | None:
    """The token a request presents: the Authorization bearer, X-Pointbot-Token, or ?token=."""
    auth = headers.get("authorization", "")
    if auth[:7].lower() == "bearer ":
        return auth[7:].strip()
    return headers.get("x-pointbot-token") or query.get("token")
