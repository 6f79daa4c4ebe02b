"""The driver: the run loop around the engine: gauges, health checks, outflow, checkpoints and resume, progress."""
