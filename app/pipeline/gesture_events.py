"""Turning the detector's gestures and transitions into the typed events and views of
:mod:`app.pipeline.events` (wire field names, the ray in sensor space)."""

from __future__ import annotations

from typing import Any

from app.pipeline.events import (
    PointingEnded,
    PointingGesture,
    PointingStarted,
    PointingUpdated,
    Ray,
    RecognizerEvent,
)
from app.pipeline.gesture import Gesture, Transition
from app.pipeline.map_frame import SensorPose, map_ray

Event = RecognizerEvent


def gesture_ray(gesture: Gesture) -> Ray:
    origin, ray = gesture.ray_origin, gesture.ray_direction
    return Ray(
        origin=(float(origin[0]), float(origin[1]), float(origin[2])),
        direction=(float(ray[0]), float(ray[1]), float(ray[2])),
    )


def gesture_view(gesture: Gesture, body_id: str | None = None) -> PointingGesture:
    return PointingGesture(
        body_id=body_id,
        arm=gesture.arm,
        direction=(gesture.direction[0], gesture.direction[1]),
        heading_deg=gesture.heading_deg,
        compass=gesture.compass,
        speed=gesture.speed,
        detection_s=gesture.detection_s,
        elevation_deg=gesture.elevation_deg,
        ray=gesture_ray(gesture),
    )


def pointing_event(transition: Transition, body_id: str, t: float, pose: SensorPose) -> Event:
    """The event of a transition, with the ``sensor_id`` and map-frame fields of the sensor's
    map ``pose`` (:func:`app.pipeline.map_frame.map_ray` of its ray).

    The map fields are made here, in the one construction of the event, rather than added to it
    afterwards: a frame that emits an event is a one-body recognizer's slowest, and building the
    frozen event a second time (``dataclasses.replace``) was a quarter of the cost of making it.
    """
    g = transition.gesture
    ray = gesture_ray(g)
    fields: dict[str, Any] = {
        "t": t,
        "body_id": body_id,
        "arm": g.arm,
        "direction": (g.direction[0], g.direction[1]),
        "heading_deg": g.heading_deg,
        "compass": g.compass,
        "speed": g.speed,
        "detection_s": g.detection_s,
        "elevation_deg": g.elevation_deg,
        "ray": ray,
        "sensor_id": pose.sensor_id,
    }
    fields.update(map_ray(pose, ray.origin, ray.direction) or {})
    if transition.kind == "ended":
        return PointingEnded(**fields, reason=transition.reason, duration_s=t - g.started_t)
    kind = PointingStarted if transition.kind == "started" else PointingUpdated
    return kind(**fields)
