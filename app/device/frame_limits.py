"""The frame format's size and range limits, shared by its validator and its fast path."""

#: Lines longer than this are rejected before parsing (a frame of 6 bodies is about 10 kB).
MAX_LINE_BYTES = 256 * 1024
MAX_BODIES = 16
MAX_BODY_ID_CHARS = 64
#: Coordinates beyond this many metres from the sensor are not a person: most likely millimetres
#: sent as metres.
MAX_ABS_COORD_M = 20.0
