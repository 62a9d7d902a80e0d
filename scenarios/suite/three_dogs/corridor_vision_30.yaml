# A world of the three dogs suite (docs/results/generalisation.md): the corridor world (fences that lead to the pen), dogs that see 30.
# Otherwise ../../obstacles/corridor_three_dogs.yaml as shipped; Strömbom keeps the schema's parameters (the one rule).
# changes: dogs.vision
extends: ../../obstacles/corridor_three_dogs.yaml
name: suite_three_dogs_corridor_vision_30
dogs:
  vision: 30.0
