# Dogs that see only what is near (issue 17): each dog perceives the sheep within 50 of itself
# (dogs.vision, docs/world.md#vision), and may read whether it sees any and how many (the
# vision feature group). Otherwise the search its results
# were measured with: scenarios/search/one_dog_relative_features.yaml, shipped before racing and
# restarts (docs/results/search.md).
# The strombom: section is Strömbom's heuristic tuned for this vision radius (python -m evolution.study tune-strombom
# --episodes 500 --rounds 1: 0.5952 -> 0.8634 on its tuning episodes); evolution does not read it.
# changes: dogs.vision, features, strombom.cohesion, strombom.collect_distance, strombom.damping, strombom.drive_distance, strombom.entrance_depth, strombom.funnel, strombom.gain, strombom.slow_radius, strombom.slow_speed
extends: ../../search/one_dog_relative_features.yaml
name: vision_50_one_dog
dogs:
  vision: 50.0
features: [position, nearest_free_sheep, centre_of_mass, steering_point, vision]
strombom:
  cohesion: 2.0
  drive_distance: 0.8
  collect_distance: 2.0
  slow_radius: 0.0
  slow_speed: 0.6
  gain: 0.5
  damping: 0.5
  entrance_depth: 10.0
  funnel: 0.4
