"""``pointbot record``, ``convert`` and ``send``, run as a user would (real loopback servers)."""

from __future__ import annotations

import json
import threading
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import pytest
from typer.testing import CliRunner

from app.cli import app
from app.device.frame_format import read_frames
from app.device.ingest import IngestSource
from app.device.ntu import read_ntu
from app.device.synthetic.scenarios import make_scenario
from tests.device.test_recording import assert_same_frames

runner = CliRunner(env={"COLUMNS": "300", "NO_COLOR": "1", "TERM": "dumb"})


def test_record_a_scenario_fast(tmp_path: Path) -> None:
    out = tmp_path / "sc.jsonl"
    result = runner.invoke(
        app, ["record", "--source", "scenario:pointing", "--fast", "--no-noise", "--out", str(out)]
    )
    assert result.exit_code == 0, result.output
    frames = list(read_frames(out))
    expected = list(make_scenario("pointing").frames())
    assert len(frames) == len(expected) and f"recorded {len(expected)} frames" in result.output
    assert_same_frames(frames, expected)
    assert out.read_text().splitlines()[0].startswith('{"format":"pointbot-frames"')


def test_record_stops_after_seconds_or_frames(tmp_path: Path) -> None:
    out = tmp_path / "syn.jsonl"
    result = runner.invoke(
        app, ["record", "--source", "synthetic", "--fast", "--seconds", "2", "--out", str(out)]
    )
    assert result.exit_code == 0, result.output
    frames = list(read_frames(out))
    assert 55 <= len(frames) <= 61 and frames[-1].t - frames[0].t < 2.0
    result = runner.invoke(
        app, ["record", "--source", "synthetic", "--fast", "--frames", "7", "--out", str(out)]
    )
    assert result.exit_code == 0 and len(list(read_frames(out))) == 7


def test_record_rejects_bad_sources(tmp_path: Path) -> None:
    result = runner.invoke(app, ["record", "--source", "webcam", "--out", str(tmp_path / "x")])
    assert result.exit_code == 2 and "unknown source" in result.output
    result = runner.invoke(app, ["record", "--source", "ingest", "--out", str(tmp_path / "x")])
    assert result.exit_code == 2 and "running server" in result.output


def test_record_replays_a_file(tmp_path: Path, ntu_files: list[Path]) -> None:
    out = tmp_path / "copy.jsonl"
    result = runner.invoke(
        app, ["record", "--source", f"replay:{ntu_files[0]}", "--fast", "--out", str(out)]
    )
    assert result.exit_code == 0, result.output
    assert_same_frames(list(read_frames(out)), list(read_ntu(ntu_files[0])))


def test_convert_ntu_to_jsonl(tmp_path: Path, ntu_files: list[Path]) -> None:
    result = runner.invoke(app, ["convert", *map(str, ntu_files), "--out-dir", str(tmp_path)])
    assert result.exit_code == 0, result.output
    for path in ntu_files:
        converted = tmp_path / f"{path.stem}.jsonl"
        assert_same_frames(list(read_frames(converted)), list(read_ntu(path)))
    single = tmp_path / "one.jsonl"
    result = runner.invoke(app, ["convert", str(ntu_files[0]), "--out", str(single)])
    assert result.exit_code == 0 and single.exists()


def test_convert_reports_a_broken_file(tmp_path: Path) -> None:
    bad = tmp_path / "bad.skeleton"
    bad.write_text("3\r\n1\r\n")
    result = runner.invoke(app, ["convert", str(bad), "--out-dir", str(tmp_path)])
    assert result.exit_code == 2
    assert "bad.skeleton: line 3" in result.output
    assert not (tmp_path / "bad.jsonl").exists()  # no half-converted output left behind


@pytest.fixture
def recording(tmp_path: Path) -> Path:
    out = tmp_path / "short.jsonl"
    runner.invoke(app, ["record", "--source", "synthetic", "--fast", "--frames", "20",
                        "--out", str(out)])  # fmt: skip
    return out


@pytest.fixture
def http_ingest() -> Iterator[tuple[str, IngestSource]]:
    """A real HTTP server on loopback feeding an ingest source, like the server's endpoint."""
    source = IngestSource()

    class Handler(BaseHTTPRequestHandler):
        def do_POST(self) -> None:
            length = int(self.headers["Content-Length"])
            report = source.submit_text(self.rfile.read(length))
            body = json.dumps(report.to_obj()).encode()
            self.send_response(200 if not report.rejected else 400)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)

        def log_message(self, *args: object) -> None:
            pass

    server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}", source
    server.shutdown()
    server.server_close()


def test_send_over_http(recording: Path, http_ingest: tuple[str, IngestSource]) -> None:
    url, source = http_ingest
    result = runner.invoke(app, ["send", str(recording), "--url", url, "--fast", "--batch", "4"])
    assert result.exit_code == 0, result.output
    assert "sent 20 frames" in result.output and "/api/frames" in result.output
    assert source.pending() == 20
    original = list(read_frames(recording))
    received = [source.read(0) for _ in range(20)]
    # Rebased to the current time, 1/30 s apart as recorded; the same bodies.
    assert received[1].t - received[0].t == pytest.approx(original[1].t - original[0].t, abs=1e-5)  # type: ignore[union-attr]
    assert (received[5].bodies[0].joints == original[5].bodies[0].joints).all()  # type: ignore[union-attr]
    assert received[0].t > 1e9  # type: ignore[union-attr]  # rebased onto the Unix epoch clock


def test_send_reports_server_rejections(
    recording: Path, http_ingest: tuple[str, IngestSource]
) -> None:
    url, _ = http_ingest
    result = runner.invoke(app, ["send", str(recording), "--url", url, "--fast", "--no-rebase"])
    assert result.exit_code == 0
    result = runner.invoke(app, ["send", str(recording), "--url", url, "--fast", "--no-rebase"])
    assert (
        result.exit_code == 2
        and "HTTP 400" in result.output
        and "does not increase" in (result.output)
    )


def test_send_over_websocket(recording: Path) -> None:
    from websockets.sync.server import serve

    source = IngestSource()

    def handler(ws) -> None:  # type: ignore[no-untyped-def]
        for message in ws:
            source.submit_line(message)

    with serve(handler, "127.0.0.1", 0) as server:
        thread = threading.Thread(target=server.serve_forever, daemon=True)
        thread.start()
        port = server.socket.getsockname()[1]
        result = runner.invoke(app, ["send", str(recording), "--url", f"ws://127.0.0.1:{port}",
                                     "--speed", "20"])  # fmt: skip
        assert result.exit_code == 0, result.output
        for _ in range(200):
            if source.pending() == 20:
                break
            threading.Event().wait(0.02)
        server.shutdown()
    assert source.pending() == 20 and source.status().errors == 0


def test_send_refuses_bad_urls(recording: Path) -> None:
    result = runner.invoke(app, ["send", str(recording), "--url", "ftp://x"])
    assert result.exit_code == 2 and "--url must start with" in result.output
    result = runner.invoke(app, ["send", str(recording), "--url", "http://127.0.0.1:9", "--fast"])
    assert result.exit_code == 2 and "error" in result.output


def test_record_from_a_missing_azure_kinect_fails_clearly(tmp_path: Path) -> None:
    import importlib.util

    if importlib.util.find_spec("pykinect_azure") is not None:
        pytest.skip("pykinect_azure is installed here")
    out = tmp_path / "az.jsonl"
    result = runner.invoke(app, ["record", "--source", "azure-kinect", "--out", str(out)])
    assert result.exit_code == 2
    assert "pip install 'pointbot[azure]'" in result.output
    assert not out.exists()
