# A pen open on any side (issue 17): a free-standing pen in the field's centre, open at the
# top, its other three sides fenced. It overlaps every half of the field, so the sheep's
# region is given: the strip x in [70, 100], beside the pen and 7.5 from it, so that the
# flock must be brought round to the entrance. Otherwise scenarios/one_dog.yaml (the shipped search).
# changes: dogs.spawn.x, dogs.spawn.y, pen.entrance, pen.x, pen.y, sheep.spawn.x
extends: ../../one_dog.yaml
name: pen_centre_open_up_one_dog
pen:
  x: 37.5
  y: 37.5
  entrance: top
sheep:
  spawn:
    x: [70.0, 100.0]
    y: [0.0, 100.0]
