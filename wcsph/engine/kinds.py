"""Particle kinds, defined once.

``Kind`` is what ``State.kind`` holds (int8); ``FLUID``, ``WALL`` and ``PADDLE`` are the same values as
plain ints, the form numba folds into a compiled comparison.
"""

from enum import IntEnum


class Kind(IntEnum):
    FLUID = 0  # moves by the equations of motion
    WALL = 1  # dynamic boundary particle at rest (Crespo et al. 2007)
    PADDLE = 2  # dynamic boundary particle moved by the wavemaker law


FLUID, WALL, PADDLE = int(Kind.FLUID), int(Kind.WALL), int(Kind.PADDLE)
