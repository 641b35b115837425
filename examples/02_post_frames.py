"""Feed skeleton frames to a server over HTTP, as a sensor bridge would, and read its events.

    pointbot serve --source ingest &
    python examples/02_post_frames.py --url http://127.0.0.1:8000

Without ``--url`` it starts its own ingest server on a free loopback port. The frames are a
synthetic person pointing east, in pointbot's frame format (``docs/device.md``), posted in
batches of a tenth of a second as they would come from a sensor.
"""

from __future__ import annotations

import argparse
import contextlib
import time
from collections.abc import Iterator

import httpx

from app.config import PointbotConfig
from app.device.frame_format import frame_to_obj
from app.device.synthetic import SensorNoise, VirtualOperator


@contextlib.contextmanager
def api_url(url: str | None) -> Iterator[str]:
    """``url``, or the URL of an ingest server started here (stopped on exit)."""
    if url is not None:
        yield url.rstrip("/")
        return
    from app.server import start_server

    with start_server(PointbotConfig(), "ingest", viser_port=None) as server:
        yield server.api_url


def main() -> None:
    parser = argparse.ArgumentParser(description="Post frames to a pointbot ingest server.")
    parser.add_argument("--url", help="http://HOST:PORT of `pointbot serve --source ingest`")
    parser.add_argument("--heading", type=float, default=90.0, help="where the person points")
    args = parser.parse_args()

    operator = VirtualOperator(noise=SensorNoise(), seed=7)
    idle = operator.idle(0.5, t0=0.0)
    gesture = operator.point(args.heading, t0=operator.next_t(0.0, 0.5), speed_hand_height_m=0.0)
    frames = idle + gesture.frames
    with api_url(args.url) as url, httpx.Client(base_url=url, trust_env=False) as client:
        last_id = client.get("/api/events", params={"limit": 1}).json()["last_id"]
        for start in range(0, len(frames), 3):
            batch = [frame_to_obj(f) for f in frames[start : start + 3]]
            reply = client.post("/api/frames", json=batch)
            reply.raise_for_status()
            time.sleep(0.1)
        time.sleep(0.3)  # the pipeline thread takes the last frames off the queue
        events = client.get("/api/events", params={"since": last_id}).json()["events"]
        health = client.get("/api/health").json()
    print(f"posted {len(frames)} frames; the server processed {health['frames']}")
    for event in events:
        if event["type"] == "pointing_started":
            print(f"pointing_started: heading {event['heading_deg']:.1f}° "
                  f"({event['compass']}), speed {event['speed']:.2f} px/s, "
                  f"after {event['detection_s']:.2f} s")  # fmt: skip


if __name__ == "__main__":
    main()
