"""Same-origin by default and the token, on a real uvicorn and a real viser (loopback only).

Every way a web page in the operator's browser could reach the robot is tried: a foreign Host
(DNS rebinding), a foreign Origin (a cross-site fetch or WebSocket), a form or text/plain POST.
"""

from __future__ import annotations

import logging
import socket
import time

import httpx
import pytest
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

from app.access import AccessPolicy, is_loopback, resolve_token
from app.config import PointbotConfig
from app.http_server import HeaderTimeoutH11Protocol, listening_socket
from app.server import start_server
from app.viser_guard import viser_host
from tests.server_support import WAIT_S

EVIL = "http://evil.example"


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory):
    running = start_server(
        PointbotConfig(), "ingest", recordings_dir=tmp_path_factory.mktemp("recordings")
    )
    yield running
    running.stop()


@pytest.fixture(scope="module")
def client(server):
    with httpx.Client(base_url=server.api_url, timeout=WAIT_S, trust_env=False) as c:
        yield c


JSON = {"content-type": "application/json"}


def _ws_refused(url: str, **kwargs) -> int:
    with (
        pytest.raises(InvalidStatus) as refused,
        connect(url, open_timeout=WAIT_S, proxy=None, **kwargs),
    ):
        pass
    return refused.value.response.status_code


def _ws_as_host(port: int, path: str, host: str, **kwargs) -> int:
    """The status a WebSocket handshake gets when it names ``host`` (DNS rebinding)."""
    sock = socket.create_connection(("127.0.0.1", port), timeout=WAIT_S)
    return _ws_refused(f"ws://{host}:{port}{path}", sock=sock, **kwargs)


# ---- Host -------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("method", "path"),
    [("GET", "/api/health"), ("GET", "/api/config"), ("PATCH", "/api/config"), ("GET", "/")],
)
def test_a_foreign_host_is_refused_on_rest(client, method, path) -> None:
    response = client.request(method, path, headers={"Host": "evil.example", **JSON}, content=b"{}")
    assert response.status_code == 403
    detail = response.json()["detail"]
    assert detail["error"] == "forbidden_host" and "evil.example" in detail["message"]


def test_the_servers_own_names_are_accepted(server, client) -> None:
    for host in (f"127.0.0.1:{server.port}", f"localhost:{server.port}", "127.0.0.1"):
        assert client.get("/api/health", headers={"Host": host}).status_code == 200


@pytest.mark.parametrize("path", ["/ws/events", "/ws/frames"])
def test_a_foreign_host_is_refused_on_both_websockets(server, path) -> None:
    assert _ws_as_host(server.port, path, "evil.example") == 403


def test_a_foreign_host_is_refused_by_viser(server) -> None:
    page = httpx.get(
        f"http://127.0.0.1:{server.viser_port}/",
        headers={"Host": "evil.example"},
        trust_env=False,
        timeout=WAIT_S,
    )
    assert page.status_code == 403 and "not this server" in page.text
    assert httpx.get(server.viser_url, trust_env=False, timeout=WAIT_S).status_code == 200
    assert _ws_as_host(server.viser_port, "/", "evil.example") == 403


# ---- Origin -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("method", "path"),
    [
        ("POST", "/api/robot/reset"),
        ("POST", "/api/robot/pause"),
        ("POST", "/api/recordings/start"),
        ("PATCH", "/api/config"),
        ("POST", "/api/frames"),
        ("GET", "/api/state"),
    ],
)
def test_a_foreign_origin_is_refused_on_rest(server, client, method, path) -> None:
    before = client.get("/api/robot").json()
    response = client.request(method, path, headers={"Origin": EVIL, **JSON}, content=b"{}")
    assert response.status_code == 403
    assert response.json()["detail"]["error"] == "forbidden_origin"
    assert client.get("/api/recordings/status").json()["recording"] is False
    assert client.get("/api/robot").json()["paused"] == before["paused"]


@pytest.mark.parametrize("path", ["/ws/events", "/ws/frames"])
def test_a_foreign_origin_is_refused_on_both_websockets(server, path) -> None:
    assert _ws_refused(f"{server.ws_url}{path}", origin=EVIL) == 403
    # The page served by pointbot itself may connect.
    own = f"http://127.0.0.1:{server.port}"
    with connect(f"{server.ws_url}{path}", origin=own, open_timeout=WAIT_S, proxy=None):
        pass


def test_a_foreign_origin_is_refused_by_viser(server) -> None:
    import viser

    url = f"ws://127.0.0.1:{server.viser_port}/"
    protocol = [f"viser-v{viser.__version__}"]
    assert _ws_refused(url, origin=EVIL, subprotocols=protocol) == 403
    own = f"http://127.0.0.1:{server.viser_port}"
    with connect(url, origin=own, subprotocols=protocol, open_timeout=WAIT_S, proxy=None) as ws:
        assert ws.recv(timeout=WAIT_S)  # viser talks to its own page


# ---- content type -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("path", "content_type", "body"),
    [
        ("/api/frames", "text/plain", b'{"t": 1.0, "bodies": []}'),
        ("/api/frames", "application/x-www-form-urlencoded", b"t=1"),
        ("/api/frames", "multipart/form-data; boundary=x", b"--x--"),
        ("/api/robot/reset", "application/x-www-form-urlencoded", b""),
        ("/api/robot/pause", "text/plain", b""),
        ("/api/recordings/start", "application/x-www-form-urlencoded", b"name=x"),
        ("/api/robot/reset", None, b""),
        ("/api/robot/reset", "application/x-ndjson", b""),  # JSON Lines is for frames only
    ],
)
def test_forms_and_plain_text_cannot_change_anything(client, path, content_type, body) -> None:
    headers = {"content-type": content_type} if content_type else {}
    frames = client.get("/api/health").json()["source_status"]["detail"]["accepted"]
    response = client.post(path, content=body, headers=headers)
    assert response.status_code == 415, response.text
    detail = response.json()["detail"]
    assert detail["error"] == "unsupported_media_type" and "application/json" in detail["message"]
    assert client.get("/api/recordings/status").json()["recording"] is False
    assert client.get("/api/health").json()["source_status"]["detail"]["accepted"] == frames


def test_json_and_json_lines_are_accepted(client) -> None:
    assert client.post("/api/robot/pause?paused=false", headers=JSON).status_code == 200
    lines = b'{"t": 5000.0, "bodies": []}\n{"t": 5000.1, "bodies": []}\n'
    ndjson = {"content-type": "application/x-ndjson"}
    response = client.post("/api/frames?producer=lines", content=lines, headers=ndjson)
    assert response.json() == {"accepted": 2, "t": 5000.1}
    refused = client.get("/api/health").json()["access_refused"]
    assert refused["unsupported_media_type"] >= 1 and refused["forbidden_origin"] >= 1


# ---- the token --------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def guarded(tmp_path_factory: pytest.TempPathFactory):
    running = start_server(
        PointbotConfig(),
        "ingest",
        token="s3cret-token",
        recordings_dir=tmp_path_factory.mktemp("recordings"),
    )
    yield running
    running.stop()


def test_with_a_token_calls_without_it_get_401(guarded) -> None:
    with httpx.Client(base_url=guarded.api_url, trust_env=False, timeout=WAIT_S) as c:
        for method, path in [
            ("GET", "/api/health"),
            ("GET", "/api/state"),
            ("PATCH", "/api/config"),
            ("POST", "/api/robot/reset"),
            ("POST", "/api/frames"),
        ]:
            response = c.request(method, path, headers=JSON, content=b"{}")
            assert response.status_code == 401, (method, path)
            assert response.json()["detail"]["error"] == "unauthorized"
            assert response.headers["www-authenticate"].startswith("Bearer")
            wrong = c.request(method, path, headers={**JSON, "Authorization": "Bearer nope"})
            assert wrong.status_code == 401 and "wrong" in wrong.json()["detail"]["message"]
        assert c.get("/api/health", headers={"Authorization": "Bearer s3cret-token"}).is_success
        assert c.get("/api/health", headers={"X-Pointbot-Token": "s3cret-token"}).is_success
        assert c.get("/api/health?token=s3cret-token").is_success
        assert c.get("/").status_code == 200  # the page itself holds no data


@pytest.mark.parametrize("path", ["/ws/events", "/ws/frames"])
def test_with_a_token_websockets_without_it_get_401(guarded, path) -> None:
    assert _ws_refused(f"{guarded.ws_url}{path}") == 401
    assert _ws_refused(f"{guarded.ws_url}{path}?token=wrong") == 401
    with connect(f"{guarded.ws_url}{path}?token=s3cret-token", open_timeout=WAIT_S, proxy=None):
        pass
    headers = {"Authorization": "Bearer s3cret-token"}
    with connect(f"{guarded.ws_url}{path}", additional_headers=headers, proxy=None):
        pass


def test_with_a_token_viser_listens_on_loopback_only(guarded) -> None:
    """viser cannot check a token, so it is kept to this machine by design."""
    assert guarded.viser_host == "127.0.0.1"
    address = ("127.0.0.1", guarded.viser_port)
    with socket.create_connection(address, timeout=WAIT_S):
        pass
    assert guarded.viser.get_host() == "127.0.0.1"
    bound = _listening_addresses(guarded.viser_port)
    assert bound and all(is_loopback(address) for address in bound), bound
    policy = AccessPolicy(token="x")
    assert viser_host("0.0.0.0", policy) == "127.0.0.1"
    assert viser_host("0.0.0.0", AccessPolicy()) == "0.0.0.0"


def _listening_addresses(port: int) -> list[str]:
    """The addresses the kernel has a listening TCP socket on ``port`` for (/proc/net/tcp*)."""
    found = []
    for table, family in (("/proc/net/tcp", socket.AF_INET), ("/proc/net/tcp6", socket.AF_INET6)):
        with open(table) as handle:
            next(handle)
            for line in handle:
                local, state = line.split()[1], line.split()[3]
                address, _, hex_port = local.partition(":")
                if state == "0A" and int(hex_port, 16) == port:  # 0A: LISTEN
                    raw = bytes.fromhex(address)
                    # /proc prints each 32-bit word in host (little-endian) order
                    words = b"".join(raw[k : k + 4][::-1] for k in range(0, len(raw), 4))
                    found.append(socket.inet_ntop(family, words))
    return found


def test_a_non_loopback_bind_gets_a_generated_token() -> None:
    assert resolve_token("127.0.0.1", None) is None
    assert resolve_token("localhost", None) is None
    assert resolve_token("::1", None) is None
    generated = resolve_token("0.0.0.0", None)
    assert generated is not None and len(generated) >= 32
    assert resolve_token("0.0.0.0", None) != generated
    assert resolve_token("192.168.1.20", "mine") == "mine"


# ---- the socket -------------------------------------------------------------------------------


def test_accepted_sockets_send_at_once_and_slow_headers_are_cut(server, monkeypatch) -> None:
    sock = listening_socket("127.0.0.1", 0)
    try:
        assert sock.getsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY) == 1
        assert sock.proto == socket.IPPROTO_TCP  # what asyncio checks before setting NODELAY
    finally:
        sock.close()
    monkeypatch.setattr(HeaderTimeoutH11Protocol, "header_timeout_s", 0.5)
    before = HeaderTimeoutH11Protocol.timed_out
    with socket.create_connection(("127.0.0.1", server.port), timeout=WAIT_S) as slow:
        slow.sendall(b"GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\n")  # never finished
        started = time.monotonic()
        assert slow.recv(1024) == b""  # closed by the server
        assert time.monotonic() - started < WAIT_S
    assert HeaderTimeoutH11Protocol.timed_out == before + 1


def test_a_client_hanging_up_mid_body_leaves_no_traceback(server, client, caplog) -> None:
    uvicorn_log = logging.getLogger("uvicorn.error")  # (uvicorn's loggers do not propagate)
    uvicorn_log.addHandler(caplog.handler)
    try:
        _hang_up_mid_body(server, client)
    finally:
        uvicorn_log.removeHandler(caplog.handler)
    assert [r.getMessage() for r in caplog.records if r.levelno >= logging.ERROR] == []


def _hang_up_mid_body(server, client) -> None:
    for path in ("/api/frames", "/api/config"):
        with socket.create_connection(("127.0.0.1", server.port), timeout=WAIT_S) as gone:
            method = "POST" if path == "/api/frames" else "PATCH"
            gone.sendall(
                f"{method} {path} HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                "Content-Type: application/json\r\nContent-Length: 60000\r\n\r\n".encode()
                + b'{"t": 1.0, "bodies": ['
            )
            time.sleep(0.2)  # the server is reading the body when the client goes
    deadline = time.monotonic() + 1.0
    while time.monotonic() < deadline:
        assert client.get("/api/health").status_code == 200
        time.sleep(0.1)
