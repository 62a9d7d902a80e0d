# A search candidate for three dogs (issue 19): the three-dog search then shipped
# (three_dogs_relative_rank.yaml) with racing alone
# (each generation's 10 fittest measured on 40 more episodes), without the restarts that
# came too late in a run of 100 generations (three_dogs_race_restarts.yaml).
# changes: gp.race
extends: three_dogs_relative_rank.yaml
name: three_dogs_race
gp:
  race: 10
