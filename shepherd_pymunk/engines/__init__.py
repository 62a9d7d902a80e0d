"""The engines that run episodes: the step order, the batch kernel, episodes stepped from outside, and the pymunk world.

Imports `scenario`, `world` and `controllers`.
"""
