"""The studies: the paper's experiments and their report, seed sweeps, and the studies of
docs/results/, one module each, run by `python -m evolution.study NAME` (command.py: what
their command lines share).

Imports `gp`, `runs` and `shepherd_pymunk` (never a command of evolution's top level).
"""
