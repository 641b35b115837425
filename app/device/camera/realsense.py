"""An Intel RealSense depth camera as a skeleton source: MediaPipe on colour, depth for metres.

Install with ``pip install 'pointbot[realsense]'`` (``pyrealsense2`` plus the ``camera`` extra).
The colour and depth streams are aligned to the colour camera (``rs.align``), so a landmark's
pixel indexes the depth image directly; :func:`realsense_body` back-projects every landmark with
the colour camera's intrinsics into camera space in metres, then into pointbot's Kinect v2 axes.

Depth is measured on the skin and the clothes and has holes; MediaPipe's world landmarks have
the body's shape but no place. The two are combined: the body's place is the median offset
between measured and world landmarks over the landmarks seen well, and a landmark without valid
depth, or whose depth lies more than ``max_gap_m`` from where the body's shape puts it (a wrist
in front of the wall whose depth pixel hit the wall), takes the shape's position instead and is
marked inferred.

Like the Azure Kinect source, a missing ``pyrealsense2`` or camera never raises from
``start()``: ``status()`` says what is missing (``connected`` false, ``last_error``) and the
source tries again every ``retry_s``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from types import ModuleType
from typing import Any

import numpy as np

from app.device.camera.capture import CameraInfo, CameraSource, Captured
from app.device.camera.landmarks import VisibilityThresholds, pose_body
from app.device.camera.pose import (
    CameraSetupError,
    PoseEstimator,
    PoseLandmarks,
    PoseModel,
    require_mediapipe,
)
from app.device.camera.projection import Intrinsics, deproject, sample_depth
from app.pipeline.skeleton import INFERRED, TRACKED, Body, Frame

INSTALL_HINT = "pip install 'pointbot[realsense]'"


def _load_pyrealsense2() -> ModuleType:
    import pyrealsense2  # type: ignore[import-not-found]

    return pyrealsense2


def realsense_body(
    landmarks: PoseLandmarks,
    depth_m: np.ndarray,
    intrinsics: Intrinsics,
    thresholds: VisibilityThresholds | None = None,
    max_gap_m: float = 0.25,
    body_id: str = "1",
) -> Body:
    """A Kinect v2 body from landmarks on a colour image and the depth image aligned to it."""
    thresholds = thresholds or VisibilityThresholds()
    depth = sample_depth(depth_m, landmarks.pixels)
    measured = deproject(landmarks.pixels, depth, intrinsics)
    has_depth = np.isfinite(measured).all(axis=1)
    seen_well = has_depth & (landmarks.visibility >= thresholds.tracked)
    if int(seen_well.sum()) >= 3:
        offset = np.median(measured[seen_well] - landmarks.world[seen_well], axis=0)
        shaped = landmarks.world + offset
        agrees = has_depth & (np.linalg.norm(measured - shaped, axis=1) <= max_gap_m)
        points = np.where(agrees[:, None], measured, shaped)
        states = np.where(agrees, TRACKED, INFERRED).astype(np.int8)
    else:  # too little depth to place the shape: keep what was measured, nothing else
        points = measured
        states = np.where(has_depth, TRACKED, 0).astype(np.int8)
    return pose_body(body_id, points, landmarks.visibility, thresholds, forced_states=states)


def realsense_frame(
    t: float,
    rgb: np.ndarray,
    depth_m: np.ndarray,
    intrinsics: Intrinsics,
    estimator: PoseEstimator,
    thresholds: VisibilityThresholds | None = None,
    max_gap_m: float = 0.25,
) -> Frame:
    """One colour + aligned depth pair -> a frame with the person in it (or none)."""
    if depth_m.shape != rgb.shape[:2]:
        raise ValueError(
            f"depth {depth_m.shape} is not aligned to colour {rgb.shape[:2]}: align depth to "
            "the colour stream first"
        )
    landmarks = estimator.estimate(rgb)
    if landmarks is None:
        return Frame(t, ())
    return Frame(t, (realsense_body(landmarks, depth_m, intrinsics, thresholds, max_gap_m),))


class RealSenseSource(CameraSource):
    """Colour + aligned depth from a RealSense camera through MediaPipe Pose."""

    def __init__(
        self,
        serial: str | None = None,
        *,
        width: int = 640,
        height: int = 480,
        fps: int = 30,
        model: PoseModel = "full",
        realtime: bool = True,
        max_gap_m: float = 0.25,
        tracked_visibility: float = 0.5,
        inferred_visibility: float = 0.1,
        loader: Callable[[], ModuleType] = _load_pyrealsense2,
        retry_s: float = 2.0,
    ) -> None:
        require_mediapipe()  # the camera may come later; the pose model must be here now
        super().__init__("realsense", realtime=realtime, retry_s=retry_s)
        self.serial = serial
        self.requested = (width, height, fps)
        self.model: PoseModel = model
        self.max_gap_m = max_gap_m
        self.thresholds = VisibilityThresholds(tracked_visibility, inferred_visibility)
        self._loader = loader
        self._rs: Any = None
        self._pipeline: Any = None
        self._align: Any = None
        self._depth_scale = 0.001
        self._intrinsics: Intrinsics | None = None
        self._estimator: PoseEstimator | None = None
        self._t0_ms: float | None = None
        self._last_t = -math.inf

    def _open_device(self) -> CameraInfo:
        try:
            rs = self._loader()
        except ImportError as error:
            raise CameraSetupError(
                f"pyrealsense2 is not installed ({error}); {INSTALL_HINT}"
            ) from None
        devices = rs.context().query_devices()
        if len(devices) == 0:
            raise CameraSetupError(
                "no RealSense camera connected (pyrealsense2 found no device; check the USB 3 "
                "cable and that no other program holds the camera)"
            )
        if self._estimator is None:
            self._estimator = PoseEstimator(self.model, video=True)
        width, height, fps = self.requested
        config = rs.config()
        if self.serial:
            config.enable_device(self.serial)
        config.enable_stream(rs.stream.color, width, height, rs.format.rgb8, fps)
        config.enable_stream(rs.stream.depth, width, height, rs.format.z16, fps)
        pipeline = rs.pipeline()
        try:
            profile = pipeline.start(config)
        except RuntimeError as error:
            raise CameraSetupError(f"RealSense camera could not be started: {error}") from None
        self._depth_scale = float(profile.get_device().first_depth_sensor().get_depth_scale())
        color = profile.get_stream(rs.stream.color).as_video_stream_profile().get_intrinsics()
        self._intrinsics = Intrinsics(
            color.width, color.height, color.fx, color.fy, color.ppx, color.ppy
        )
        self._rs, self._pipeline = rs, pipeline
        self._align = rs.align(rs.stream.color)
        self._estimator.estimate(np.zeros((color.height, color.width, 3), np.uint8))  # warm up
        name = profile.get_device().get_info(rs.camera_info.name)
        return CameraInfo(str(name), int(color.width), int(color.height), float(fps))

    def _close_device(self) -> None:
        if self._pipeline is not None:
            self._pipeline.stop()
            self._pipeline = None
        if self._estimator is not None:
            self._estimator.close()
            self._estimator = None

    def _capture(self) -> Captured | None:
        frames = self._pipeline.wait_for_frames(2000)
        captured_at = time.perf_counter()
        aligned = self._align.process(frames)
        color, depth = aligned.get_color_frame(), aligned.get_depth_frame()
        if not color or not depth:
            raise CameraSetupError("RealSense delivered a frame set without colour or depth")
        stamp_ms = float(frames.get_timestamp())
        if self._t0_ms is None:
            self._t0_ms = stamp_ms
        t = max((stamp_ms - self._t0_ms) / 1000.0, self._last_t + 1e-6)
        self._last_t = t
        rgb = np.asanyarray(color.get_data())
        depth_m = np.asanyarray(depth.get_data()).astype(np.float64) * self._depth_scale
        return Captured(t, captured_at, rgb, depth_m)

    def _to_frame(self, captured: Captured) -> Frame:
        assert self._estimator is not None and self._intrinsics is not None
        assert captured.depth_m is not None
        return realsense_frame(
            captured.t,
            captured.rgb,
            captured.depth_m,
            self._intrinsics,
            self._estimator,
            self.thresholds,
            self.max_gap_m,
        )

    def _detail(self) -> dict[str, Any]:
        return {"model": f"mediapipe pose {self.model}", "serial": self.serial}
