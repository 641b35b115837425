"""Sources of skeleton frames: everything upstream of the recognizer.

The public names are re-exported here::

    from app.device import open_source_spec, iter_frames
    for frame in iter_frames(open_source_spec("replay:walk.jsonl", realtime=False)):
        ...

- :mod:`.source`: the :class:`FrameSource` interface, :class:`SourceStatus`, :func:`iter_frames`;
- :mod:`.registry`: the one source registry and ``--source`` grammar (:func:`open_source`,
  :func:`open_source_spec`);
- :mod:`.interactive`: :class:`InteractiveSource`, a synthetic scene the GUI steers;
- :mod:`.synthetic`: parametric humans, motions, the sensor model, scenarios, the live source
  and the virtual operator the simulator and evaluation use;
- :mod:`.frame_format`, :mod:`.joint_sets`: pointbot's frame format (JSON Lines) and the joint
  sets of other sensors;
- :mod:`.replay`, :mod:`.recordings`, :mod:`.ntu`, :mod:`.recorder`: JSONL and NTU RGB+D files,
  read and written durably;
- :mod:`.ingest`: the bounded queue behind the server's frame endpoints;
- :mod:`.azure_kinect`, :mod:`.kinect2_bridge`: real sensors;
- :mod:`.jitter`: measuring a recording's jitter (NTU vs the sensor model).

See docs/device.md.
"""

from app.device.frame_format import FrameFormatError, encode_frame, read_frames
from app.device.interactive import InteractiveSource
from app.device.recorder import FrameRecorder
from app.device.recordings import read_recording
from app.device.registry import (
    SOURCE_NAMES,
    SOURCES,
    SourceEntry,
    open_source,
    open_source_spec,
    parse_source_spec,
)
from app.device.source import EndOfStream, FrameSource, PulledSource, SourceStatus, iter_frames

__all__ = [
    "SOURCES",
    "SOURCE_NAMES",
    "EndOfStream",
    "FrameFormatError",
    "FrameRecorder",
    "FrameSource",
    "InteractiveSource",
    "PulledSource",
    "SourceEntry",
    "SourceStatus",
    "encode_frame",
    "iter_frames",
    "open_source",
    "open_source_spec",
    "parse_source_spec",
    "read_frames",
    "read_recording",
]
