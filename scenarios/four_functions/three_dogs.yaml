# The three-dog experiment with the function set of the authors' final runs: add, sub, mul
# and qif (the paper lists div and neg too, which is the default;
# see docs/world.md#genetic-program). Everything else as scenarios/paper/three_dogs.yaml.
# changes: gp.functions
extends: ../paper/three_dogs.yaml
name: three_dogs_four_functions
gp:
  functions: [add, sub, mul, qif]
