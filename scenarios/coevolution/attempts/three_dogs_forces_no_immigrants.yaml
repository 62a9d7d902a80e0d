# The first try of ../forces/three_dogs.yaml, without random immigrants
# (docs/results/coevolution.md#sheep-that-evolve-their-coefficients): the sheep population of
# two of its four seeds converged on one corner of the coefficients' ranges, whose sheep beat
# Strömbom, and stayed there after the dogs had learned to herd them, so those games were the
# dogs'. Its runs are kept as evidence.
# changes: coevolution.sheep_immigrants
extends: ../forces/three_dogs.yaml
name: coevolution_three_dogs_forces_no_immigrants
coevolution:
  sheep_immigrants: 0.0
