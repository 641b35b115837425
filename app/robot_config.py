"""The simulated robot's section of the one config model (:class:`app.config.PointbotConfig`).

It lives in its own module for size only; import it from :mod:`app.config` like every section.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from app.config_section import Section as _Section


class RobotConfig(_Section):
    """The simulated robot and how it follows the commands."""

    controller: Literal["open-loop", "feedback"] = Field(
        default="feedback",
        description="open-loop holds the last pointed heading (the paper); feedback "
        "follows the pointed corridor with wall sensing.",
    )
    radius: float = Field(
        default=1.5,
        gt=0.0,
        le=50.0,
        description="Robot radius (map px). In the hallway's 6 px corridors this leaves 1.5 px "
        "either side: enough for a 3.6° error over a short corridor, not over a long one, "
        "which is what puts the open loop in the paper's regime of wall hits.",
    )
    turn_rate_deg_s: float = Field(
        default=360.0,
        gt=0.0,
        le=100000.0,
        description="Fastest rotation toward a new heading (deg/s); the robot drives along its "
        "current heading while it turns.",
    )
    turn_in_place_deg: float = Field(
        default=0.0,
        ge=0.0,
        le=180.0,
        description="Further than this (deg) from the commanded heading, the robot rotates in "
        "place instead of driving its turning arc (0: always turn first, then drive, so a robot "
        "at a wall never sweeps into it while turning away).",
    )
    max_speed: float = Field(
        default=20.0, gt=0.0, le=1000.0, description="Commanded speeds are clipped to this (px/s)."
    )
    follow_updates: bool = Field(
        default=True,
        description="Also steer by pointing_updated events while the arm is up (live "
        "steering); off: each gesture's heading and speed as first recognised.",
    )
    sensor_range: float = Field(
        default=80.0,
        gt=0.0,
        le=10000.0,
        description="Feedback: range of the simulated range rays (px).",
    )
    scan_rays: int = Field(
        default=72,
        ge=8,
        le=3600,
        description="Feedback: rays in the all-round scan that finds the corridor openings at a "
        "decision point.",
    )
    corridor_tolerance_deg: float = Field(
        default=45.0,
        gt=0.0,
        le=90.0,
        description="Feedback: a pointed heading selects the open corridor nearest to it if "
        "within this angle; otherwise the robot keeps its corridor and takes the choice at "
        "the next junction.",
    )
    centering_gain: float = Field(
        default=1.5,
        ge=0.0,
        le=100.0,
        description="Feedback: steering (rad per px of offset, through atan) toward the "
        "corridor's centre line.",
    )
    max_correction_deg: float = Field(
        default=30.0,
        ge=0.0,
        le=90.0,
        description="Feedback: largest steering away from the corridor axis (deg).",
    )
    slow_clearance: float = Field(
        default=0.6,
        ge=0.0,
        le=100.0,
        description="Feedback: closer than this (px) to a side wall, the speed is scaled down "
        "in proportion.",
    )
    min_gap: float = Field(
        default=0.05,
        ge=0.0,
        le=10.0,
        description="Feedback: the gap (px) the controller always keeps to every wall.",
    )
    decel: float = Field(
        default=4.0,
        gt=0.0,
        le=1000.0,
        description="Feedback: braking (px/s²) when approaching a junction's centre.",
    )
    align_deg: float = Field(
        default=10.0,
        gt=0.0,
        le=90.0,
        description="Feedback: at a turn the robot rotates in place until within this of the "
        "new corridor's axis.",
    )
    virtual_error_mean_deg: float = Field(
        default=3.59,
        ge=0.0,
        le=90.0,
        description="Virtual operator: mean absolute pointing error (deg; paper Table 1: 3.59).",
    )
    virtual_error_sd_deg: float = Field(
        default=2.18,
        ge=0.0,
        le=90.0,
        description="Virtual operator: sd of the absolute pointing error (deg; paper: 2.18).",
    )
    virtual_reaction_s: float = Field(
        default=0.6,
        ge=0.0,
        le=10.0,
        description="Virtual operator: mean delay (s) before reacting to a stopped robot.",
    )
    virtual_timing_sd_s: float = Field(
        default=0.35,
        ge=0.0,
        le=10.0,
        description="Virtual operator: sd (s) of the timing of a gesture made ahead of a "
        "corner (a person's anticipation is imperfect).",
    )
    virtual_speed_hand_m: float = Field(
        default=0.3,
        ge=-2.0,
        le=2.0,
        description="Virtual operator: the speed hand's height above the head (m), read "
        "through equation 2 (0.3 m, about the highest a medium-sized body reaches, gives "
        "3.25 px/s with the default speed range).",
    )
    virtual_lookahead: float = Field(
        default=10.0,
        gt=0.0,
        le=1000.0,
        description="Virtual operator: a stopped robot is pointed at the centre line this far "
        "(px) ahead; each retry from the same spot aims at 0.6 of the last distance, steeper.",
    )
    virtual_frame_rate_hz: float = Field(
        default=30.0,
        ge=1.0,
        le=240.0,
        description="Virtual operator: skeleton frames per second fed to the recognizer; the "
        "simulator steps once per frame.",
    )
    trial_time_limit_s: float = Field(
        default=400.0,
        gt=0.0,
        le=100000.0,
        description="A trial that has not reached the goal by then fails.",
    )
