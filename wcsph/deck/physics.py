"""The deck's ``[physics]`` table (pydantic v2): kernel, equation of state, viscosity, XSPH, density
filter and diffusion, particle shifting and kernel gradient correction.

Part of the deck schema of :mod:`wcsph.deck.model`, kept in its own module because it is the part that
grows with the method; the value types are in :mod:`wcsph.deck.types`.
"""

from typing import Annotated, Literal

from pydantic import Field, Strict

from wcsph.deck.types import Bool, Model, Pair, Pos, Span


class Kernel(Model):
    kind: Literal["cubic_spline", "wendland_c2"] = "cubic_spline"


class Tait(Model):
    """Tait EOS; c0 = coef * v_max, v_max = sqrt(|g| H_ref) unless given."""

    kind: Literal["tait"] = "tait"
    gamma: Annotated[float, Strict(), Field(ge=1.0, le=15.0)] = Field(7.0, description="Tait exponent (water: 7)")
    coef: Annotated[float, Strict(), Field(gt=0.0, le=100.0)] = Field(10.0, description="c0 / v_max (paper: 10 to 40)")
    v_max: Pos | None = Field(None, description="[m/s]; default sqrt(|g| * fluid height)")


class NoViscosity(Model):
    kind: Literal["none"]


class Artificial(Model):
    """Monaghan (1992) artificial viscosity."""

    kind: Literal["artificial"]
    alpha: Annotated[float, Strict(), Field(ge=0.0, le=5.0)] = Field(0.3, description="the paper: 0.3")
    eta2: Annotated[float, Strict(), Field(gt=0.0, le=1.0)] = Field(0.01, description="eta^2 / h^2")


class LaminarSPS(Model):
    """Lo & Shao (2002) laminar viscosity + Smagorinsky SPS turbulence (Dalrymple & Rogers 2006)."""

    kind: Literal["laminar_sps"]
    nu0: Annotated[float, Strict(), Field(ge=0.0, le=1.0)] = Field(1e-6, description="kinematic viscosity [m^2/s]")
    cs: Annotated[float, Strict(), Field(ge=0.0, le=1.0)] = Field(0.12, description="Smagorinsky constant")
    ci: Annotated[float, Strict(), Field(ge=0.0, le=1.0)] = Field(0.0066, description="Blin's C_I")
    delta: Literal["dx", "half_diagonal"] = Field(
        "dx", description="filter width: dx (the paper) or sqrt(dx^2 + dz^2)/2 (SPHysics 2D as read)"
    )
    sps: Bool = Field(True, description="false: laminar term only")
    stress: Literal["lagged", "exact"] = Field(
        "lagged",
        description="lagged: the SPS stress of the previous RHS evaluation, summed in the same "
        "neighbour pass (half a step old; ~1.1x the cost of artificial viscosity); exact: this evaluation's, "
        "from a second neighbour pass (~1.7x)",
    )
    eta2: Annotated[float, Strict(), Field(gt=0.0, le=1.0)] = Field(0.01, description="eta^2 / h^2")


class Morris(Model):
    """Morris et al. (1997) laminar viscosity: the form PySPH and many codes use (no turbulence model)."""

    kind: Literal["morris"]
    nu0: Annotated[float, Strict(), Field(ge=0.0, le=1.0)] = Field(1e-6, description="kinematic viscosity [m^2/s]")
    eta2: Annotated[float, Strict(), Field(gt=0.0, le=1.0)] = Field(0.01, description="eta^2 / h^2")


Viscosity = Annotated[Artificial | NoViscosity | LaminarSPS | Morris, Field(discriminator="kind")]


class XSPH(Model):
    epsilon: Annotated[float, Strict(), Field(ge=0.0, le=1.0)] = Field(0.5, description="0 switches XSPH off")


class DensityFilter(Model):
    kind: Literal["none", "shepard", "mls"] = "mls"
    every: Annotated[int, Strict(), Field(ge=1)] = Field(30, description="apply every N steps")


class DensityDiffusion(Model):
    """delta-SPH density diffusion over fluid pairs (``wcsph/engine/physics/diffusion.py``): molteni (Molteni &
    Colagrossi 2009), fourtakas (its hydrostatic part taken out; Fourtakas et al. 2019), antuono (any
    linear density field left alone, by a renormalised density gradient; Antuono et al. 2010)."""

    kind: Literal["none", "molteni", "fourtakas", "antuono"] = "none"
    delta: Annotated[float, Strict(), Field(gt=0.0, le=1.0)] = Field(0.1, description="delta (usual: 0.1)")
    gradient: Literal["lagged", "exact"] = Field(
        "lagged",
        description="antuono: the density gradient of the previous RHS evaluation, summed in the same "
        "neighbour pass (half a step old), or this evaluation's, from a pass of its own",
    )


class Shifting(Model):
    """Fickian particle shifting after each step (``wcsph/engine/physics/shifting.py``; Lind et al. 2012,
    Skillen et al. 2013): fluid particles move by -A h |u| dt grad C, along walls and the free surface only."""

    kind: Literal["none", "fickian"] = "none"
    A: Annotated[float, Strict(), Field(gt=0.0, le=10.0)] = Field(2.0, description="the coefficient A (usual: 1 to 6)")
    threshold: Annotated[float, Strict(), Field(gt=0.0, lt=2.0)] = Field(
        1.5,
        description="div r below this (2 inside the fluid in 2D): at the free surface, shifted along it only; "
        "below half of it: not shifted",
    )
    cap: Annotated[float, Strict(), Field(gt=0.0, le=0.5)] = Field(0.1, description="largest shift per step, in h")


class GradientCorrection(Model):
    """Kernel gradient correction of the pressure term (``wcsph/engine/physics/correction.py``; Bonet & Lok 1999):
    grad W replaced by L grad W, L the inverse of the kernel's first moment, phased in with the kernel's
    completeness so that the free surface, where the kernel is cut by the air, is left as it is."""

    kind: Literal["none", "kgc"] = "none"
    blend: Span = Field(
        [0.8, 0.95],
        description="kernel completeness sum_b V_b W_ab (1 inside the fluid, about 1/2 on the free "
        "surface) below lo: no correction; above hi: full; linear between",
    )
    continuity: Bool = Field(
        False,
        description="true: continuity uses the same corrected gradient L_ab grad W_ab as the pressure term, so "
        "that the pair of them conserves energy (false: continuity keeps the plain gradient)",
    )


class Riemann(Model):
    """Riemann-solver SPH (``wcsph/engine/physics/riemann.py``; Zhang, Hu & Adams 2017, SPHinXsys): the dissipation
    of a linearised Riemann problem between each pair, in continuity (a density diffusion) and momentum (an
    artificial viscosity quadratic in the approach speed). It replaces the artificial viscosity and the
    delta-SPH diffusion, so those must be off."""

    kind: Literal["none", "acoustic"] = "none"
    limiter: Annotated[float, Strict(), Field(ge=0.0, le=1e3)] = Field(
        3.0,
        description="eta of the low-dissipation limiter beta = min(eta max(U_L - U_R, 0) / c, 1) on the "
        "momentum dissipation (Zhang et al.: 3; 0: none; large: the plain acoustic solver's beta = 1)",
    )
    hydrostatic: Bool = Field(
        True,
        description="true: the continuity dissipation acts on the pressure less its hydrostatic part, so "
        "still water stays hydrostatic; false: on the whole pressure difference (still water sags)",
    )


class Physics(Model):
    gravity: Pair = Field([0.0, -9.81], description="[gx, gy] [m/s^2]")
    kernel: Kernel = Kernel()
    eos: Tait = Tait()
    viscosity: Viscosity = Artificial(kind="artificial")
    xsph: XSPH = XSPH()
    density_filter: DensityFilter = DensityFilter()
    density_diffusion: DensityDiffusion = DensityDiffusion()
    shifting: Shifting = Shifting()
    gradient_correction: GradientCorrection = GradientCorrection()
    riemann: Riemann = Riemann()
