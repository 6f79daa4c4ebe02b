"""Tools over runs: scoring, validation, sweeps, Pareto charts, the stability map, benchmarks, pictures and the docs'
generated pages.  Nothing here changes a run's results (``code_sha`` leaves this folder out)."""
