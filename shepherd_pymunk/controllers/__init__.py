"""What drives the dogs, one kind each: program trees (the evolved dogs and the baselines simple-
dog and rand-dog) and Strömbom's heuristic.

Imports `scenario` and `world`.
"""
