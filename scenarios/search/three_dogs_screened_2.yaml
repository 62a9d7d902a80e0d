# A search candidate for three dogs (issue 19): the shipped three-dog search (../three_dogs.yaml:
# three_dogs_size_100.yaml for 200 generations, 10 shared episodes a generation) with screening
# (gp.screen_episodes, gp.screen_share): every program meets the first 2 of a generation's
# starts, and only the fittest quarter on them (with those tied with the last) all 10, so that
# selection among the fittest sees as many episodes as before while the rest, whose episodes run
# longest, meet 2 (docs/results/search.md#three-dogs-a-tie-break-racing-and-screening).
# changes: gp.generations, gp.screen_episodes
extends: three_dogs_size_100.yaml
name: three_dogs_screened_2
gp:
  generations: 200
  screen_episodes: 2
