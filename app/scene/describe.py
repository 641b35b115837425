"""What the scene says about the people in view, in one place for every panel that says it.

The status panel, the top-view readout and the Source folder's counts all read these functions,
so they cannot disagree ("operator holding 40%" in one, "idle" in another): one body is the
featured one (the operator, else the first plausible person), and its state is one sentence.
"""

from __future__ import annotations

from dataclasses import dataclass

from app.pipeline.recognizer import BodyView, RecognizerState


def featured_body(state: RecognizerState) -> BodyView | None:
    """The body the top view draws and the status describes: the operator, else the first
    plausible person in view."""
    body = next((b for b in state.bodies if b.is_operator and not b.stale), None)
    if body is None:
        body = next((b for b in state.bodies if b.rejected is None and not b.stale), None)
    return body


def body_state(body: BodyView | None) -> str:
    """One line: ``operator: holding 40%``, ``operator: pointing NE 45°``, ``p2: idle``."""
    if body is None:
        return "no one in view"
    role = "operator" if body.is_operator else body.id
    gesture = body.gesture
    if gesture is not None:
        return f"{role}: pointing {gesture.arm} {gesture.compass} {gesture.heading_deg:.0f}°"
    if body.phase == "holding":
        return f"{role}: holding {body.hold_progress:.0%}"
    return f"{role}: {body.phase}"


@dataclass(frozen=True, slots=True)
class InView:
    """Who is in view this frame, by what the recognizer made of them."""

    operator: int
    people: int
    """Plausible bodies other than the operator: passers-by, bystanders."""
    rejected: int
    """Bodies the plausibility checks refused: noise skeletons (sensor ghosts)."""

    def __str__(self) -> str:
        return (
            f"operator {self.operator} · passers-by {self.people} · noise skeletons {self.rejected}"
        )


def in_view(state: RecognizerState, rejected_ids: set[str] | None = None) -> InView:
    """Counts of the bodies in the latest frame; ``rejected_ids`` overrides which are noise
    (the scene's steadied verdicts, see :class:`~app.scene.bodies.SteadyVerdicts`)."""
    live = [b for b in state.bodies if not b.stale]
    noise = {
        b.id
        for b in live
        if (b.id in rejected_ids if rejected_ids is not None else b.rejected is not None)
    }
    operator = sum(1 for b in live if b.is_operator and b.id not in noise)
    return InView(operator, len(live) - operator - len(noise), len(noise))
