# A world of the one dog suite (docs/results/generalisation.md): the corridor world (fences that lead to the pen), dogs that see 30.
# Otherwise ../../obstacles/corridor_one_dog.yaml as shipped; Strömbom keeps the schema's parameters (the one rule).
# changes: dogs.vision
extends: ../../obstacles/corridor_one_dog.yaml
name: suite_one_dog_corridor_vision_30
dogs:
  vision: 30.0
