"""The engine: particle state, kernels, neighbour search, the RHS as named terms, integrators, the time step.
It gets arrays and numbers (``params.Terms``, ``params.Params``), never the deck, and imports nothing above it."""
