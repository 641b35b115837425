"""The part every camera source shares: a worker thread from image capture to skeleton frame.

Pose estimation takes tens of milliseconds, so it runs on its own thread, beside the pipeline
thread that calls :meth:`CameraSource.read`: the recognizer of frame n overlaps the pose of frame
n+1. Live (``realtime``), a camera keeps only the newest frames (``queue_size``) and counts the
ones it drops, so a slow machine shows stale frames as drops, never as growing latency. Not live
(``pointbot record --fast``, benchmarks, tests) every image becomes a frame, in order.

Every frame's capture instant is kept until the pipeline has processed it:
:meth:`CameraSource.frame_processed` (a runtime frame hook the server installs) turns it into the
capture → event latency that the GUI and ``/api/health`` report, next to capture → frame (image
grab, pose and mapping).

Subclasses open the device (:meth:`_open_device`), capture one image (:meth:`_capture`) and turn
it into a :class:`Frame` (:meth:`_to_frame`). A device that cannot be opened is reported in
``status()`` (``connected`` false, ``last_error`` saying why and what to install) and retried
every ``retry_s``; ``start()`` never raises, like the Azure Kinect source.
"""

from __future__ import annotations

import threading
import time
from collections import OrderedDict, deque
from dataclasses import dataclass
from typing import Any

import numpy as np

from app.device.source import EndOfStream, SourceCounters, SourceStatus
from app.pipeline.skeleton import Frame


@dataclass(frozen=True, slots=True)
class CameraInfo:
    """What the GUI shows about an open camera."""

    device: str
    width: int
    height: int
    fps: float


@dataclass(frozen=True, slots=True)
class Captured:
    """One image: its stream time, its capture instant (``time.perf_counter``), the pixels."""

    t: float
    captured_at: float
    rgb: np.ndarray
    depth_m: np.ndarray | None = None


class LatencyMeter:
    """Median, 95th percentile and last value of recent latencies in milliseconds."""

    def __init__(self, window: int = 120) -> None:
        self._values: deque[float] = deque(maxlen=window)

    def add(self, ms: float) -> None:
        self._values.append(ms)

    def values(self) -> np.ndarray:
        return np.fromiter(self._values, float)

    def summary(self) -> dict[str, float | None]:
        if not self._values:
            return {"p50": None, "p95": None, "last": None}
        values = np.fromiter(self._values, float)
        return {
            "p50": round(float(np.percentile(values, 50)), 2),
            "p95": round(float(np.percentile(values, 95)), 2),
            "last": round(float(values[-1]), 2),
        }


_END = object()


class CameraSource:
    """Base of the webcam and RealSense sources; see the module docstring."""

    def __init__(
        self, name: str, *, realtime: bool = True, queue_size: int = 2, retry_s: float = 2.0
    ) -> None:
        if queue_size < 1:
            raise ValueError(f"queue_size must be at least 1, got {queue_size}")
        self.name = name
        self.realtime = realtime
        self.queue_size = queue_size
        self.retry_s = retry_s
        self._lock = threading.Lock()
        self._ready = threading.Condition(self._lock)
        self._queue: deque[Any] = deque()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._running = False
        self._connected = False
        self._finished = False
        self._ended = False
        self._info: CameraInfo | None = None
        self._counts = SourceCounters()
        self._without_person = 0
        self._pending_capture: OrderedDict[float, float] = OrderedDict()
        self.capture_to_frame = LatencyMeter()
        self.capture_to_event = LatencyMeter()

    # -- subclass hooks -------------------------------------------------------------------------
    def _open_device(self) -> CameraInfo:
        raise NotImplementedError

    def _capture(self) -> Captured | None:
        """The next image, or None at the end of a finite stream (a video file)."""
        raise NotImplementedError

    def _to_frame(self, captured: Captured) -> Frame:
        raise NotImplementedError

    def _close_device(self) -> None:
        """Releases what _open_device acquired (worker thread)."""

    def _retries(self) -> bool:
        """Whether a device that failed to open is tried again (live cameras: yes)."""
        return True

    def _detail(self) -> dict[str, Any]:
        return {}

    # -- the FrameSource interface ---------------------------------------------------------------
    def start(self) -> None:
        with self._lock:
            if self._running:
                return
            self._running = True
            self._stop.clear()
            self._thread = threading.Thread(target=self._run, name=f"{self.name}-capture")
            self._thread.daemon = True
            self._thread.start()

    def stop(self) -> None:
        with self._lock:
            self._stop.set()
            self._running = False
            self._ready.notify_all()
            thread, self._thread = self._thread, None
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout=5.0)

    def read(self, timeout: float | None = None) -> Frame | None:
        if not self._running and not self._stop.is_set():
            self.start()
        deadline = None if timeout is None else time.monotonic() + timeout
        with self._ready:
            while not self._queue:
                if self._stop.is_set():
                    return None
                if self._ended:
                    raise EndOfStream(self.name)
                remaining = None if deadline is None else deadline - time.monotonic()
                if remaining is not None and remaining <= 0:
                    return None
                self._ready.wait(remaining)
            item = self._queue.popleft()
            self._ready.notify_all()
            if item is _END:
                self._ended = True
                raise EndOfStream(self.name)
            self._counts.delivered(item.t)
            return item

    def frame_processed(self, frame: Frame | None) -> None:
        """Called once the pipeline has handled ``frame``: records capture → event latency."""
        if frame is None:
            return
        with self._lock:
            captured_at = self._pending_capture.pop(frame.t, None)
        if captured_at is not None:
            self.capture_to_event.add((time.perf_counter() - captured_at) * 1000.0)

    def status(self) -> SourceStatus:
        info = self._info
        camera: dict[str, Any] = {
            "device": info.device if info else None,
            "resolution": [info.width, info.height] if info else None,
            "fps": info.fps if info else None,
            "capture_to_frame_ms": self.capture_to_frame.summary(),
            "capture_to_event_ms": self.capture_to_event.summary(),
            "frames_without_person": self._without_person,
        }
        return self._counts.status(
            self.name,
            connected=self._connected,
            running=self._running,
            finished=self._finished,
            detail={"camera": camera, **self._detail()},
        )

    # -- the worker thread ------------------------------------------------------------------------
    def _run(self) -> None:
        try:
            while not self._stop.is_set():
                if not self._connected and not self._open():
                    if not self._retries():
                        self._end()
                        return
                    self._stop.wait(self.retry_s)
                    continue
                try:
                    captured = self._capture()
                except Exception as error:
                    self._fail(f"capture failed: {type(error).__name__}: {error}")
                    self._stop.wait(0.05)
                    continue
                if captured is None:
                    if not self._stop.is_set():
                        self._end()
                    return
                try:
                    frame = self._to_frame(captured)
                except Exception as error:
                    self._fail(f"pose estimation failed: {type(error).__name__}: {error}")
                    continue
                if not frame.bodies:
                    self._without_person += 1
                self.capture_to_frame.add((time.perf_counter() - captured.captured_at) * 1000.0)
                self._deliver(frame, captured.captured_at)
        finally:
            self._connected = False
            try:
                self._close_device()
            except Exception as error:  # a failing driver must not fail shutdown
                self._counts.last_error = f"while closing: {error}"

    def _open(self) -> bool:
        try:
            self._info = self._open_device()
        except Exception as error:
            self._fail(str(error))
            return False
        self._connected = True
        return True

    def _fail(self, message: str) -> None:
        with self._lock:
            self._counts.error(message)

    def _end(self) -> None:
        with self._ready:
            self._finished = True
            self._queue.append(_END)
            self._ready.notify_all()

    def _deliver(self, frame: Frame, captured_at: float) -> None:
        with self._ready:
            if not self.realtime:
                while len(self._queue) >= self.queue_size and not self._stop.is_set():
                    self._ready.wait(0.1)
            elif len(self._queue) >= self.queue_size:
                stale = self._queue.popleft()
                self._pending_capture.pop(stale.t, None)
                self._counts.dropped += 1
            self._pending_capture[frame.t] = captured_at
            while len(self._pending_capture) > 64:
                self._pending_capture.popitem(last=False)
            self._queue.append(frame)
            self._ready.notify_all()

    def _count_dropped(self, count: int) -> None:
        with self._lock:
            self._counts.dropped += count
