"""The API tests' shared client: each module starts its own server (``server`` fixture)."""

from __future__ import annotations

import httpx
import pytest

from tests.server_support import JSON_HEADERS, WAIT_S


@pytest.fixture(scope="module")
def client(server):
    """An HTTP client of the module's server that sends JSON, as a program calling the API does."""
    with httpx.Client(
        base_url=server.api_url, timeout=WAIT_S, trust_env=False, headers=JSON_HEADERS
    ) as c:
        yield c
