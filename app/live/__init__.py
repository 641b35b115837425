"""The live composition: what runs between a frame source and the views while the server runs.

- :mod:`.runtime`: :class:`~.runtime.Runtime`, the pipeline thread, snapshots, config changes;
- :mod:`.bus`: :class:`~.bus.EventBus`, the bounded event history and its subscribers;
- :mod:`.stats`: the loop's counters and the rejected-input counts;
- :mod:`.protocols`: what the runtime needs of a robot (``RobotLink``) and a frame sink;
- :mod:`.robot_link`: the simulated robot as a ``RobotLink``;
- :mod:`.recording`: recordings started and stopped from the API or the GUI (a frame sink);
- :mod:`.demo`: the demo source (a virtual operator guides the robot, or steer by hand);
- :mod:`.ingest`: how the API hands frames to a source that accepts them.

:mod:`app.server` composes these with the API and the 3D view.
"""
