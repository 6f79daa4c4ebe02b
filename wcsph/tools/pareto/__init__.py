"""Speed against accuracy: the Pareto chart (``make pareto``) and its PySPH competitor."""
