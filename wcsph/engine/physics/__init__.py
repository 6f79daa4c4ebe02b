"""Physics terms, one concept per module; each is a pure numba function of arrays/scalars."""
