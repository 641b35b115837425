"""Rich tables and the trade-off plot of ``pointbot eval real``."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from rich.table import Table


def _f(value: float | None, digits: int = 2) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def positives_table(result: dict[str, Any]) -> Table:
    """Per real pointing clip and preset: detected, arm, heading (error), elevation, frame."""
    table = Table(
        title="pointbot eval real: real pointing recordings (NTU RGB+D A031)",
        caption="heading clockwise from the sensor's line of sight; err: against the clip's "
        "reference heading (labels.json); elev: levelled (robust) or camera space (paper); "
        "frame: the clip's frame at detection",
        title_justify="left",
    )
    for name in ("clip", "preset", "found", "arm", "heading°", "err°", "elev°", "frame",
                 "robust − paper"):  # fmt: skip
        table.add_column(name, justify="left" if name in ("clip", "preset", "arm") else "right")
    for clip, entry in result["positives"].items():
        delta = entry.get("robust_minus_paper_frames")
        for preset in ("robust", "paper"):
            r = entry[preset]
            found = (
                "yes"
                if r["detected"] and r.get("correct", True)
                else ("wrong" if r["detected"] else "no")
            )
            table.add_row(
                clip if preset == "robust" else "",
                preset,
                found,
                r.get("arm", ""),
                _f(r.get("heading_deg"), 1),
                _f(r.get("heading_error_deg"), 1),
                _f(r.get("elevation_deg"), 1),
                str(r.get("frame", "–")),
                (f"{delta:+d} fr" if delta is not None else "–") if preset == "robust" else "",
            )
    return table


def negatives_table(result: dict[str, Any]) -> Table:
    table = Table(
        title="real negatives (everyday actions): pointing events, each a false alarm",
        title_justify="left",
    )
    for name in ("recording", "seconds", "robust", "paper"):
        table.add_column(name, justify="left" if name == "recording" else "right")
    for name, entry in result["negatives"].items():
        table.add_row(
            name, _f(entry["seconds"], 1), str(entry["robust"]["events"]),
            str(entry["paper"]["events"]),
        )  # fmt: skip
    return table


def tradeoff_table(rows: Sequence[dict[str, Any]]) -> Table:
    table = Table(
        title="trade-off: recall against false events per minute",
        caption="real: the repository's NTU clips; synthetic: real-like pointing (+3..+40°), "
        "floor targets (−30..−40°), every everyday action × body size (12 s each)",
        title_justify="left",
    )
    for name in ("operating point", "real recall", "real neg /min", "synth recall",
                 "synth floor recall", "synth neg events", "synth neg /min"):  # fmt: skip
        table.add_column(name, justify="left" if name == "operating point" else "right")
    for row in rows:
        table.add_row(
            row["label"],
            f"{row['real_detected']}/{row['real_clips']}",
            _f(row["real_negative_per_minute"]),
            _f(row["synthetic_recall"]),
            _f(row["synthetic_floor_recall"]),
            str(row["synthetic_negative_events"]),
            _f(row["synthetic_negative_per_minute"]),
        )
    return table


def write_tradeoff_plot(rows: Sequence[dict[str, Any]], directory: Path) -> Path:
    """``tradeoff.png``: recall (real and synthetic) against false events per minute."""
    from app.evaluation.plots import pyplot

    plt = pyplot()
    directory.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(8, 5))
    for i, row in enumerate(rows):
        x = (row["synthetic_negative_per_minute"] or 0.0) + (row["real_negative_per_minute"] or 0.0)
        real = row["real_recall"] or 0.0
        synth = row["synthetic_recall"] or 0.0
        ax.plot([x, x], [real, synth], color="lightgrey", linewidth=1, zorder=1)
        ax.scatter([x], [real], color="tab:red" if i == 0 else "tab:blue", zorder=2)
        ax.scatter([x], [synth], marker="x", color="tab:red" if i == 0 else "tab:grey", zorder=2)
        ax.annotate(row["label"], (x, real), fontsize=7, xytext=(4, 2), textcoords="offset points")
    ax.set_xlabel("false pointing events per minute (real + synthetic everyday actions)")
    ax.set_ylabel("recall (● real NTU clips, × synthetic real-like pointing)")
    ax.set_title("pointbot: recall against false events (red: the default)")
    ax.set_ylim(-0.05, 1.1)
    ax.grid(alpha=0.3)
    path = directory / "tradeoff.png"
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
