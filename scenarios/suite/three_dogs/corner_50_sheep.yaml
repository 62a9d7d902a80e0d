# A world of the three dogs suite (docs/results/generalisation.md): the paper's corner pen with a flock of 50.
# Otherwise the shipped three-dogs world; Strömbom keeps the schema's parameters (the one rule).
# changes: sheep.count
extends: ../../three_dogs.yaml
name: suite_three_dogs_corner_50_sheep
sheep:
  count: 50
