# A world of the one dog suite (docs/results/generalisation.md): the paper's corner pen with a flock of 10.
# Otherwise the shipped one-dog world; Strömbom keeps the schema's parameters (the one rule).
# changes: sheep.count
extends: ../../one_dog.yaml
name: suite_one_dog_corner_10_sheep
sheep:
  count: 10
