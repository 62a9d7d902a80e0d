# The one-dog generalist (issue 37, docs/results/generalisation.md): the shipped one-dog
# search (../one_dog.yaml) evolved across worlds drawn per episode, none of them a suite
# world exactly (scenarios/suite/one_dog/):
# - the pen, one of ten placements (docs/world.md#placements) that the suite does not use:
#   corners open to the other side, pens off the middle of each fence, two free-standing;
# - the flock, 10 to 50 sheep (docs/world.md#flock-size);
# - the dog's sight, a radius from 15 to 150, the field's diagonal and more (docs/world.md#vision).
# The dog reads every point in the pen's frame (docs/world.md#pen-frame), so that one dog
# serves a pen on any side, and a memory of where it last saw the flock, for when it sees
# nothing (docs/world.md#memory); the vision group tells it whether and how many it sees.
# changes: dogs.spawn, dogs.vision, feature_frame, features, pen.placements, sheep.count, sheep.spawn
extends: ../one_dog.yaml
name: general_one_dog
pen:
  placements:
    - {x: 0.0, y: 0.0, entrance: right}
    - {x: 0.0, y: 75.0, entrance: top}
    - {x: 75.0, y: 75.0, entrance: left}
    - {x: 75.0, y: 0.0, entrance: bottom}
    - {x: 30.0, y: 0.0, entrance: bottom}
    - {x: 45.0, y: 75.0, entrance: top}
    - {x: 0.0, y: 45.0, entrance: right}
    - {x: 75.0, y: 30.0, entrance: left}
    - {x: 28.0, y: 50.0, entrance: top}
    - {x: 50.0, y: 25.0, entrance: bottom}
sheep:
  count: [10, 50]
dogs:
  vision: [15.0, 150.0]
feature_frame: pen
features: [position, nearest_free_sheep, centre_of_mass, steering_point, vision, memory]
