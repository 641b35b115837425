"""A webcam or a video file as a skeleton source: OpenCV capture, MediaPipe Pose, Kinect joints.

``--source webcam`` opens camera 0, ``webcam:1`` camera 1, ``webcam:walk.mp4`` a video file.
A file stands in for a camera: live (``realtime``) it plays at its own frame rate, each frame
captured when it is due, and frames the machine is too slow for are skipped and counted as drops,
as a camera would drop them; not live, every frame is used, as fast as the pose model allows.
``loop`` replays a file endlessly with ``t`` increasing (``pointbot serve``).

Without depth, the skeleton's place comes from MediaPipe's hip-centred world landmarks and a
pinhole fit with an assumed horizontal field of view (``fov_deg``, 60° for a typical webcam):
see :mod:`app.device.camera.projection` for what that means for the floor hit.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

from app.device.camera.capture import CameraInfo, CameraSource, Captured
from app.device.camera.landmarks import VisibilityThresholds, pose_body
from app.device.camera.pose import CameraSetupError, PoseEstimator, PoseModel, require_mediapipe
from app.device.camera.projection import Intrinsics, estimate_translation
from app.pipeline.skeleton import Frame

#: Where the hips are put (camera axes, metres) until a pinhole fit succeeds.
DEFAULT_TRANSLATION = np.array([0.0, 0.0, 2.0])
OPENCV_HINT = "pip install 'pointbot[camera]' (OpenCV comes with MediaPipe)"


def require_opencv() -> ModuleType:
    try:
        import cv2  # type: ignore[import-not-found]
    except ImportError as error:
        raise CameraSetupError(f"OpenCV is not installed ({error}); {OPENCV_HINT}") from None
    return cv2


def parse_device(device: int | str | Path) -> int | Path:
    """``0``, ``"1"`` -> a camera index; anything else -> a video file's path."""
    if isinstance(device, int):
        return device
    text = str(device)
    return int(text) if text.isdigit() else Path(text)


class WebcamSource(CameraSource):
    """MediaPipe Pose on a camera (by index) or a video file, as a frame source."""

    def __init__(
        self,
        device: int | str | Path = 0,
        *,
        realtime: bool = True,
        loop: bool = False,
        model: PoseModel = "full",
        fov_deg: float = 60.0,
        width: int = 640,
        height: int = 480,
        fps: float = 30.0,
        tracked_visibility: float = 0.5,
        inferred_visibility: float = 0.1,
        queue_size: int = 2,
    ) -> None:
        self.device = parse_device(device)
        is_file = isinstance(self.device, Path)
        if is_file and not self.device.is_file():  # type: ignore[union-attr]
            raise FileNotFoundError(f"webcam: no such video file: {self.device}")
        require_mediapipe()  # fail now, with the install command, not later on the thread
        require_opencv()
        label = self.device.name if isinstance(self.device, Path) else str(self.device)
        super().__init__(f"webcam:{label}", realtime=realtime, queue_size=queue_size)
        self.loop = loop and is_file
        self.model: PoseModel = model
        self.fov_deg = fov_deg
        self.requested = (width, height, fps)
        self.thresholds = VisibilityThresholds(tracked_visibility, inferred_visibility)
        Intrinsics.from_fov(width, height, fov_deg)  # validates fov_deg now, not on the thread
        self._cv2: Any = None
        self._capture_handle: Any = None
        self._estimator: PoseEstimator | None = None
        self._intrinsics: Intrinsics | None = None
        self._translation = DEFAULT_TRANSLATION.copy()
        self._fps = fps
        self._index = 0  # frames taken from the current pass of a file
        self._offset = 0.0  # stream time added per pass of a looping file
        self._anchor: float | None = None  # perf_counter of a file's frame 0 (live playback)
        self._last_t = -math.inf
        self._t0: float | None = None
        self._passes = 0

    def _retries(self) -> bool:
        return not isinstance(self.device, Path)

    def _open_device(self) -> CameraInfo:
        cv2 = require_opencv()
        self._cv2 = cv2
        if self._estimator is None:
            self._estimator = PoseEstimator(self.model, video=True)
        if isinstance(self.device, Path):
            handle = cv2.VideoCapture(str(self.device))
            if not handle.isOpened():
                raise CameraSetupError(f"webcam: OpenCV cannot read the video file {self.device}")
        else:
            handle = cv2.VideoCapture(self.device)
            if not handle.isOpened():
                raise CameraSetupError(
                    f"webcam: no camera at index {self.device} (OpenCV could not open it; "
                    "is it plugged in and not used by another program?)"
                )
            width, height, fps = self.requested
            handle.set(cv2.CAP_PROP_FRAME_WIDTH, width)
            handle.set(cv2.CAP_PROP_FRAME_HEIGHT, height)
            handle.set(cv2.CAP_PROP_FPS, fps)
            handle.set(cv2.CAP_PROP_BUFFERSIZE, 1)  # the newest image, not a queue of old ones
        width = int(handle.get(cv2.CAP_PROP_FRAME_WIDTH))
        height = int(handle.get(cv2.CAP_PROP_FRAME_HEIGHT))
        reported = float(handle.get(cv2.CAP_PROP_FPS) or 0.0)
        self._fps = reported if math.isfinite(reported) and 1.0 <= reported <= 1000.0 else 30.0
        self._capture_handle = handle
        self._intrinsics = Intrinsics.from_fov(width, height, self.fov_deg)
        # The first image through the graph loads the model (a second or more): do it now, so
        # the first real frame's latency is the camera's, not the start-up's.
        self._estimator.estimate(np.zeros((height, width, 3), np.uint8))
        return CameraInfo(str(self.device), width, height, round(self._fps, 3))

    def _close_device(self) -> None:
        if self._capture_handle is not None:
            self._capture_handle.release()
            self._capture_handle = None
        if self._estimator is not None:
            self._estimator.close()
            self._estimator = None

    def _capture(self) -> Captured | None:
        if isinstance(self.device, Path):
            return self._capture_file()
        ok, bgr = self._capture_handle.read()
        captured_at = time.perf_counter()
        if not ok or bgr is None:
            self._capture_handle.release()
            self._connected = False  # reopened by the worker after retry_s
            raise CameraSetupError(f"webcam: camera {self.device} stopped delivering images")
        if self._t0 is None:
            self._t0 = captured_at
        t = max(captured_at - self._t0, self._last_t + 1e-6)
        self._last_t = t
        return Captured(t, captured_at, self._cv2.cvtColor(bgr, self._cv2.COLOR_BGR2RGB))

    def _capture_file(self) -> Captured | None:
        handle, interval = self._capture_handle, 1.0 / self._fps
        captured_at = time.perf_counter()
        if self.realtime:
            if self._anchor is None:
                self._anchor = captured_at
            skipped = 0
            while captured_at > self._anchor + (self._index + 1) * interval:
                if not handle.grab():  # late by more than a frame: skip it, as a camera would
                    break
                self._index += 1
                skipped += 1
            if skipped:
                self._count_dropped(skipped)
            due = self._anchor + self._index * interval
            if due > captured_at and self._stop.wait(due - captured_at):
                return None
            captured_at = max(due, captured_at)
        ok, bgr = handle.read()
        if not ok or bgr is None:
            if not self.loop or self._index == 0:
                return None
            handle.set(self._cv2.CAP_PROP_POS_FRAMES, 0)
            self._offset += self._index * interval
            if self._anchor is not None:
                self._anchor += self._index * interval
            self._index = 0
            self._passes += 1
            return self._capture_file()
        t = self._offset + self._index * interval
        self._index += 1
        return Captured(t, captured_at, self._cv2.cvtColor(bgr, self._cv2.COLOR_BGR2RGB))

    def _to_frame(self, captured: Captured) -> Frame:
        assert self._estimator is not None and self._intrinsics is not None
        landmarks = self._estimator.estimate(captured.rgb)
        if landmarks is None:
            return Frame(captured.t, ())
        translation = estimate_translation(
            landmarks.world,
            landmarks.pixels,
            np.where(landmarks.visibility >= self.thresholds.tracked, landmarks.visibility, 0.0),
            self._intrinsics,
        )
        if translation is not None:
            self._translation = translation
        body = pose_body(
            "1", landmarks.world + self._translation, landmarks.visibility, self.thresholds
        )
        return Frame(captured.t, (body,))

    def _detail(self) -> dict[str, Any]:
        detail: dict[str, Any] = {
            "model": f"mediapipe pose {self.model}",
            "fov_deg": self.fov_deg,
            "hip_position_m": [round(float(v), 3) for v in self._translation * (-1, -1, 1)],
        }
        if isinstance(self.device, Path):
            detail.update(path=str(self.device), loop=self.loop, passes=self._passes)
        return detail
