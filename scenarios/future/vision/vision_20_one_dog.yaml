# Dogs that see only what is near (issue 17): each dog perceives the sheep within 20 of itself
# (dogs.vision, docs/world.md#vision), and may read whether it sees any and how many (the
# vision feature group). Otherwise the search its results
# were measured with: scenarios/search/one_dog_relative_features.yaml, shipped before racing and
# restarts (docs/results/search.md).
# The strombom: section is Strömbom's heuristic tuned for this vision radius (python -m evolution.study tune-strombom
# --episodes 500 --rounds 1: 0.0720 -> 0.5242 on its tuning episodes); evolution does not read it.
# changes: dogs.vision, features, strombom.cohesion, strombom.collect_distance, strombom.damping, strombom.drive_distance, strombom.entrance_depth, strombom.funnel, strombom.gain, strombom.slow_radius, strombom.slow_speed
extends: ../../search/one_dog_relative_features.yaml
name: vision_20_one_dog
dogs:
  vision: 20.0
features: [position, nearest_free_sheep, centre_of_mass, steering_point, vision]
strombom:
  cohesion: 1.1
  drive_distance: 1.4
  collect_distance: 2.0
  slow_radius: 0.0
  slow_speed: 0.6
  gain: 0.1
  damping: 0.5
  entrance_depth: 5.0
  funnel: 0.3
