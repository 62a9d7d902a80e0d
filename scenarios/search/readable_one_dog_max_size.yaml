# A readable-dog candidate for one dog (issue 19): the shipped one-dog search with a size
# limit of 30 nodes instead of lexicographic tournaments, so that no program, the best
# included, is larger than the readable target; initial trees of depth 3, which mostly fit.
# changes: gp.max_size, gp.ramp_depth, gp.readable
extends: ../one_dog.yaml
name: readable_one_dog_max_size
gp:
  max_size: 30
  ramp_depth: 3
  readable: true
