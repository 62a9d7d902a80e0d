"""The genetic-programming library on DEAP: the language, breeding, selection, the generation loop and fitness backends.

Imports only `shepherd_pymunk`.
"""
