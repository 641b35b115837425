"""pointbot: steer a robot by pointing at it.

Skeleton frames come from a source (:mod:`app.device`), go through the recognizer
(:mod:`app.pipeline`), and the resulting gesture events drive a simulated robot
(:mod:`app.robot_sim`). :mod:`app.server` wires them together for the live app.
"""

__version__ = "0.1.0"
