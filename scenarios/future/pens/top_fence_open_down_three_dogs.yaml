# A pen open on any side (issue 17): the pen against the middle of the top fence, open at the
# bottom, its left and right sides fenced. The sheep's default region is then the field's
# bottom half (docs/world.md#spawn). Otherwise the search its results were measured with:
# scenarios/search/three_dogs_relative_rank.yaml, shipped before the size limit (docs/results/search.md).
# The strombom: section is Strömbom's heuristic tuned for this pen (python -m evolution.study tune-strombom
# --episodes 500 --rounds 2: 0.8982 -> 0.9892 on its tuning episodes); evolution does not read it.
# changes: dogs.spawn.x, pen.x, sheep.spawn.x, sheep.spawn.y, strombom.cohesion, strombom.collect_distance, strombom.damping, strombom.drive_distance, strombom.entrance_depth, strombom.funnel, strombom.gain, strombom.slow_radius, strombom.slow_speed
extends: ../../search/three_dogs_relative_rank.yaml
name: pen_top_fence_open_down_three_dogs
pen:
  x: 37.5
  y: 0.0
strombom:
  cohesion: 2.5
  drive_distance: 1.4
  collect_distance: 0.5
  slow_radius: 0.0
  slow_speed: 0.6
  gain: 0.03
  damping: 0.0
  entrance_depth: 5.0
  funnel: 0.3
