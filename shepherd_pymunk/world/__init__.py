"""The world's compiled rules (docs/world.md): geometry and constants, random streams, spawn,
perception, sheep forces, movement, fences, capture.

Imports only `scenario`.
"""
