"""docs/evaluation.md's tables, regenerated from the code: ``python -m app.evaluation.markdown``.

Every figure in that document comes from here (or from ``pointbot bench --json``, passed with
``--bench FILE``), so the document can be brought up to date with one command instead of by
copying numbers by hand.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from app.config import preset_config
from app.device.synthetic import SensorNoise
from app.device.synthetic.scenarios import everyday, write_scenario
from app.evaluation.negatives import evaluate_negatives
from app.evaluation.protocol import FPS, RenderedTrial
from app.evaluation.runs import prepare, run_accuracy, run_compare
from app.evaluation.summary import PAPER_MEAN_ERROR_DEG, PAPER_MEDIAN_ERROR_DEG

NTU_DIR = Path(__file__).resolve().parents[2] / "tests" / "data" / "ntu"

#: Config variants that explain where the robust preset's detection latency comes from.
DIAGNOSIS: tuple[tuple[str, dict[str, Any]], ...] = (
    ("robust (default)", {}),
    ("require_tracked_arm=false", {"detection": {"require_tracked_arm": False}}),
    ("filter.enabled=false", {"filter": {"enabled": False}}),
    ("min_tracked_share=0.8", {"detection": {"min_tracked_share": 0.8}}),
    (
        "require_tracked_arm=false, filter.enabled=false",
        {"detection": {"require_tracked_arm": False}, "filter": {"enabled": False}},
    ),
    ("reject_symmetric=false", {"detection": {"reject_symmetric": False}}),
)


def _f(value: float | None, digits: int = 2) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def _fr(seconds: float | None) -> float | None:
    """Seconds as frames; ``None`` stays ``None`` (nothing detected)."""
    return None if seconds is None else seconds * FPS


def _row(cells: Sequence[object]) -> str:
    return "| " + " | ".join(str(c) for c in cells) + " |"


def _table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    lines = [_row(header), _row(["---"] * len(header))]
    return "\n".join([*lines, *(_row(r) for r in rows)])


def accuracy_markdown(robust: dict[str, Any], paper: dict[str, Any]) -> str:
    """Table 1 next to the robust (default) and paper presets, per direction."""
    rows = []
    for name, figures in robust["directions"].items():
        p = paper["directions"][name]
        rows.append(
            [
                name,
                _f(PAPER_MEAN_ERROR_DEG[name]),
                _f(PAPER_MEDIAN_ERROR_DEG.get(name)),
                _f(figures["mean_error_deg"]),
                _f(figures["median_error_deg"]),
                _f(figures["std_error_deg"]),
                _f(figures["mean_recognizer_error_deg"]),
                _f(figures["mean_detection_s"], 3),
                _f(_fr(figures["mean_latency_s"])),
                _f(p["mean_error_deg"]),
                _f(p["mean_detection_s"], 3),
            ]
        )
    o, p = robust["overall"], paper["overall"]
    rows.append(
        [
            "**all**",
            "**3.59** (sd 2.18)",
            "",
            f"**{_f(o['mean_error_deg'])}**",
            _f(o["median_error_deg"]),
            _f(o["std_error_deg"]),
            _f(o["mean_recognizer_error_deg"]),
            f"**{_f(o['mean_detection_s'], 3)}**",
            f"**{_f(_fr(o['mean_latency_s']))}**",
            f"{_f(p['mean_error_deg'])} (sd {_f(p['std_error_deg'])})",
            _f(p["mean_detection_s"], 3),
        ]
    )
    header = [
        "direction",
        "paper mean °",
        "paper median °",
        "robust mean °",
        "median °",
        "sd °",
        "recognizer °",
        "detection s",
        "latency (frames)",
        "paper-preset mean °",
        "paper-preset detection s",
    ]
    return _table(header, rows)


def compare_markdown(runs: Sequence[dict[str, Any]]) -> str:
    rows = []
    for run in runs:
        o = run["overall"]
        rows.append(
            [
                run["config"]["preset"],
                run["config"]["method"],
                f"{o['detected']}/{o['trials']}",
                _f(o["mean_error_deg"]),
                _f(o["median_error_deg"]),
                _f(o["std_error_deg"]),
                _f(o["mean_recognizer_error_deg"]),
                _f(o["mean_detection_s"], 3),
                _f(_fr(o["mean_latency_s"])),
                _f(o["max_detection_s"], 3),
            ]
        )
    header = [
        "preset",
        "ray",
        "found",
        "mean °",
        "median °",
        "sd °",
        "recognizer °",
        "detection s",
        "latency (frames)",
        "max detection s",
    ]
    return _table(header, rows)


def diagnosis_markdown(rendered: Sequence[RenderedTrial], negative_files: Sequence[Path]) -> str:
    rows = []
    for name, patch in DIAGNOSIS:
        config = preset_config("robust").patched(patch)
        summary, _ = run_accuracy(rendered, config)
        o, n = summary["overall"], summary["directions"]["N"]
        rows.append(
            [
                name,
                _f(o["mean_error_deg"]),
                _f(o["mean_detection_s"], 3),
                _f(_fr(o["mean_latency_s"])),
                _f(_fr(n["mean_latency_s"])),
                _f(o["max_detection_s"], 3),
                _variant_negatives(negative_files, patch),
            ]
        )
    header = [
        "robust preset with",
        "mean error °",
        "detection s",
        "latency (frames)",
        "N latency (frames)",
        "max detection s",
        "false positives",
    ]
    return _table(header, rows)


def _variant_negatives(paths: Sequence[Path], patch: dict[str, Any]) -> int:
    from app.device.recordings import read_recording
    from app.evaluation.negatives import pointing_events

    config = preset_config("robust").patched(patch)
    return sum(len(pointing_events(list(read_recording(p)), config)) for p in paths)


def negatives_markdown(result: dict[str, Any]) -> str:
    presets = list(result["presets"])
    header = ["recording", "seconds"] + [f"{p} events (/min)" for p in presets]
    rows = []
    for name, entry in result["files"].items():
        rows.append(
            [name, _f(entry["seconds"], 1)]
            + [f"{entry[p]['events']} ({_f(entry[p]['per_minute'])})" for p in presets]
        )
    rows.append(
        ["**total**", _f(result["seconds"], 1)]
        + [
            f"**{result['presets'][p]['events']} ({_f(result['presets'][p]['per_minute'])})**"
            for p in presets
        ]
    )
    return _table(header, rows)


def bench_markdown(bench: dict[str, Any]) -> str:
    rows: list[list[object]] = []

    def add(key: str, figure: str, value: object, target: str = "") -> None:
        rows.append([key, figure, value, target])

    if "recognizer" in bench:
        for bodies in ("bodies_1", "bodies_6"):
            r = bench["recognizer"][bodies]
            add("recognizer", f"{bodies}: frames/s, p50, p99 µs",
                f"{r['frames_per_s']:.0f}, {r['p50_us']}, {r['p99_us']}")  # fmt: skip
    if "replay" in bench:
        r = bench["replay"]
        add("replay", "frames/s through `detect` (10 min, 30 Hz, parsing included)",
            f"{r['frames_per_s']:.0f} ({r['realtime_factor']}× real time)")  # fmt: skip
        add("replay", "parsing alone, frames/s", f"{r['parse_frames_per_s']:.0f}")
        if "command_s" in r:
            add("replay", "`python -m app detect` in a fresh interpreter: s (start-up s)",
                f"{r['command_s']} ({r['startup_s']})")  # fmt: skip
    if "ingest_latency" in bench:
        r = bench["ingest_latency"]
        add("ingest_latency", "p50 / p99 / max ms beyond the hold",
            f"{r['p50_ms']} / **{r['p99_ms']}** / {r['max_ms']}", "p99 < 10 ms")  # fmt: skip
        add("ingest_latency", "gestures matched", f"{r['matched']}/{r['expected_events']}")
    if "scene" in bench:
        r = bench["scene"]
        add("scene", "CPU share of one core, 6 bodies at 30 Hz", f"**{r['cpu_share']}**",
            "< 0.20")  # fmt: skip
        add("scene", "CPU per rendered frame (ms)", r["cpu_ms_per_frame"])
        add("scene", "frames rendered per s", r["rendered_hz"])
        if "server_cpu_share_no_client" in r:
            add("scene", "server CPU share: no viser / viser, no client / Chromium client",
                f"{r['server_cpu_share_without_scene']} / {r['server_cpu_share_no_client']} / "
                f"{r['server_cpu_share_with_scene']}")  # fmt: skip
    if "memory" in bench:
        r = bench["memory"]
        add("memory", "RSS after 1 min / after 10 min (MB)",
            f"{r['rss_1min_mb']} / {r['rss_10min_mb']}", "no growth")  # fmt: skip
        add("memory", "growth (MB per simulated minute)", r["growth_per_min_mb"])
    if "cli" in bench:
        r = bench["cli"]
        add("cli", "`pointbot --help` / `import typer, rich` wall s (fastest run)",
            f"{r['help_s']} / {r['import_typer_rich_s']}")  # fmt: skip
    for name, goal in bench.get("goals", {}).items():
        if "/" in name or name == "cli.help_over_import":  # the ratios within the run
            verdict = {True: "met", False: "not met", None: "?"}[goal["met"]]
            add("ratio", f"`{name}`", f"**{goal['value']}** ({verdict})", goal["target"])
    return _table(["benchmark", "figure", "value", "target"], rows)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Print docs/evaluation.md's tables.")
    parser.add_argument("--trials", type=int, default=10)
    parser.add_argument("--compare-trials", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--bench", type=Path, help="JSON written by `pointbot bench --json`.")
    args = parser.parse_args(argv)

    rendered = prepare(args.trials, args.seed)
    robust, _ = run_accuracy(rendered, preset_config("robust"))
    paper, _ = run_accuracy(rendered, preset_config("paper"))
    print(f"## Accuracy, {args.trials} trials per direction, seed {args.seed}\n")
    print(accuracy_markdown(robust, paper) + "\n")
    print(f"## Compare, {args.trials} trials per direction\n")
    print(compare_markdown(run_compare(rendered)["runs"]) + "\n")
    many = prepare(args.compare_trials, args.seed)
    print(f"## Compare, {args.compare_trials} trials per direction\n")
    print(compare_markdown(run_compare(many)["runs"]) + "\n")

    with tempfile.TemporaryDirectory() as tmp:
        synthetic = Path(tmp) / "everyday.jsonl"
        write_scenario(everyday(noise=SensorNoise(), seed=args.seed), synthetic)
        files = [*sorted(NTU_DIR.glob("*.skeleton")), synthetic]
        print(f"## Diagnosis, {args.compare_trials} trials per direction\n")
        print(diagnosis_markdown(many, files) + "\n")
        print("## Negatives\n")
        print(negatives_markdown(evaluate_negatives(files)) + "\n")
    if args.bench is not None:
        bench = json.loads(args.bench.read_text())
        print("## Bench\n")
        print(bench_markdown(bench))


if __name__ == "__main__":
    main()
