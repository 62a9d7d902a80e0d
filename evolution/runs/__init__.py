"""One run as a function: `evolve`, its run directory, progress display, recordings and figures.

Imports `gp` and `shepherd_pymunk`.
"""
