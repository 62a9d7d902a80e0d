# A cost attempt for issue 38 (not shipped): the shipped coevolution one-dog scenario with the
# shipped one-dog run's size limit, 30 nodes for dogs and sheep programs alike, initial trees
# of depth 3: a sheep program runs once per sheep per step, so its size is most of a run's cost.
# changes: gp.max_size, gp.ramp_depth
extends: ../../../../../scenarios/coevolution/one_dog.yaml
name: coevolution_one_dog_size_30
gp:
  max_size: 30
  ramp_depth: 3
