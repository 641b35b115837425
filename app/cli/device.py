"""``pointbot record``, ``convert`` and ``send``: moving skeleton frames between sources and files.

- ``record`` writes any source (synthetic, a scenario, a replay, the Azure Kinect, a webcam or
  video file, a RealSense) to a durable JSONL file;
- ``convert`` turns NTU RGB+D ``.skeleton`` files (or JSONL in another joint set) into pointbot's
  canonical JSONL;
- ``send`` streams a recording to a running server's ingest endpoint at its recorded rate, to
  test the pipeline end to end as an external tracker would feed it.
"""

from __future__ import annotations

import json
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Annotated
from urllib.parse import urlparse

import typer
from rich.console import Console
from rich.markup import escape

from app.cli.errors import connection_fix, fail, require_recording
from app.cli.options import ConfigOption, SetOption, build_config
from app.cli.recorders import open_recorder
from app.device.frame_format import FrameFormatError, encode_frame
from app.device.recordings import RecordingFormat, read_recording
from app.device.registry import common_options, open_source, resolve
from app.device.source import EndOfStream
from app.pipeline.skeleton import Frame

err = Console(stderr=True, soft_wrap=True)
#: Sources that report a missing device in their status instead of raising.
SENSORS = ("azure-kinect", "webcam", "realsense")


def register(app: typer.Typer) -> None:
    """Adds this module's commands to the ``pointbot`` app."""
    app.command("record")(record)
    app.command("convert")(convert)
    app.command("send")(send)


def record(
    out: Annotated[
        Path, typer.Option("--out", help="The file to write: .jsonl, or .mcap (with events).")
    ],
    source: Annotated[
        str,
        typer.Option(
            "--source",
            help="synthetic, scenario[:NAME], replay:FILE (or a path), azure-kinect, "
            "webcam[:INDEX|:VIDEO], realsense (see pointbot serve for ingest).",
        ),
    ] = "synthetic",
    seconds: Annotated[
        float | None, typer.Option("--seconds", help="Stop after this much stream time.")
    ] = None,
    max_frames: Annotated[int | None, typer.Option("--frames", help="Stop after N frames.")] = None,
    fast: Annotated[
        bool, typer.Option("--fast", help="Do not pace synthetic sources and replays in real time.")
    ] = False,
    noise: Annotated[
        bool, typer.Option("--noise/--no-noise", help="Synthetic sources: the sensor model.")
    ] = True,
    seed: Annotated[int, typer.Option("--seed", help="Synthetic sources: the random seed.")] = 0,
    config_file: ConfigOption = None,
    overrides: SetOption = None,
) -> None:
    """Records a source to JSONL (or MCAP by the suffix) until it ends, --seconds/--frames are
    reached, or Ctrl-C."""
    try:
        spec = resolve(source)
    except ValueError as error:
        raise typer.BadParameter(str(error), param_hint="--source") from None
    name = spec.name
    if spec.entry.needs_server:
        raise typer.BadParameter(
            "the ingest source is fed through a running server (pointbot serve); record there",
            param_hint="--source",
        )
    if name == "synthetic" and seconds is None and max_frames is None:
        err.print("recording the live synthetic source until Ctrl-C (or pass --seconds)")
    options = common_options(spec.entry, realtime=not fast, noise=noise, seed=seed)
    try:
        src = open_source(name, **{**spec.options, **options})
    except (ValueError, OSError, RuntimeError) as error:
        err.print(f"[red]error:[/red] {escape(str(error))}", highlight=False)
        raise typer.Exit(2) from None
    first_t: float | None = None
    written = 0
    try:
        src.start()
        config = build_config(config_file, None, overrides)
        if name == "zenoh":  # fused frames are in the level frame (app.interop.source)
            from app.interop.hub import prepare_config

            config = prepare_config(config)
        with open_recorder(out, config=config) as recorder:
            while True:
                try:
                    frame = src.read(timeout=0.5)
                except EndOfStream:
                    status = src.status()
                    if name in SENSORS and written == 0 and status.last_error:
                        raise OSError(status.last_error) from None
                    break
                if frame is None:
                    status = src.status()
                    if not status.connected and status.last_error and name in SENSORS:
                        raise OSError(status.last_error)
                    continue
                first_t = frame.t if first_t is None else first_t
                if seconds is not None and frame.t - first_t >= seconds:
                    break
                recorder.write(frame)
                written = recorder.frames
                if max_frames is not None and written >= max_frames:
                    break
    except KeyboardInterrupt:
        err.print("interrupted; the recording is complete up to the last frame")
    except (FrameFormatError, OSError) as error:
        err.print(f"[red]error:[/red] {escape(str(error))}", highlight=False)
        if written == 0:
            out.unlink(missing_ok=True)  # nothing recorded: leave no empty file behind
        raise typer.Exit(2) from None
    finally:
        src.stop()
    status = src.status()
    err.print(
        f"recorded {written} frames to {out} "
        f"(dropped {status.frames_dropped}, errors {status.errors})"
    )


def convert(
    inputs: Annotated[list[Path], typer.Argument(help="NTU .skeleton or JSONL recordings.")],
    out: Annotated[Path | None, typer.Option("--out", help="Output file (one input only).")] = None,
    out_dir: Annotated[
        Path | None, typer.Option("--out-dir", help="Directory for the outputs (NAME.jsonl).")
    ] = None,
    fmt: Annotated[
        RecordingFormat, typer.Option("--format", help="Input format; auto goes by extension.")
    ] = "auto",
    to: Annotated[
        str | None,
        typer.Option("--to", help="With --out-dir: the output suffix, .jsonl (default) or .mcap."),
    ] = None,
    config_file: ConfigOption = None,
    overrides: SetOption = None,
) -> None:
    """Converts recordings into pointbot's canonical JSONL (Kinect v2 joints, metres) or MCAP.

    The output format goes by the suffix of --out (``.mcap``: frames, the recognizer's events
    and the pointing pose and ray as ROS 2 messages; otherwise JSONL).
    """
    if out is not None and len(inputs) != 1:
        raise typer.BadParameter("--out takes one input; use --out-dir for several")
    config = build_config(config_file, None, overrides)
    failed = False
    suffix = to if to is None or to.startswith(".") else f".{to}"
    for path in inputs:
        target = out or (out_dir or path.parent) / (path.stem + (suffix or ".jsonl"))
        if target.resolve() == path.resolve():
            err.print(f"[red]error:[/red] {escape(str(path))}: output would overwrite the input")
            failed = True
            continue
        try:
            with open_recorder(target, fsync_interval_s=None, config=config) as recorder:
                for frame in read_recording(path, fmt, on_warning=_warn):
                    recorder.write(frame)
        except (FrameFormatError, OSError, ValueError) as error:
            err.print(f"[red]error:[/red] {escape(str(error))}", highlight=False)
            target.unlink(missing_ok=True)
            failed = True
            continue
        err.print(f"{path} -> {target}: {recorder.frames} frames")
    if failed:
        raise typer.Exit(2)


def _warn(message: str) -> None:
    err.print(f"[yellow]warning:[/yellow] {escape(message)}", highlight=False)


def endpoint(url: str) -> tuple[str, str]:
    """(kind, full URL): ``ws``/``http``, with the default path added when the URL has none."""
    parsed = urlparse(url)
    if parsed.scheme in ("ws", "wss"):
        kind, default = "ws", "/ws/frames"
    elif parsed.scheme in ("http", "https"):
        kind, default = "http", "/api/frames"
    else:
        raise ValueError(f"--url must start with http://, https://, ws:// or wss://, got {url!r}")
    if parsed.path in ("", "/"):  # (keeps a ?token=... query where it belongs)
        url = parsed._replace(path=default).geturl()
    return kind, url


def paced(
    frames: Iterator[Frame], speed: float, rebase_to: float | None, fast: bool = False
) -> Iterator[Frame]:
    """Frames released at their recorded rate (÷ speed), with times rebased to ``rebase_to``.

    Rebasing (to the wall-clock time of the run, by default) keeps ``t`` increasing across runs,
    which the server's ingest requires.
    """
    start_wall = time.monotonic()
    first_t: float | None = None
    for frame in frames:
        first_t = frame.t if first_t is None else first_t
        if not fast:
            delay = start_wall + (frame.t - first_t) / speed - time.monotonic()
            if delay > 0:
                time.sleep(delay)
        if rebase_to is not None:
            frame = Frame(rebase_to + (frame.t - first_t), frame.bodies)
        yield frame


def send(
    file: Annotated[Path, typer.Argument(help="A recording: .jsonl frames or NTU .skeleton.")],
    url: Annotated[
        str,
        typer.Option(
            "--url",
            help="Server ingest URL: ws://HOST:PORT or http://HOST:PORT (the paths /ws/frames "
            "and /api/frames are added when absent).",
        ),
    ] = "ws://127.0.0.1:8000/ws/frames",
    speed: Annotated[float, typer.Option("--speed", help="Playback speed factor.")] = 1.0,
    fast: Annotated[bool, typer.Option("--fast", help="Send as fast as possible.")] = False,
    loop: Annotated[bool, typer.Option("--loop", help="Repeat the recording forever.")] = False,
    rebase: Annotated[
        bool,
        typer.Option(
            "--rebase/--no-rebase",
            help="Shift t to the current Unix time, so repeated sends keep t increasing (with "
            "--fast, wait the recording's duration before re-sending).",
        ),
    ] = True,
    batch: Annotated[int, typer.Option("--batch", help="HTTP: frames per POST.", min=1)] = 1,
    fmt: Annotated[
        RecordingFormat, typer.Option("--format", help="File format; auto goes by extension.")
    ] = "auto",
) -> None:
    """Streams a recording to a running server, as an external tracker would."""
    if speed <= 0:
        raise typer.BadParameter("--speed must be positive")
    require_recording(file)
    try:
        kind, full_url = endpoint(url)
    except ValueError as error:
        raise typer.BadParameter(str(error), param_hint="--url") from None

    def frames() -> Iterator[Frame]:
        offset = time.time() if rebase else None
        while True:
            last = None
            for frame in paced(read_recording(file, fmt, on_warning=_warn), speed, offset, fast):
                last = frame
                yield frame
            if not loop or last is None:
                return
            offset = last.t + 1.0 / 30.0 if offset is not None else None

    sent = rejected = 0
    try:
        if kind == "ws":
            sent, rejected = _send_ws(full_url, frames())
        else:
            sent, rejected = _send_http(full_url, frames(), batch)
    except KeyboardInterrupt:
        err.print("interrupted")
    except ConnectionError as error:
        fail(f"{full_url}: {_reason(error)}", connection_fix(full_url))
    except (FrameFormatError, OSError, ValueError) as error:
        fail(str(error))
    err.print(f"sent {sent} frames to {full_url}" + (f", {rejected} rejected" if rejected else ""))
    if rejected:
        raise typer.Exit(1)


def _send_ws(url: str, frames: Iterator[Frame]) -> tuple[int, int]:
    """Sends one frame per message; the server answers only bad frames (``?ack=errors``)."""
    from websockets.exceptions import WebSocketException
    from websockets.sync.client import connect

    if not urlparse(url).query:
        url += "?ack=errors"
    sent = rejected = 0

    def drain(timeout: float) -> None:
        nonlocal rejected
        while True:
            try:
                reply = ws.recv(timeout=timeout)
            except TimeoutError:
                return
            try:
                answer = json.loads(reply)
            except ValueError:
                answer = {}
            if isinstance(answer, dict) and "error" in answer:
                rejected += 1
                if rejected <= 3:
                    _warn(f"server rejected: {answer.get('where', '')} {answer.get('message')}")

    try:
        ws_connection = connect(url, open_timeout=5.0)
    except OSError as error:  # refused, unreachable, no such host, timed out
        raise ConnectionError(_reason(error)) from None
    except WebSocketException as error:  # something answers, but not pointbot's ingest
        raise ConnectionError(f"not a pointbot ingest WebSocket ({error})") from None
    try:
        with ws_connection as ws:
            for frame in frames:
                ws.send(encode_frame(frame))
                sent += 1
                drain(0.0)
            drain(0.2)  # replies to the last frames may still be on their way
    except WebSocketException as error:
        raise OSError(f"{url}: {error}") from None
    return sent, rejected


def _reason(error: BaseException) -> str:
    """An OSError in words, without its ``[Errno N]`` prefix."""
    if isinstance(error, ConnectionRefusedError):
        return "connection refused (no server listening there)"
    if isinstance(error, OSError) and error.strerror:
        return error.strerror[0].lower() + error.strerror[1:]
    return str(error)


def _send_http(url: str, frames: Iterator[Frame], batch: int) -> tuple[int, int]:
    sent = rejected = 0
    pending: list[str] = []

    def flush() -> None:
        nonlocal sent, rejected
        if not pending:
            return
        body = ("\n".join(pending) + "\n").encode("utf-8")
        request = urllib.request.Request(
            url, data=body, method="POST", headers={"Content-Type": "application/x-ndjson"}
        )
        try:
            with urllib.request.urlopen(request, timeout=10.0) as response:
                reply = response.read()
        except urllib.error.HTTPError as error:
            detail = error.read().decode("utf-8", "replace")[:500]
            raise OSError(f"{url}: HTTP {error.code}: {detail}") from None
        except urllib.error.URLError as error:
            reason = error.reason
            raise ConnectionError(
                _reason(reason) if isinstance(reason, OSError) else str(reason)
            ) from None
        sent += len(pending)
        try:
            result = json.loads(reply)
        except ValueError:
            result = {}
        if isinstance(result, dict) and isinstance(result.get("rejected"), int):
            rejected += result["rejected"]
            for message in result.get("errors", [])[:3]:
                _warn(f"server rejected: {message}")
        pending.clear()

    for frame in frames:
        pending.append(encode_frame(frame))
        if len(pending) >= batch:
            flush()
    flush()
    return sent, rejected
