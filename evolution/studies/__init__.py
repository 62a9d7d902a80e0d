"""The studies: the paper's experiments and their report, and seed sweeps.

Imports `gp`, `runs` and `shepherd_pymunk`.
"""
