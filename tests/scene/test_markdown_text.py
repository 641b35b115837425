"""Outside text in viser's markdown panels shows as itself: no HTML, no links, no emphasis."""

from __future__ import annotations

from app.live.bus import EventRecord
from app.pipeline.events import OperatorChanged, PointingEnded
from app.scene.markdown_text import event_line, md_text


def test_html_and_markdown_in_a_body_id_are_escaped() -> None:
    assert md_text("<img src=x onerror=alert(1)>") == "&lt;img src=x onerror=alert\\(1\\)&gt;"
    assert md_text("**[click](http://x)**") == "\\*\\*\\[click\\]\\(http://x\\)\\*\\*"
    assert md_text("a\"b'c&d") == "a&quot;b&#39;c&amp;d"
    assert md_text("two\nlines") == "two lines"
    assert md_text("plain 1") == "plain 1"


def test_event_lines_escape_ids_and_reasons() -> None:
    ended = PointingEnded(
        t=1.5,
        body_id="<b>x</b>",
        arm="right",
        direction=(0.0, 1.0),
        heading_deg=0.0,
        compass="N",
        speed=1.0,
        detection_s=1.0,
        reason="source_stalled",
    )
    line = event_line(EventRecord(7, 0.0, ended))
    assert "&lt;b&gt;x&lt;/b&gt;" in line and "<b>" not in line
    assert "source\\_stalled" in line
    changed = event_line(EventRecord(8, 0.0, OperatorChanged(t=2.0, body_id="_x_", previous=None)))
    assert "\\_x\\_" in changed
