# The one-dog generalist started from a Strömbom tuned on its own draws
# (docs/results/generalisation.md#a-start-tuned-on-the-draws): the one-dog generalist started
# from Strömbom (one_dog_seeded.yaml), but the strombom group its dog reads, and the first
# program that steers at it, follow Strömbom with the parameters tuned on this scenario's drawn
# worlds instead of those tuned for the paper's world:
#     python -m evolution.study tune-strombom scenarios/general/one_dog.yaml --episodes 500 --rounds 3
# on tuning episodes that no report measures on (0.394 -> 0.603 there). They suit one dog
# among flocks of 10 to 50: a wider flock before it collects, a closer drive, a softer pull.
# The section lists every value the search gave, slow_speed and entrance_depth among them,
# though those two are the one-dog values a scenario gets without them.
# changes: gp.initial_programs, strombom.cohesion, strombom.collect_distance, strombom.damping, strombom.drive_distance, strombom.entrance_depth, strombom.funnel, strombom.gain, strombom.slow_radius, strombom.slow_speed
extends: one_dog_seeded.yaml
name: general_one_dog_seeded_tuned
strombom:
  cohesion: 2.5
  drive_distance: 0.6
  collect_distance: 2.5
  slow_radius: 0.0
  slow_speed: 0.6
  gain: 0.02
  damping: 0.05
  entrance_depth: 10.0
  funnel: 0.3
gp:
  initial_programs:
    - pair(mul(sub(stb_x, dog_x), 0.02), mul(sub(stb_y, dog_y), 0.02))
