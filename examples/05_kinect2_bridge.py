"""Stream a Kinect v2's bodies to a pointbot server (Windows only: the Kinect v2 SDK is).

Set-up on the Windows machine with the sensor:

    pip install pykinect2 comtypes websockets      # plus this repository: pip install -e .
    python examples/05_kinect2_bridge.py --url ws://SERVER:8000/ws/frames

Then start the server elsewhere with ``pointbot serve --source ingest``. Each body frame becomes
one JSON frame message in pointbot's format (see docs/device.md), converted by
:mod:`app.device.kinect2_bridge`, which is tested on every platform. The bridge reconnects when
the server goes away and never queues up stale frames: a pointing recognizer wants the newest
pose, not a backlog.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

from app.device.kinect2_bridge import kinect2_frame_obj


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").strip().split("\n")[0])
    parser.add_argument("--url", default="ws://127.0.0.1:8000/ws/frames", help="WS ingest URL")
    parser.add_argument("--seconds", type=float, default=None, help="stop after this long")
    args = parser.parse_args()

    try:
        from pykinect2 import PyKinectRuntime, PyKinectV2  # type: ignore[import-not-found]
    except ImportError as error:
        print(f"pykinect2 is not available ({error}); it needs Windows and the Kinect v2 SDK",
              file=sys.stderr)  # fmt: skip
        return 2
    from websockets.exceptions import WebSocketException
    from websockets.sync.client import connect

    kinect = PyKinectRuntime.PyKinectRuntime(PyKinectV2.FrameSourceTypes_Body)
    start = time.monotonic()
    epoch = time.time()  # t in Unix seconds keeps increasing across bridge restarts
    sent = 0
    while args.seconds is None or time.monotonic() - start < args.seconds:
        try:
            with connect(args.url, open_timeout=5.0) as ws:
                print(f"connected to {args.url}", file=sys.stderr)
                while args.seconds is None or time.monotonic() - start < args.seconds:
                    if not kinect.has_new_body_frame():
                        time.sleep(0.005)
                        continue
                    body_frame = kinect.get_last_body_frame()
                    if body_frame is None:
                        continue
                    t = epoch + (time.monotonic() - start)
                    ws.send(json.dumps(kinect2_frame_obj(t, body_frame.bodies)))
                    sent += 1
        except (OSError, WebSocketException) as error:
            print(f"{args.url}: {error}; retrying in 1 s", file=sys.stderr)
            time.sleep(1.0)
    kinect.close()
    print(f"sent {sent} frames", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
