# Dogs that see only what is near (issue 17): each dog perceives the sheep within 20 of itself
# (dogs.vision, docs/world.md#vision), and may read whether it sees any and how many (the
# vision feature group). Otherwise scenarios/three_dogs.yaml (the shipped search).
# changes: dogs.vision, features
extends: ../../three_dogs.yaml
name: vision_20_three_dogs
dogs:
  vision: 20.0
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point, rank, vision]
