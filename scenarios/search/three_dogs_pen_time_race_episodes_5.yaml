# A search candidate for three dogs (issue 19): three_dogs_race_episodes_5.yaml (5 shared
# episodes a generation, its 10 fittest raced on 40 more) with ties in captured fraction broken by
# pen time (gp.tie_break) (docs/results/search.md#three-dogs-a-tie-break-racing-and-screening).
# changes: gp.tie_break
extends: three_dogs_race_episodes_5.yaml
name: three_dogs_pen_time_race_episodes_5
gp:
  tie_break: pen_time
