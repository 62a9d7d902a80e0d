# The first readable one-dog search (issue 19), before the size limit replaced it in
# scenarios/readable/one_dog.yaml: the one-dog search of one_dog_relative_features.yaml with
# tournaments whose ties in fitness go to the smaller program (lexicographic parsimony
# pressure), and the run's readable dog (docs/results/search.md#readable-dogs-a-first-measurement-on-tuning-seeds).
# changes: gp.selection, gp.readable
extends: one_dog_relative_features.yaml
name: readable_one_dog_lexicographic
gp:
  selection: lexicographic
  readable: true
