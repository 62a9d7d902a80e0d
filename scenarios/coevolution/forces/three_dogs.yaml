# Coevolution, three dogs against sheep whose force coefficients evolve
# (docs/results/coevolution.md#sheep-that-evolve-their-coefficients): the three dogs started
# from Strömbom (../seeded/three_dogs.yaml), but each sheep individual is the five
# coefficients of the sheep's own forces, clustering (F_a, F_r, d_s) and dog avoidance (F_d,
# d_d), each within half of the paper's either way (coevolution.sheep_genome: forces,
# docs/world.md#sheep-coefficients), instead of a capped force added to the paper's. This is
# issue 18's fallback: against sheep programs the seeded dogs win the game in most
# generations. The sheep still know nothing of the pen (no force of theirs reads it), and the
# pen is drawn per episode. Chosen on seeds 4 and 5, which the study does not report:
# - every dog also meets the paper's sheep each generation (coevolution.paper_sheep), so that
#   it keeps the flock the world began with while it adapts to the evolved ones;
# - a tenth of the sheep's offspring are drawn fresh each generation
#   (coevolution.sheep_immigrants), so that sheep converged on an escape the dogs have closed
#   meet others.
# changes: coevolution.sheep_genome, coevolution.paper_sheep, coevolution.sheep_immigrants
extends: ../seeded/three_dogs.yaml
name: coevolution_three_dogs_forces
coevolution:
  sheep_genome: forces
  paper_sheep: true
  sheep_immigrants: 0.1
