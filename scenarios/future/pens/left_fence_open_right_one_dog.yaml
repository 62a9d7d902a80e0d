# A pen open on any side (issue 17): the pen against the middle of the left fence, open to
# the right, its top and bottom sides fenced. The sheep's default region is then the field's
# right half (docs/world.md#spawn). Otherwise the search its results
# were measured with: scenarios/search/one_dog_relative_features.yaml, shipped before racing and
# restarts (docs/results/search.md).
# The strombom: section is Strömbom's heuristic tuned for this pen (python -m evolution.study tune-strombom
# --episodes 500 --rounds 2: 0.4860 -> 0.6276 on its tuning episodes); evolution does not read it.
# changes: dogs.spawn.y, pen.entrance, pen.y, strombom.cohesion, strombom.collect_distance, strombom.damping, strombom.drive_distance, strombom.entrance_depth, strombom.funnel, strombom.gain, strombom.slow_radius, strombom.slow_speed
extends: ../../search/one_dog_relative_features.yaml
name: pen_left_fence_open_right_one_dog
pen:
  x: 0.0
  y: 37.5
  entrance: right
strombom:
  cohesion: 2.0
  drive_distance: 0.9
  collect_distance: 2.5
  slow_radius: 0.0
  slow_speed: 0.6
  gain: 0.5
  damping: 0.5
  entrance_depth: 10.0
  funnel: 0.4
