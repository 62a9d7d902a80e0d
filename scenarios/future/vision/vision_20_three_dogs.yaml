# Dogs that see only what is near (issue 17): each dog perceives the sheep within 20 of itself
# (dogs.vision, docs/world.md#vision), and may read whether it sees any and how many (the
# vision feature group). Otherwise the search its results were measured with:
# scenarios/search/three_dogs_relative_rank.yaml, shipped before the size limit (docs/results/search.md).
# The strombom: section is Strömbom's heuristic tuned for this vision radius (python -m evolution.study tune-strombom
# --episodes 500 --rounds 1: 0.4114 -> 0.5951 on its tuning episodes); evolution does not read it.
# changes: dogs.vision, features, strombom.cohesion, strombom.collect_distance, strombom.damping, strombom.drive_distance, strombom.entrance_depth, strombom.funnel, strombom.gain, strombom.slow_radius, strombom.slow_speed
extends: ../../search/three_dogs_relative_rank.yaml
name: vision_20_three_dogs
dogs:
  vision: 20.0
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point, rank, vision]
strombom:
  cohesion: 0.6
  drive_distance: 0.8
  collect_distance: 1.0
  slow_radius: 0.0
  slow_speed: 0.6
  gain: 0.075
  damping: 0.0
  entrance_depth: 2.5
  funnel: 0.3
