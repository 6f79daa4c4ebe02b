"""The cost of a step with each physics model (``make bench-viscosity``, ``make bench-diffusion``): every model's solver
in one process, in alternating blocks of steps, at ``bench``'s 20k particles of the dam break."""

import statistics
import time

from wcsph.tools.bench import DECK, SIZES, T_START

VISCOSITY = {
    "artificial (alpha = 0.3)": [],
    "laminar only": ['physics.viscosity={kind="laminar_sps", sps=false}'],
    "laminar + SPS, lagged stress": ['physics.viscosity={kind="laminar_sps"}'],
    "laminar + SPS, exact stress": ['physics.viscosity={kind="laminar_sps", stress="exact"}'],
}


DIFFUSION = {
    "no density diffusion": [],
    "molteni": ['physics.density_diffusion.kind="molteni"'],
    "fourtakas": ['physics.density_diffusion.kind="fourtakas"'],
    "antuono, lagged gradient": ['physics.density_diffusion.kind="antuono"'],
    "antuono, exact gradient": ['physics.density_diffusion={kind="antuono", gradient="exact"}'],
    "fickian shifting": ['physics.shifting.kind="fickian"'],
    "kernel gradient correction": ['physics.gradient_correction.kind="kgc"'],
}


def viscosity_cost(steps=20, repeats=5):
    return model_cost(VISCOSITY, steps, repeats)


def diffusion_cost(steps=20, repeats=5):
    """Density diffusion, and particle shifting, on top of the deck (artificial viscosity, MLS every 30 steps)."""
    return model_cost(DIFFUSION, steps, repeats)


def model_cost(models, steps=20, repeats=5):
    """Cost of a step with each model (deck overrides) at 20k particles, against the first.

    All models live in one process and run in alternating blocks of ``steps``
    steps, so a change of load on the machine hits every model alike; the
    ratio of median block times is what is reported.
    """
    import wcsph  # noqa: F401
    from wcsph.deck.load import load_deck
    from wcsph.engine.solver import Solver
    from wcsph.scene.build import build

    solvers = {}
    for label, sets in models.items():
        deck = load_deck(DECK, [f"particles.dx={SIZES['20k']}", "output.enabled=false", *sets])
        solvers[label] = sv = Solver(build(deck))
        while sv.t < T_START:
            sv.step()
    times = {label: [] for label in solvers}
    for _ in range(repeats):
        for label, sv in solvers.items():
            t0 = time.perf_counter()
            for _ in range(steps):
                sv.step()
            times[label].append((time.perf_counter() - t0) / steps)
    first = next(iter(models))
    base = statistics.median(times[first])
    out = {}
    for label, ts in times.items():
        med = statistics.median(ts)
        n = solvers[label].state.n
        out[label] = dict(particle_steps_per_s=n / med, step_ms=med * 1e3, cost_vs_first=med / base)
        print(
            f"{label:30s}: {n / med / 1e6:5.2f} M particle-steps/s, step {med * 1e3:6.2f} ms, "
            f"cost x{med / base:.2f} of {first}",
            flush=True,
        )
    return out
