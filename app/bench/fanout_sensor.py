"""One synthetic sensor publisher for the fan-out benchmark (run as its own process).

``python -m app.bench.fanout_sensor PORT INDEX SECONDS`` publishes what sensor ``INDEX`` of
:func:`app.bench.fanout.site` sees, 30 frames per second, to ``zenoh://127.0.0.1:PORT`` under
``pointbot/bench/<sensor>/frames``, each stamped with its wall time at sending. Frames are
rendered before publishing starts so the sender's own cost does not pace the stream.
"""

from __future__ import annotations

import sys
import time

import orjson

from app.bench.fanout import FPS, SITE, cycle_frames, site
from app.config import SensorConfig
from app.device.frame_format import frame_to_obj
from app.interop import keys
from app.interop.endpoints import SESSIONS, ZenohEndpoint


def main(port: int, index: int, seconds: float) -> None:
    sensors, _people = site()
    sensor: SensorConfig = sensors[index]
    frames = [frame_to_obj(f) for f in cycle_frames(index)]
    cycle_s = len(frames) / FPS
    session = SESSIONS.acquire(ZenohEndpoint("127.0.0.1", port, "", "connect"))
    publisher = session.declare_publisher(keys.frames_key(SITE, sensor.id))
    print("ready", flush=True)
    start = time.monotonic()
    n = 0
    try:
        while True:
            due = start + n / FPS
            now = time.monotonic()
            if now - start >= seconds:
                break
            if due > now:
                time.sleep(due - now)
            obj = frames[n % len(frames)]
            obj = {"t": obj["t"] + (n // len(frames)) * cycle_s, "bodies": obj["bodies"]}
            publisher.put(orjson.dumps(keys.frame_envelope(sensor, n + 1, obj)))
            n += 1
    finally:
        publisher.undeclare()
        SESSIONS.release(session)


if __name__ == "__main__":
    main(int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3]))
