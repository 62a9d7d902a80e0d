# The three-dog experiment with the function set of the authors' final runs: add, sub, mul
# and qif (the paper lists div and neg too, which is the default; SPEC.md, "Genetic
# program"). Everything else as scenarios/three_dogs.yaml.
name: three_dogs_four_functions
dogs:
  count: 3
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point]
gp:
  generations: 100
  functions: [add, sub, mul, qif]
