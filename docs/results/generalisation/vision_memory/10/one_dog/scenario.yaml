name: vision_10_one_dog_memory
seed: 0
engine: kernel
episodes: 10
field:
  width: 100.0
  height: 100.0
pen:
  x: 0.0
  y: 0.0
  size: 25.0
  entrance: bottom
  placements: null
sheep:
  count: 20
  v_max: 1.0
  spawn:
    x:
    - 50.0
    - 100.0
    y:
    - 0.0
    - 100.0
dogs:
  count: 1
  v_max: 3.0
  spawn:
    x:
    - 0.0
    - 25.0
    y:
    - 0.0
    - 25.0
  vision: 10.0
forces:
  F_a: 0.1
  F_r: 0.05
  F_d: 5.0
  F_f: 1.0
  d_s: 20.0
  d_d: 30.0
  d_f: 5.0
sheep_program:
  max_force: 0.5
  frame: relative
  senses: null
simulation:
  dt: 1.0
  steps: 500
  fence_jitter: 0.2
features:
- position
- nearest_free_sheep
- centre_of_mass
- steering_point
- vision
- memory
steering_distance: 10.0
steering_anchor: entrance
centre_of_mass_over: free
feature_frame: relative
pymunk:
  substeps: 5
  fence_radius: 0.7
  agent_radius: 0.1
strombom:
  spacing: null
  cohesion: 1.1
  drive_distance: 0.7
  collect_distance: 2.0
  slow_radius: 0.0
  slow_speed: 0.6
  gain: 0.5
  damping: 0.25
  entrance_depth: 15.0
  funnel: 0.3
  detour: null
gp:
  population: 250
  generations: 220
  p_mutation: 0.05
  ramp_depth: 5
  max_depth: 10
  grow_leaf_probability: 0.5
  functions:
  - add
  - sub
  - mul
  - div
  - neg
  - qif
  constant_sigma: 10.0
  tournament_size: 7
  elites: 1
  hall_of_fame: 10
  final_episodes: 10000
  validation_episodes: 1000
  shared_episodes: true
  selection: tournament
  parsimony_size: 1.4
  p_constant_mutation: 0.0
  islands: 1
  migration_interval: 10
  migrants: 5
  readable: false
  race: 0
  race_episodes: 40
  restart_after: 0
  stop_after: 0
  stop_episodes: 200
  stop_min_delta: 0.0
  tie_break: none
  screen_episodes: 0
  screen_share: 0.25
  max_size: null
parallel:
  backend: local
  address: null
recording:
  every: 10
  best_episodes: 3
coevolution: null
fences: []
obstacles: []
path_margin: 2.0
