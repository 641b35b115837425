"""Sources of skeleton frames: everything upstream of the recognizer.

- :mod:`.source`: the :class:`~.source.FrameSource` interface, :class:`~.source.SourceStatus`,
  :func:`~.source.open_source` (by name) and :func:`~.source.open_source_spec` (``--source``);
- :mod:`.synthetic`: parametric humans, motions, the sensor model, scenarios, the live source
  and the :class:`~.synthetic.VirtualOperator` the simulator and evaluation use;
- :mod:`.replay`, :mod:`.recordings`, :mod:`.ntu`, :mod:`.recorder`: JSONL and NTU RGB+D files,
  read and written durably;
- :mod:`.ingest`: the bounded queue behind the server's frame endpoints;
- :mod:`.azure_kinect`, :mod:`.kinect2_bridge`: real sensors;
- :mod:`.camera`: a webcam or a RealSense through MediaPipe Pose (extras ``camera``,
  ``realsense``);
- :mod:`.jitter`: measuring a recording's jitter (NTU vs the sensor model).

See docs/device.md.
"""
