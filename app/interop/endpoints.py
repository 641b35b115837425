"""``zenoh://`` endpoints and the zenoh sessions behind them.

An endpoint is ``zenoh://HOST:PORT[/KEY_EXPR][?listen|?connect]``:

- a source (``--source zenoh://...``) *listens* on ``tcp/HOST:PORT`` by default: it is the place
  several sensors connect to;
- a publisher (``--publish zenoh://...``) *connects* to it by default;
- ``?listen`` / ``?connect`` choose explicitly (e.g. a sensor that others connect to).

Sessions are zenoh peers with multicast scouting off (``network.multicast_scouting``), so nothing
leaves the given endpoints; a connecting peer also listens on ``tcp/HOST:0`` so the peers it
meets through gossip can reach it directly. A connection to a listener that is not up yet is
retried in the background, so processes may start in any order. One process opens one session
per distinct endpoint and mode and shares it (the hub's source and publisher on the same
endpoint use one session).
"""

from __future__ import annotations

import json
import threading
from dataclasses import dataclass
from typing import Any, Literal
from urllib.parse import urlsplit

Mode = Literal["listen", "connect"]


class EndpointError(ValueError):
    """A ``zenoh://`` URL that cannot be used, with what is wrong."""


@dataclass(frozen=True, slots=True)
class ZenohEndpoint:
    """A parsed ``zenoh://`` URL."""

    host: str
    port: int
    key: str
    mode: Mode

    @property
    def locator(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"tcp/{host}:{self.port}"

    def url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        key = f"/{self.key}" if self.key else ""
        return f"zenoh://{host}:{self.port}{key}?{self.mode}"


def parse_endpoint(url: str, default_mode: Mode, default_key: str = "") -> ZenohEndpoint:
    """Parses ``zenoh://HOST:PORT[/KEY][?listen|?connect]``; raises :class:`EndpointError`."""
    if not url.startswith("zenoh://"):
        raise EndpointError(f"{url!r}: a zenoh endpoint starts with zenoh://")
    parts = urlsplit(url)
    try:
        port = parts.port
    except ValueError as error:
        raise EndpointError(f"{url!r}: bad port: {error}") from None
    host = parts.hostname
    if not host or port is None:
        raise EndpointError(f"{url!r}: expected zenoh://HOST:PORT (e.g. zenoh://127.0.0.1:7447)")
    query = parts.query.strip()
    if query not in ("", "listen", "connect"):
        raise EndpointError(f"{url!r}: unknown option {query!r}; expected ?listen or ?connect")
    mode: Mode = query if query in ("listen", "connect") else default_mode  # type: ignore[assignment]
    key = parts.path.strip("/") or default_key
    if any(c in key for c in " #?$") or "//" in key:
        raise EndpointError(f"{url!r}: {key!r} is not a valid key expression")
    return ZenohEndpoint(host, port, key, mode)


def session_config(endpoint: ZenohEndpoint, multicast_scouting: bool = False) -> Any:
    """The zenoh peer configuration for an endpoint (see the module docstring)."""
    import zenoh

    config = zenoh.Config()
    config.insert_json5("mode", '"peer"')
    config.insert_json5("scouting/multicast/enabled", json.dumps(multicast_scouting))
    own_host = f"[{endpoint.host}]" if ":" in endpoint.host else endpoint.host
    if endpoint.mode == "listen":
        config.insert_json5("listen/endpoints", json.dumps([endpoint.locator]))
    else:
        config.insert_json5("listen/endpoints", json.dumps([f"tcp/{own_host}:0"]))
        config.insert_json5("connect/endpoints", json.dumps([endpoint.locator]))
        config.insert_json5(
            "connect/retry",
            '{"period_init_ms": 100, "period_max_ms": 1000, "period_increase_factor": 2}',
        )
    return config


class _Sessions:
    """Reference-counted sessions by (locator, mode): one per endpoint per process."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._open: dict[tuple[str, str, bool], tuple[Any, int]] = {}

    def acquire(self, endpoint: ZenohEndpoint, multicast_scouting: bool = False) -> Any:
        try:
            import zenoh
        except ImportError:
            raise RuntimeError(
                "zenoh is not installed: pip install 'pointbot[zenoh]' (eclipse-zenoh)"
            ) from None
        key = (endpoint.locator, endpoint.mode, multicast_scouting)
        with self._lock:
            listening = (endpoint.locator, "listen", multicast_scouting)
            if endpoint.mode == "connect" and listening in self._open:
                key = listening  # this process is the listener: publish through it
            if key in self._open:
                session, count = self._open[key]
                self._open[key] = (session, count + 1)
                return session
            try:
                session = zenoh.open(session_config(endpoint, multicast_scouting))
            except Exception as error:  # zenoh raises its own ZError
                raise RuntimeError(
                    f"{endpoint.url()}: cannot open a zenoh session: {error}"
                ) from None
            self._open[key] = (session, 1)
            return session

    def release(self, session: Any) -> None:
        with self._lock:
            for key, (open_session, count) in list(self._open.items()):
                if open_session is session:
                    if count > 1:
                        self._open[key] = (open_session, count - 1)
                        return
                    del self._open[key]
                    break
            else:
                return
        session.close()


SESSIONS = _Sessions()
