"""The real photo the camera tests run MediaPipe on, and short videos made from it.

``tests/data/camera/cameraman.png`` is scikit-image's ``camera`` image (a man with a camera on a
tripod, CC0 by Lav Varshney): a real person whose head, arms and hips MediaPipe sees clearly and
whose feet it does not, so tracked, inferred and untracked joints all occur.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

CAMERAMAN = Path(__file__).resolve().parent / "data" / "camera" / "cameraman.png"
SKIP_REASON = "the camera extra is not installed: pip install 'pointbot[camera]'"


def require_camera_extra() -> None:
    """Skips the calling test module where MediaPipe or OpenCV is missing."""
    pytest.importorskip("mediapipe", reason=SKIP_REASON)
    pytest.importorskip("cv2", reason=SKIP_REASON)


def cameraman_rgb() -> np.ndarray:
    import cv2

    bgr = cv2.imread(str(CAMERAMAN))
    assert bgr is not None, CAMERAMAN
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)


def shifted(image: np.ndarray, dx: int) -> np.ndarray:
    """The image moved ``dx`` pixels sideways, edges repeated (a person swaying)."""
    import cv2

    height, width = image.shape[:2]
    matrix = np.array([[1.0, 0.0, dx], [0.0, 1.0, 0.0]], dtype=np.float32)
    return cv2.warpAffine(image, matrix, (width, height), borderMode=cv2.BORDER_REPLICATE)


def cameraman_video(path: Path, frames: int = 12, fps: float = 30.0) -> Path:
    """A short MJPEG video of the photo swaying ±3 px, as a webcam would see a person."""
    import cv2

    rgb = cameraman_rgb()
    height, width = rgb.shape[:2]
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter.fourcc(*"MJPG"), fps, (width, height))
    assert writer.isOpened()
    for i in range(frames):
        writer.write(cv2.cvtColor(shifted(rgb, (i % 7) - 3), cv2.COLOR_RGB2BGR))
    writer.release()
    return path
