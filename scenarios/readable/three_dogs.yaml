# The shipped three-dog search (scenarios/three_dogs.yaml) under parsimony that costs no fitness:
# tournaments whose ties in fitness go to the smaller program (lexicographic parsimony
# pressure), and the run's readable dog, readable.txt: the smallest program within one
# standard error of the best on the validation episodes, among the best's candidates, the
# run's size archive and their pruned forms (docs/world.md#search-options).
# changes: gp.selection, gp.readable
extends: ../three_dogs.yaml
name: readable_three_dogs
gp:
  selection: lexicographic
  readable: true
