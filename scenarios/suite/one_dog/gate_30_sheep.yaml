# A world of the one dog suite (docs/results/generalisation.md): the gate world (a fence across the field with a gap in it), a flock of 30.
# Otherwise ../../obstacles/gate_one_dog.yaml as shipped; Strömbom keeps the schema's parameters (the one rule).
# changes: sheep.count
extends: ../../obstacles/gate_one_dog.yaml
name: suite_one_dog_gate_30_sheep
sheep:
  count: 30
