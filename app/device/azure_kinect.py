"""Azure Kinect body tracking as a frame source, through the optional ``pykinect_azure`` package.

Install with ``pip install 'pointbot[azure]'`` plus Microsoft's Sensor and Body Tracking SDKs.
``pykinect_azure`` calls ``sys.exit`` when it cannot find the SDK's shared libraries, which would
take the whole server down; :meth:`AzureKinectSource.start` therefore catches ``SystemExit`` as
well as every exception, and a missing SDK or sensor becomes a clear ``last_error`` in the
source's status while the server keeps running.

The conversion (:func:`azure_body`) is separate and pure: the SDK's 32 joints in millimetres in
its depth camera's axes (X right, Y down, Z forward) become pointbot's 25 Kinect v2 joints in
metres (X left, Y up, Z forward), through :mod:`.joint_sets`; confidence levels (none, low,
medium, high) become tracking states (not tracked, inferred, tracked).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from types import ModuleType
from typing import Any

import numpy as np

from app.device.joint_sets import (
    AZURE_KINECT_JOINTS,
    azure_confidence_to_tracking,
    target_index,
    to_kinect_v2_space,
)
from app.device.source import Clock, SourceCounters, SourceStatus
from app.pipeline.skeleton import NUM_JOINTS, Body, Frame

AZURE_JOINT_COUNT = len(AZURE_KINECT_JOINTS)
_INDEX = target_index("azure_kinect")
#: For each Kinect v2 joint, the Azure Kinect joint index it comes from.
V2_FROM_AZURE: tuple[int, ...] = tuple(
    next(i for i, name in enumerate(AZURE_KINECT_JOINTS) if _INDEX[name] == v2)
    for v2 in range(NUM_JOINTS)
)


def azure_body(body_id: int | str, positions_mm: np.ndarray, confidence: np.ndarray) -> Body:
    """A Kinect v2 :class:`Body` from one Azure Kinect skeleton.

    ``positions_mm`` is ``(32, 3)`` in k4abt joint order, millimetres, depth-camera axes;
    ``confidence`` is ``(32,)`` k4abt confidence levels (0 none .. 3 high).
    """
    positions_mm = np.asarray(positions_mm, dtype=np.float64)
    confidence = np.asarray(confidence, dtype=np.int64)
    if positions_mm.shape != (AZURE_JOINT_COUNT, 3) or confidence.shape != (AZURE_JOINT_COUNT,):
        raise ValueError(
            f"an Azure Kinect skeleton has {AZURE_JOINT_COUNT} joints; got positions "
            f"{positions_mm.shape} and confidence {confidence.shape}"
        )
    picked = positions_mm[list(V2_FROM_AZURE)]
    joints = to_kinect_v2_space(picked, "azure_kinect", "mm")
    tracking = np.array(
        [azure_confidence_to_tracking(int(c)) for c in confidence[list(V2_FROM_AZURE)]], np.int8
    )
    joints[tracking == 0] = np.nan
    return Body.from_arrays(str(body_id), joints, tracking)


def _load_pykinect_azure() -> ModuleType:
    import pykinect_azure  # type: ignore[import-not-found]

    return pykinect_azure


class AzureKinectSource:
    """Frames from an Azure Kinect's body tracker; errors are reported, never raised by start()."""

    def __init__(
        self,
        device_index: int = 0,
        loader: Callable[[], ModuleType] = _load_pykinect_azure,
        clock: Clock | None = None,
    ) -> None:
        self.name = "azure-kinect"
        self.device_index = device_index
        self._loader = loader
        self._clock = clock or time.monotonic
        self._lock = threading.Lock()
        self._stopped = threading.Event()
        self._module: Any = None
        self._device: Any = None
        self._tracker: Any = None
        self._running = False
        self._connected = False
        self._counts = SourceCounters()
        self._t0_usec: int | None = None
        self._last_t = -np.inf

    def start(self) -> None:
        """Opens the SDK and the device; on failure, records why and returns normally."""
        with self._lock:
            if self._running:
                return
            self._running = True
            self._stopped.clear()
            try:
                module = self._loader()
                module.initialize_libraries(track_body=True)
                config = module.default_configuration
                config.color_resolution = module.K4A_COLOR_RESOLUTION_OFF
                config.depth_mode = module.K4A_DEPTH_MODE_NFOV_UNBINNED
                self._device = module.start_device(device_index=self.device_index, config=config)
                self._tracker = module.start_body_tracker()
                self._module = module
                self._connected = True
            except SystemExit as exit_:
                self._fail(f"Azure Kinect SDK not found (pykinect_azure exited: {exit_})")
            except ImportError as error:
                self._fail(
                    f"pykinect_azure is not installed ({error}); pip install 'pointbot[azure]'"
                )
            except Exception as error:
                self._fail(f"Azure Kinect could not be started: {type(error).__name__}: {error}")

    def _fail(self, message: str) -> None:
        self._counts.error(message)
        self._connected = False

    def stop(self) -> None:
        with self._lock:
            self._stopped.set()
            self._running = False
            self._connected = False
            for handle, method in ((self._tracker, "destroy"), (self._device, "close")):
                try:
                    if handle is not None and hasattr(handle, method):
                        getattr(handle, method)()
                except Exception as error:  # a failing SDK must not fail shutdown
                    self._counts.last_error = f"while stopping: {error}"
            self._tracker = self._device = None

    def read(self, timeout: float | None = None) -> Frame | None:
        """The next body frame, or None (also when the sensor is unavailable: see status)."""
        if self._stopped.is_set():
            return None
        if not self._running:
            self.start()
        if not self._connected:
            self._stopped.wait(0.5 if timeout is None else timeout)
            return None
        timeout_ms = -1 if timeout is None else max(int(timeout * 1000), 0)
        try:
            self._device.update()
            body_frame = self._tracker.update(timeout_in_ms=timeout_ms)
            frame = self._convert(body_frame)
        except Exception as error:
            self._counts.error(f"Azure Kinect read failed: {type(error).__name__}: {error}")
            return None
        self._counts.delivered(frame.t)
        return frame

    def _convert(self, body_frame: Any) -> Frame:
        t = self._timestamp(body_frame)
        bodies = []
        for index in range(int(body_frame.get_num_bodies())):
            skeleton = body_frame.get_body_skeleton(index)
            positions = np.array(
                [[j.position.xyz.x, j.position.xyz.y, j.position.xyz.z] for j in skeleton.joints]
            )
            confidence = np.array([int(j.confidence_level) for j in skeleton.joints])
            bodies.append(azure_body(body_frame.get_body_id(index), positions, confidence))
        t = max(t, self._last_t + 1e-6)
        self._last_t = t
        return Frame(t, tuple(bodies))

    def _timestamp(self, body_frame: Any) -> float:
        """Device time (s since the first frame) when the SDK provides it, else our clock."""
        try:
            usec = int(self._module.k4abt._k4abt.k4abt_frame_get_device_timestamp_usec(
                body_frame.handle()
            ))  # fmt: skip
        except Exception:
            return self._clock()
        if self._t0_usec is None:
            self._t0_usec = usec
        return (usec - self._t0_usec) / 1e6

    def status(self) -> SourceStatus:
        return self._counts.status(
            self.name,
            connected=self._connected,
            running=self._running,
            finished=False,
            detail={"device_index": self.device_index},
        )
