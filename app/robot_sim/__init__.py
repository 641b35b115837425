"""The robot simulator: the paper's hallway navigation experiment, and feedback control.

Pure code on a simulated clock; the only I/O is :func:`~app.robot_sim.map.load_map`.

- :mod:`.map`: hallway maps as JSON (centre line + width; walls derived), ``maps/hallway.json``;
- :mod:`.geometry`: headings, swept-disk collision (no tunnelling), range rays;
- :mod:`.kinematics`: the disk robot: turn at a bounded rate, then drive until a wall;
- :mod:`.sensing`: the range sensor, the feedback controller's only view of the world;
- :mod:`.controllers`: ``open-loop`` (the paper) and ``feedback`` (corridor following);
- :mod:`.simulation`: :class:`~.simulation.Simulation`, the object the server steps;
- :mod:`.state`: :class:`~.state.RobotState`, the robot as the API and the GUI show it;
- :mod:`.operator`: the virtual operator, gestures performed by a synthetic human;
- :mod:`.experiment`: seeded trials through the real recognizer (``pointbot sim``).

The server's API, in short::

    sim = Simulation(load_map("hallway"), config)   # PointbotConfig or RobotConfig
    notices = sim.step(dt, recognizer_events)       # WallHit / GoalReached / Waiting events
    sim.state()                                     # RobotState: robot, command, trail, metrics
    sim.command(heading_deg, speed); sim.stop(); sim.reset(); sim.set_config(config)
    sim.map.to_json()                               # walls, path, start, goal for drawing
"""

from app.robot_sim.controllers import (
    Command,
    Controller,
    ControllerName,
    FeedbackController,
    OpenLoopController,
    make_controller,
)
from app.robot_sim.experiment import TrialResult, run_experiment, run_trial
from app.robot_sim.kinematics import Pose
from app.robot_sim.map import DEFAULT_MAP, HallwayMap, load_map, parse_map
from app.robot_sim.operator import HallwayOperator
from app.robot_sim.sensing import RangeSensor
from app.robot_sim.simulation import Simulation
from app.robot_sim.state import ControllerState, RobotCommand, RobotPose, RobotState, RunMetrics

__all__ = [
    "DEFAULT_MAP",
    "Command",
    "Controller",
    "ControllerName",
    "ControllerState",
    "FeedbackController",
    "HallwayMap",
    "HallwayOperator",
    "OpenLoopController",
    "Pose",
    "RangeSensor",
    "RobotCommand",
    "RobotPose",
    "RobotState",
    "RunMetrics",
    "Simulation",
    "TrialResult",
    "load_map",
    "make_controller",
    "parse_map",
    "run_experiment",
    "run_trial",
]
