"""Boundaries: dynamic boundary particles that follow a prescribed motion (wavemakers)."""
