# A world of the three dogs suite (docs/results/generalisation.md): the gate world (a fence across the field with a gap in it), a flock of 30.
# Otherwise ../../obstacles/gate_three_dogs.yaml as shipped; Strömbom keeps the schema's parameters (the one rule).
# changes: sheep.count
extends: ../../obstacles/gate_three_dogs.yaml
name: suite_three_dogs_gate_30_sheep
sheep:
  count: 30
