"""Text sizes and the diagrams' board colour, shared by the layers so the scene reads as one.

Sizes are viser's screen-relative label scales, chosen to read at 1600 × 1000 from the default
camera: titles largest, then the compass and people's labels, small print for readouts.
"""

from __future__ import annotations

#: Panel titles ("top view (paper Fig. 3)", "hallway").
TITLE_SCALE = 1.5
#: Compass letters, people's and the sensor's labels, goal and start.
LABEL_SCALE = 1.25
#: Secondary compass letters (NE, SE, ...) and live readouts.
SMALL_SCALE = 1.05
#: The boards the diagrams are drawn on: off-white, so they read as their own surface.
BOARD_COLOR = (246, 244, 238)
