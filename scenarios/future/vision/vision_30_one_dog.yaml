# Dogs that see only what is near (issue 17): each dog perceives the sheep within 30 of itself
# (dogs.vision, docs/world.md#vision), and may read whether it sees any and how many (the
# vision feature group). Otherwise scenarios/paper/one_dog.yaml.
# changes: dogs.vision, features
extends: ../../paper/one_dog.yaml
name: vision_30_one_dog
dogs:
  vision: 30.0
features: [position, nearest_free_sheep, vision]
