"""Box plots of error and detection time per direction: the paper's Figures 7 and 8 for pointbot.

matplotlib is the optional ``plots`` extra; it is imported only when plots are asked for, with
a message that says how to install it.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from app.evaluation.protocol import DIRECTIONS, TrialResult
from app.evaluation.summary import PAPER_MEAN_ERROR_DEG


class PlotsUnavailable(RuntimeError):
    """matplotlib is not installed."""


def pyplot():  # type: ignore[no-untyped-def]
    try:
        import matplotlib

        matplotlib.use("Agg")  # files only: no display needed, none assumed
        import matplotlib.pyplot as plt
    except ImportError as error:
        raise PlotsUnavailable(
            "--plots needs matplotlib: pip install 'pointbot[plots]' (or pip install matplotlib)"
        ) from error
    return plt


def write_plots(
    results: Sequence[TrialResult], directory: Path, title: str = "", hold_s: float = 1.0
) -> list[Path]:
    """Writes ``error_by_direction.png`` and ``detection_by_direction.png``; returns the paths."""
    plt = pyplot()
    directory.mkdir(parents=True, exist_ok=True)
    names = [n for n in DIRECTIONS if any(r.direction == n for r in results)]
    detected = [r for r in results if r.detected]
    errors = [[r.error_deg for r in detected if r.direction == n] for n in names]
    times = [[r.detection_s for r in detected if r.direction == n] for n in names]
    written = []

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.boxplot(errors)
    ax.set_xticks(range(1, len(names) + 1), names)
    ax.plot(
        range(1, len(names) + 1),
        [PAPER_MEAN_ERROR_DEG[n] for n in names],
        "rx",
        label="paper mean (Table 1)",
    )
    ax.set_xlabel("direction")
    ax.set_ylabel("error angle (deg)")
    ax.set_title(f"Pointing error per direction {title}".strip())
    ax.legend(loc="upper right")
    ax.grid(axis="y", alpha=0.3)
    path = directory / "error_by_direction.png"
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    written.append(path)

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.boxplot(times)
    ax.set_xticks(range(1, len(names) + 1), names)
    ax.set_xlabel("direction")
    ax.axhline(hold_s, color="grey", linestyle="--", linewidth=1, label="hold time")
    ax.axhline(hold_s + 1 / 30, color="green", linestyle=":", linewidth=1, label="hold + one frame")
    ax.legend(loc="upper right")
    ax.set_ylabel("detection time from band entry (s)")
    ax.set_title(f"Detection time per direction {title}".strip())
    ax.grid(axis="y", alpha=0.3)
    path = directory / "detection_by_direction.png"
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    written.append(path)
    return written
