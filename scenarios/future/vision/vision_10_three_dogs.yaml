# Dogs that see only what is near (issue 17): each dog perceives the sheep within 10 of itself
# (dogs.vision, docs/world.md#vision), and may read whether it sees any and how many (the
# vision feature group). Otherwise the search its results were measured with:
# scenarios/search/three_dogs_relative_rank.yaml, shipped before the size limit (docs/results/search.md).
# The strombom: section is Strömbom's heuristic tuned for this vision radius (python -m evolution.study tune-strombom
# --episodes 500 --rounds 1: 0.0151 -> 0.2617 on its tuning episodes); evolution does not read it.
# changes: dogs.vision, features, strombom.cohesion, strombom.collect_distance, strombom.damping, strombom.drive_distance, strombom.entrance_depth, strombom.funnel, strombom.gain, strombom.slow_radius, strombom.slow_speed
extends: ../../search/three_dogs_relative_rank.yaml
name: vision_10_three_dogs
dogs:
  vision: 10.0
features: [position, other_dogs, nearest_free_sheep, centre_of_mass, steering_point, rank, vision]
strombom:
  cohesion: 1.5
  drive_distance: 1.4
  collect_distance: 2.0
  slow_radius: 1.0
  slow_speed: 0.3
  gain: 0.1
  damping: 0.0
  entrance_depth: 5.0
  funnel: 0.3
