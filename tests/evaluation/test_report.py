"""The rich tables and the markdown tables render the figures they are given."""

from __future__ import annotations

from rich.console import Console

from app.config import preset_config
from app.evaluation.markdown import bench_markdown, compare_markdown, negatives_markdown
from app.evaluation.report import accuracy_table, compare_table, negatives_table
from app.evaluation.runs import prepare, run_accuracy, run_compare


def _text(renderable: object) -> str:
    console = Console(width=200, record=True)
    console.print(renderable)
    return console.export_text()


def test_accuracy_and_compare_tables_show_every_row() -> None:
    rendered = prepare(1, seed=0)
    summary, _ = run_accuracy(rendered, preset_config("paper"))
    text = _text(accuracy_table(summary))
    for direction in ("N", "NW", "W", "SW", "SE", "E", "NE", "all"):
        assert f"│ {direction} " in text
    assert f"{summary['overall']['mean_error_deg']:.2f}" in text
    runs = run_compare(rendered)["runs"]
    assert len(runs) == 6
    compare = _text(compare_table(runs))
    assert compare.count("shoulder-hand") == 2
    markdown = compare_markdown(runs).splitlines()
    assert len(markdown) == 2 + 6
    assert markdown[2].startswith("| robust | shoulder-hand | 7/7 |")


def test_negatives_tables() -> None:
    result = {
        "presets": {
            "robust": {"events": 0, "per_minute": 0.0},
            "paper": {"events": 3, "per_minute": 6.0},
        },
        "files": {
            "a.jsonl": {
                "seconds": 30.0,
                "robust": {"events": 0, "per_minute": 0.0},
                "paper": {"events": 3, "per_minute": 6.0},
            }
        },
        "seconds": 30.0,
    }
    assert "6.00" in _text(negatives_table(result))
    lines = negatives_markdown(result).splitlines()
    assert lines[2] == "| a.jsonl | 30.0 | 0 (0.00) | 3 (6.00) |"


def test_bench_markdown_names_the_targets() -> None:
    bench = {
        "ingest_latency": {"p50_ms": 2.5, "p99_ms": 8.0, "max_ms": 9.0, "matched": 5,
                           "expected_events": 5},
        "scene": {"cpu_share": 0.07, "cpu_ms_per_frame": 2.2, "rendered_hz": 30.0},
        "memory": {"rss_1min_mb": 48.0, "rss_10min_mb": 48.3, "growth_per_min_mb": 0.03},
    }  # fmt: skip
    text = bench_markdown(bench)
    assert "| ingest_latency | p50 / p99 / max ms beyond the hold | 2.5 / **8.0** / 9.0 |" in text
    assert "< 0.20" in text and "48.0 / 48.3" in text
