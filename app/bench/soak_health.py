"""The soak's health poller: its own process, so the crowd's clients cannot delay its clock.

``python -m app.bench.soak_health API REFERENCE_API SECONDS`` asks ``API/api/health`` every
100 ms over one keep-alive connection, and each time right after that the idle reference server,
and prints both sets of latency figures as JSON.
"""

from __future__ import annotations

import http.client
import json
import sys
import time
from typing import Any
from urllib.parse import urlsplit

import numpy as np

HEALTH_PERIOD_S = 0.1


class HealthClient:
    """``GET /api/health`` over one keep-alive connection (reconnecting after an error)."""

    def __init__(self, api: str) -> None:
        parts = urlsplit(api)
        self._address = (parts.hostname or "127.0.0.1", parts.port or 80)
        self._connection: http.client.HTTPConnection | None = None

    def get(self) -> dict[str, Any]:
        if self._connection is None:
            self._connection = http.client.HTTPConnection(*self._address, timeout=10.0)
        try:
            self._connection.request("GET", "/api/health")
            response = self._connection.getresponse()
            body = response.read()
        except (OSError, http.client.HTTPException):
            self._connection.close()
            self._connection = None
            raise
        if response.status != 200:
            raise OSError(f"/api/health: HTTP {response.status}")
        return json.loads(body)


def poll_health(api: str, reference_api: str, seconds: float) -> dict[str, Any]:
    """Asks /api/health every 100 ms over one keep-alive connection, and an idle reference
    server right after each time; latency figures for both."""
    latencies: list[float] = []
    reference: list[float] = []
    errors = 0
    end = time.monotonic() + seconds
    client, idle = HealthClient(api), HealthClient(reference_api)
    while time.monotonic() < end:
        started = time.perf_counter()
        try:
            client.get()
            latencies.append((time.perf_counter() - started) * 1000.0)
            asked = time.perf_counter()
            idle.get()
            reference.append((time.perf_counter() - asked) * 1000.0)
        except (OSError, http.client.HTTPException, ValueError):
            errors += 1
        time.sleep(max(0.0, HEALTH_PERIOD_S - (time.perf_counter() - started)))
    return {"health_ms": _figures(latencies), "reference_ms": _figures(reference), "errors": errors}


def _figures(values_ms: list[float]) -> dict[str, float]:
    values = np.asarray(values_ms) if values_ms else np.asarray([float("nan")])
    return {
        "p50": round(float(np.percentile(values, 50)), 2),
        "p99": round(float(np.percentile(values, 99)), 2),
        "max": round(float(values.max()), 2),
        "n": len(values_ms),
    }


if __name__ == "__main__":
    print(json.dumps(poll_health(sys.argv[1], sys.argv[2], float(sys.argv[3]))))
