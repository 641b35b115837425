"""The recognizer: pure functions and small state machines, no I/O and no wall clock.

Everything here is deterministic given the frames, so recordings replay to the same events.
"""
