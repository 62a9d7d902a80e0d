# The shipped one-dog search (../one_dog.yaml: racing, restarts and a size limit of 30 nodes,
# so that every program of the run is small enough to read) with the run's readable dog,
# readable.txt: the smallest program within one standard error of the best on the validation
# episodes, among the best's candidates, the run's size archive and their pruned forms
# (docs/world.md#search-options). Evolution is the shipped run's, bit for bit: the readable dog
# is chosen after it. Chosen on tuning seeds 8 and 9 and confirmed on seeds 0-7 as the candidate
# readable_one_dog_race_restarts, the same settings (its sweeps carry that name;
# docs/results/search.md#the-size-limit-with-racing-and-restarts-tuning-seeds-8-9).
# changes: gp.readable
extends: ../one_dog.yaml
name: readable_one_dog
gp:
  readable: true
