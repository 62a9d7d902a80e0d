# A pen open on any side (issue 17): a free-standing pen in the field's centre, open at the
# top, its other three sides fenced. It overlaps every half of the field, so the sheep's
# region is given: the strip x in [70, 100], beside the pen and 7.5 from it, so that the
# flock must be brought round to the entrance. Otherwise the search its results
# were measured with: scenarios/search/one_dog_relative_features.yaml, shipped before racing and
# restarts (docs/results/search.md).
# The strombom: section is Strömbom's heuristic tuned for this pen (python -m evolution.study tune-strombom
# --episodes 500 --rounds 2: 0.2078 -> 0.4620 on its tuning episodes); evolution does not read it.
# changes: dogs.spawn.x, dogs.spawn.y, pen.entrance, pen.x, pen.y, sheep.spawn.x, strombom.cohesion, strombom.collect_distance, strombom.damping, strombom.drive_distance, strombom.entrance_depth, strombom.funnel, strombom.gain, strombom.slow_radius, strombom.slow_speed
extends: ../../search/one_dog_relative_features.yaml
name: pen_centre_open_up_one_dog
pen:
  x: 37.5
  y: 37.5
  entrance: top
sheep:
  spawn:
    x: [70.0, 100.0]
    y: [0.0, 100.0]
strombom:
  cohesion: 2.0
  drive_distance: 1.0
  collect_distance: 3.0
  slow_radius: 0.0
  slow_speed: 0.6
  gain: 0.02
  damping: 0.0
  entrance_depth: 7.5
  funnel: 0.6
