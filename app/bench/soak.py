"""The soak benchmark: a real ``pointbot serve --source ingest`` under a crowd, for minutes.

What runs, all on loopback against one server process (the real CLI, viser included):

* 4 producers, each one WebSocket on ``/ws/frames?producer=pN&ack=none`` sending 30 frames a
  second of 6 bodies (one of them pointing, again and again; the others standing), each on its
  own time base and with its own body-id prefix;
* 100 event subscribers on ``/ws/events``: 90 read every event, 10 never read a byte (their
  queue on the server fills and its surplus is dropped and counted, which must not cost the
  readers anything);
* 10 viewers of the 3D scene, each a WebSocket client of viser reading every message, as a
  browser tab would;
* a health poller (its own process, so the crowd's clients do not delay its clock) asking
  ``/api/health`` every 100 ms on one keep-alive connection, and each time right after that an
  idle reference server (the same command, nothing connected): the machine's own share of the
  latency, measured in the same run.

The producers run in a process of their own, the subscribers and viewers in this one, so a busy
client cannot make the producers late; a producer whose connection drops reconnects (counted).

It reports events lost per reading subscriber (ids are consecutive, so a gap is a loss),
health latency p50/p99/max, the server's RSS once a minute, and frames sent, accepted and
dropped. ``pointbot bench --only soak --minutes N`` runs it (default 1 minute).
"""

from __future__ import annotations

import asyncio
import json
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import orjson
import websockets
from websockets.asyncio.client import connect
from websockets.typing import Subprotocol

from app.bench.ingest import gesture_stream
from app.bench.soak_health import HealthClient
from app.device.frame_format import frame_to_obj
from app.device.synthetic import SyntheticPerson, VirtualOperator
from app.device.synthetic.body_model import Placement

PRODUCERS = 4
BODIES = 6
RATE_HZ = 30.0
SUBSCRIBERS = 100
NON_READERS = 10
VIEWERS = 10


def producer_frames(seed: int) -> list[dict[str, Any]]:
    """One loop of 6-body frame objects (t is set when sent): body 1 points, 5 stand."""
    pointing = gesture_stream(7, seed=seed)
    n = len(pointing)
    others = []
    for k in range(2, BODIES + 1):
        person = SyntheticPerson(body_id=str(k), placement=Placement(x_m=-1.5 + 0.6 * k))
        others.append(VirtualOperator(person, seed=seed * 10 + k).idle(n / RATE_HZ + 1.0, t0=0.0))
    frames = []
    for i, frame in enumerate(pointing):
        obj = frame_to_obj(frame)
        for stream in others:
            obj["bodies"] += frame_to_obj(stream[i % len(stream)])["bodies"]
        obj.pop("t", None)
        frames.append(obj)
    return frames


@dataclass
class Subscriber:
    reads: bool
    first: int | None = None
    last: int | None = None
    received: int = 0
    gaps: int = 0


@dataclass
class Tally:
    frames_sent: int = 0
    late_sends: int = 0
    viewer_messages: int = 0
    viewer_errors: int = 0
    reconnects: int = 0
    subscribers: list[Subscriber] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)


async def _produce(
    url: str, frames: list[dict[str, Any]], stop: asyncio.Event, tally: Tally
) -> None:
    """30 frames a second on one schedule; a dropped connection is reopened (as a tracker
    would) and counted, and the schedule goes on."""
    period = 1.0 / RATE_HZ
    start = time.monotonic()
    k = 0
    while not stop.is_set():
        try:
            async with connect(url, max_size=None, open_timeout=20) as socket:
                while not stop.is_set():
                    due = start + k * period
                    delay = due - time.monotonic()
                    if delay > 0:
                        await asyncio.sleep(delay)
                    elif delay < -period:
                        tally.late_sends += 1
                    obj = dict(frames[k % len(frames)])
                    obj["t"] = k * period
                    await socket.send(orjson.dumps(obj).decode())
                    tally.frames_sent += 1
                    k += 1
        except (OSError, websockets.WebSocketException) as error:
            tally.reconnects += 1
            if len(tally.errors) < 5:
                tally.errors.append(f"producer: {error!r}")
            await asyncio.sleep(0.5)


async def _subscribe(url: str, sub: Subscriber, stop: asyncio.Event) -> None:
    async with connect(url, max_size=None, open_timeout=20) as socket:
        if not sub.reads:
            await stop.wait()
            return
        while True:  # until cancelled, after the tail of the run has arrived
            message = await socket.recv()
            event_id = orjson.loads(message)["id"]
            if sub.first is None:
                sub.first = event_id
            elif sub.last is not None and event_id != sub.last + 1:
                sub.gaps += max(0, event_id - sub.last - 1)
            sub.last = event_id
            sub.received += 1


async def _view(url: str, stop: asyncio.Event, tally: Tally) -> None:
    protocol = Subprotocol(f"viser-v{_viser_version()}")
    try:
        async with connect(
            url,
            subprotocols=[protocol],
            max_size=None,
            open_timeout=20,  # type: ignore[list-item]
        ) as socket:
            while not stop.is_set():
                try:
                    await asyncio.wait_for(socket.recv(), 0.5)
                except TimeoutError:
                    continue
                tally.viewer_messages += 1
    except (OSError, websockets.WebSocketException) as error:
        tally.viewer_errors += 1
        tally.errors.append(f"viewer: {error}")


def _viser_version() -> str:
    import viser

    return viser.__version__


async def _crowd(api_ws: str, viser_ws: str, seconds: float, tally: Tally) -> None:
    """Subscribers and viewers here; the producers in their own process (so this crowd's
    clients cannot make them late), started once everyone is connected."""
    stop = asyncio.Event()
    tally.subscribers = [Subscriber(reads=i >= NON_READERS) for i in range(SUBSCRIBERS)]
    tasks = [
        asyncio.create_task(_subscribe(f"{api_ws}/ws/events", s, stop)) for s in tally.subscribers
    ]
    tasks += [asyncio.create_task(_view(viser_ws, stop, tally)) for _ in range(VIEWERS)]
    await asyncio.sleep(2.0)  # everyone connected before the first frame
    producers = await asyncio.create_subprocess_exec(
        sys.executable, "-m", "app.bench.soak", "--produce", api_ws, "--seconds", str(seconds),
        stdout=asyncio.subprocess.PIPE,
    )  # fmt: skip
    out, _ = await producers.communicate()
    produced = json.loads(out or b"{}")
    tally.frames_sent = produced.get("frames_sent", 0)
    tally.late_sends = produced.get("late_sends", 0)
    tally.reconnects = produced.get("reconnects", 0)
    tally.errors += produced.get("errors", [])
    stop.set()
    # The tail: the last events, and the dead-man's (the producers just went silent).
    await asyncio.sleep(3.0)
    for task in tasks:
        task.cancel()
    await asyncio.gather(*tasks, return_exceptions=True)


async def _produce_all(api_ws: str, seconds: float) -> dict[str, Any]:
    """The 4 producers for ``seconds`` (the ``--produce`` process)."""
    tally = Tally()
    stop = asyncio.Event()
    frames = [producer_frames(seed) for seed in range(PRODUCERS)]
    tasks = [
        asyncio.create_task(
            _produce(f"{api_ws}/ws/frames?ack=none&producer=p{i}", frames[i], stop, tally)
        )
        for i in range(PRODUCERS)
    ]
    await asyncio.sleep(seconds)
    stop.set()
    for task in tasks:
        try:
            await task
        except Exception as error:  # a producer that failed is a finding, not a crash
            tally.errors.append(f"producer: {error!r}")
    return {
        "frames_sent": tally.frames_sent,
        "late_sends": tally.late_sends,
        "reconnects": tally.reconnects,
        "errors": tally.errors[:5],
    }


def _cpu_s(pid: int) -> float:
    """User + system CPU seconds the process used so far."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _rss_mb(pid: int) -> float:
    text = Path(f"/proc/{pid}/status").read_text()
    match = re.search(r"VmRSS:\s+(\d+) kB", text)
    return int(match.group(1)) / 1024 if match else float("nan")


def _start_server(workdir: str) -> tuple[subprocess.Popen[str], str, str]:
    command = [sys.executable, "-m", "app", "serve", "--source", "ingest", "--port", "0"]
    command += ["--viser-port", "0", "--recordings", workdir]
    server = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    api = viser_url = None
    deadline = time.monotonic() + 60
    assert server.stdout is not None
    while time.monotonic() < deadline and (api is None or viser_url is None):
        line = server.stdout.readline()
        if not line:
            break
        if "API and landing page" in line:
            api = line.split()[-1].rstrip("/")
        elif "3D view" in line:
            viser_url = line.split()[5]
    if api is None or viser_url is None:
        server.kill()
        raise RuntimeError("pointbot serve did not start")
    threading.Thread(target=server.stdout.read, daemon=True).start()  # keep the pipe drained
    return server, api, viser_url


def bench_soak(minutes: float = 1.0) -> dict[str, Any]:
    """Runs the soak for ``minutes`` and returns its figures."""
    seconds = minutes * 60.0
    with tempfile.TemporaryDirectory(prefix="pointbot-soak-") as workdir:
        server, api, viser_url = _start_server(workdir)
        # The same server with nothing to do, asked by the same poller at the same moments: how
        # much of the latency is this machine rather than the load.
        reference, reference_api, _ = _start_server(workdir)
        try:
            return _run(server, api, viser_url, seconds, reference_api)
        finally:
            for process in (server, reference):
                process.terminate()
                try:
                    process.wait(10)
                except subprocess.TimeoutExpired:
                    process.kill()


def _run(
    server: subprocess.Popen[str], api: str, viser_url: str, seconds: float, reference_api: str
) -> dict[str, Any]:
    poller = subprocess.Popen(
        [sys.executable, "-m", "app.bench.soak_health", api, reference_api, str(seconds + 2)],
        stdout=subprocess.PIPE,
        text=True,
    )
    rss: list[float] = [round(_rss_mb(server.pid), 1)]
    cpu0, wall0 = _cpu_s(server.pid), time.monotonic()
    done = threading.Event()

    def sample_rss() -> None:
        while not done.wait(60.0):
            rss.append(round(_rss_mb(server.pid), 1))

    sampler = threading.Thread(target=sample_rss, daemon=True)
    sampler.start()
    tally = Tally()
    api_ws = api.replace("http://", "ws://")
    asyncio.run(_crowd(api_ws, viser_url.replace("http://", "ws://"), seconds, tally))
    done.set()
    rss.append(round(_rss_mb(server.pid), 1))
    cpu_share = (_cpu_s(server.pid) - cpu0) / (time.monotonic() - wall0)
    polled = json.loads(poller.communicate(timeout=60)[0] or "{}")
    health = HealthClient(api).get()
    last_id = health["last_event_id"]
    readers = [s for s in tally.subscribers if s.reads]
    lost = [
        s.gaps + (last_id - s.last if s.last is not None else 0) if s.first is not None else -1
        for s in readers
    ]
    detail = health["source_status"]["detail"]
    return {
        "minutes": round(seconds / 60.0, 2),
        "load": {
            "producers": PRODUCERS,
            "rate_hz": RATE_HZ,
            "bodies_per_frame": BODIES,
            "event_subscribers": SUBSCRIBERS,
            "never_reading": NON_READERS,
            "viewers": VIEWERS,
        },
        "frames": {
            "sent": tally.frames_sent,
            "accepted": detail["accepted"],
            "rejected": health["source_status"]["errors"],
            "dropped_in_queue": health["source_status"]["frames_dropped"],
            "processed": health["frames"],
            "late_sends": tally.late_sends,
            "producer_reconnects": tally.reconnects,
        },
        "events": {
            "published": last_id,
            "lost_per_reading_subscriber": {str(n): lost.count(n) for n in sorted(set(lost))},
            "lost_per_reading_subscriber_max": max(lost) if lost else None,
            "lost_total_reading": sum(x for x in lost if x > 0),
            "readers_without_events": sum(1 for x in lost if x < 0),
            "received_per_reader_min": min((s.received for s in readers), default=0),
            "dropped_for_non_readers": health["ws_dropped"],
        },
        "health_ms": polled.get("health_ms"),
        "health_ms_idle_reference": polled.get("reference_ms"),
        "health_errors": polled.get("errors"),
        "rss_mb_per_minute": rss,
        "rss_growth_mb": round(rss[-1] - rss[1], 1) if len(rss) > 2 else None,
        "viewers": {"messages": tally.viewer_messages, "errors": tally.viewer_errors},
        "server": {
            "cpu_cores_used": round(cpu_share, 2),
            "recognizer_ms": round(health["recognizer_ms"], 2),
            "scene": health.get("scene"),
            "loop_errors": health["loop_errors"],
            "stalls": health.get("stalls"),
            "status": health["status"],
            "ingest_busy": health.get("ingest_busy"),
            "producers_known": detail.get("producers"),
        },
        "errors": tally.errors[:5],
    }


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "--produce":
        print(json.dumps(asyncio.run(_produce_all(sys.argv[2], float(sys.argv[4])))))
    else:
        print(json.dumps(bench_soak(float(os.environ.get("POINTBOT_SOAK_MINUTES", "1")))))
