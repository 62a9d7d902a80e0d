"""The learning environments (Gymnasium, PettingZoo, Stable-Baselines3): the only room that may
import gymnasium and pettingzoo.

Imports any room.
"""
