# The shipped one-dog search (scenarios/one_dog.yaml) under parsimony that costs no fitness:
# tournaments whose ties in fitness go to the smaller program (lexicographic parsimony
# pressure), and the run's readable dog, readable.txt: the smallest program within one
# standard error of the best on the validation episodes, among the best's candidates, the
# run's size archive and their pruned forms (docs/world.md#search-options).
# changes: gp.selection, gp.readable
extends: ../one_dog.yaml
name: readable_one_dog
gp:
  selection: lexicographic
  readable: true
