# Dogs that see only what is near (issue 17): each dog perceives the sheep within 50 of itself
# (dogs.vision, docs/world.md#vision), and may read whether it sees any and how many (the
# vision feature group). Otherwise scenarios/one_dog.yaml (the shipped search).
# changes: dogs.vision, features
extends: ../../one_dog.yaml
name: vision_50_one_dog
dogs:
  vision: 50.0
features: [position, nearest_free_sheep, centre_of_mass, steering_point, vision]
