"""pointbot on a zenoh network: publishing, subscribing, and the hub that fuses several sensors.

- :mod:`app.interop.endpoints`: ``zenoh://HOST:PORT[/KEY][?listen|?connect]`` and the sessions;
- :mod:`app.interop.keys`: the key expressions and message envelopes (docs/interop.md);
- :mod:`app.interop.publisher`: frames, events, operator and robot state of a running pointbot;
- :mod:`app.interop.source`: ``--source zenoh://...``: one sensor or a fused hub view;
- :mod:`app.interop.fusion`: the same person seen by several sensors becomes one body;
- :mod:`app.interop.ros`: ROS 2 messages (PoseStamped, Marker) for pointing events, CDR-encoded;
- :mod:`app.interop.robot_node`: a robot as a separate process driven by the drive commands.

zenoh is an optional extra (``pip install 'pointbot[zenoh]'``); nothing here is imported unless
a zenoh endpoint is used.
"""
