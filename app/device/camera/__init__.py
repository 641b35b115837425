"""Colour cameras as skeleton sources: MediaPipe Pose mapped onto pointbot's Kinect v2 joints.

- :mod:`.landmarks`: MediaPipe's 33 landmarks -> the 25 Kinect v2 joints, visibility -> tracking;
- :mod:`.projection`: pinhole back-projection with depth, and placing a hip-centred pose;
- :mod:`.pose`: the MediaPipe Pose wrapper (bundled model only, never a download);
- :mod:`.capture`: the worker thread, frame dropping and latency figures every camera shares;
- :mod:`.webcam`: ``--source webcam[:INDEX|:FILE]`` (extra ``camera``);
- :mod:`.realsense`: ``--source realsense`` (extra ``realsense``).

Nothing here imports MediaPipe, OpenCV or pyrealsense2 until a source opens its device.
"""
