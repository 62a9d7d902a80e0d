# A pen open on any side (issue 17): the pen against the middle of the top fence, open at the
# bottom, its left and right sides fenced. The sheep's default region is then the field's
# bottom half (docs/world.md#spawn). Otherwise the search its results
# were measured with: scenarios/search/one_dog_relative_features.yaml, shipped before racing and
# restarts (docs/results/search.md).
# The strombom: section is Strömbom's heuristic tuned for this pen (python -m evolution.study tune-strombom
# --episodes 500 --rounds 2: 0.4898 -> 0.6498 on its tuning episodes); evolution does not read it.
# changes: dogs.spawn.x, pen.x, sheep.spawn.x, sheep.spawn.y, strombom.cohesion, strombom.collect_distance, strombom.damping, strombom.drive_distance, strombom.entrance_depth, strombom.funnel, strombom.gain, strombom.slow_radius, strombom.slow_speed
extends: ../../search/one_dog_relative_features.yaml
name: pen_top_fence_open_down_one_dog
pen:
  x: 37.5
  y: 0.0
strombom:
  cohesion: 2.0
  drive_distance: 0.85
  collect_distance: 2.0
  slow_radius: 0.0
  slow_speed: 0.6
  gain: 0.5
  damping: 0.5
  entrance_depth: 5.0
  funnel: 0.4
