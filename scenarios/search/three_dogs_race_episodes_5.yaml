# A search candidate for three dogs (issue 19): three_dogs_episodes_5.yaml (the shipped three-dog
# search with 5 shared episodes a generation instead of 10, about the paper's cost) with the
# one-dog search's racing: each generation's 10 fittest programs measured on 40 more episodes
# (gp.race), so that selection tells apart the dogs that pen every sheep of the 5 episodes
# (docs/results/search.md#three-dogs-a-tie-break-racing-and-screening).
# changes: gp.race
extends: three_dogs_episodes_5.yaml
name: three_dogs_race_episodes_5
gp:
  race: 10
