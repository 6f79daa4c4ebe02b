"""Deck classes of the load gauges (wall pressure sensors, forces) and of the wall-pressure reference.

How they are sampled is in :mod:`wcsph.driver.loads`; where they may sit (a wall face) is checked by
:mod:`wcsph.scene.wall_gauges` before any particle exists.
"""

from typing import Annotated, Literal

from pydantic import Field

from wcsph.deck.types import Bool, Fraction, Model, Name, NonNeg, Pair, Pos, Text

Segment = Annotated[list[Pair], Field(min_length=2, max_length=2)]


class WallPressure(Model):
    """A pressure sensor on a wall's face: at a point (``at``) or the mean over a segment of it (``segment``, as a
    transducer's face gives), sampled from the fluid next to the wall (docs/guide/loads.md): the Shepard mean of
    the fluid pressures within 2h of the point ``offset`` off the face, each carried hydrostatically to the
    sensor, p = sum_i W_i (p_i + rho0 g . (r_sensor - r_i)) / sum_i W_i; NaN where the fluid fills less than
    ``dry_below`` of the kernel there (dry). Sampled every ``every`` s, or at every step when it is left out."""

    kind: Literal["wall_pressure"]
    name: Name
    every: Pos | None = Field(
        None,
        description="physical time between samples [s]; default: every step "
        "(impact peaks last milliseconds: a sensor samples faster than frames)",
    )
    at: Pair | None = Field(None, description="[x, y] of a point sensor on a wall's face (its line) [m]")
    segment: Segment | None = Field(
        None,
        description="[[x0, y0], [x1, y1]]: a sensor face along one wall face; "
        "the mean of points every `spacing` along it (a dry point reads 0)",
    )
    spacing: Pos | None = Field(None, description="segment: between its sample points [m]; default dx")
    offset: NonNeg | None = Field(
        None,
        description="distance of the sample point from the face into the fluid "
        "(and from a corner's other face) [m], at most 2h; default 2h, beyond the "
        "dynamic boundary's compressed first layers",
    )
    dry_below: Fraction = Field(
        0.3,
        description="dry (NaN) where the kernel sum of the fluid's volume at the "
        "sample point, 1 inside the fluid, is below this",
    )


class Force(Model):
    """Force per unit width [N/m] on a wall segment or on the paddle: minus the sum over the fluid of the pair
    forces (pressure with Pi_ab, laminar, SPS) its boundary particles exert on it; with the paddle's power
    sum_b F_b . u_b [W/m]. Sampled every ``every`` s, or at every step when it is left out."""

    kind: Literal["force"]
    name: Name
    every: Pos | None = Field(None, description="physical time between samples [s]; default: every step")
    segment: Segment | None = Field(
        None,
        description="[[x0, y0], [x1, y1]] along one static wall face [m]: the "
        "boundary particles behind it (those of a corner split between its faces)",
    )
    paddle: Bool = Field(False, description="true: the force on the wavemaker's paddle and its power")


class WallPressureReference(Model):
    """Pressure P = p / (rho g H) against T = t sqrt(g / H) at a wall sensor, from a CSV with columns T, P:
    impact time (first rise), plateau (mean over a window after the impact) and peak."""

    kind: Literal["wall_pressure"]
    file: Text = Field(description="CSV in decks/reference (or a path)")
    height: Pos = Field(description="column height H [m]")
    gauge: Text = Field(description="the wall_pressure gauge to score")
    rise: Pos = Field(
        0.25, description="the impact: the first time P reaches this (above the data's scatter before the impact)"
    )
    plateau: Annotated[list[NonNeg], Field(min_length=2, max_length=2)] = Field(
        [3.0, 5.2], description="[T0, T1]: the plateau's window, after the impact and before the return wave"
    )
    bin: Pos = Field(
        0.02,
        description="the run's signal is averaged over bins of this width in T before scoring "
        "(the data are digitised from a figure: no one-step spikes)",
    )
    impact_goal: Pos = Field(0.05, description="goal: |impact time - data's| in T")
    plateau_goal: Pos = Field(0.10, description="goal: |plateau / data's - 1|")
