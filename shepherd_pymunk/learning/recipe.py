"""Train a stable-baselines3 PPO dog on the vector environment, save it, and measure it on
the episodes `evolution.evaluate` uses, through the same route as `--controller policy.zip`.

    python -m evolution.train_ppo scenarios/paper/one_dog.yaml --minutes 15 --out ppo-dog.zip
    python -m evolution.train_ppo scenarios/paper/one_dog.yaml --steps 5000000 --seed 2 --record ppo.rrd
    python -m evolution.train_ppo scenarios/paper/one_dog.yaml --warm-start simple-dog --minutes 10

The recipe (docs/environments.md#a-learned-dog-ppo): the shaped reward (potential-based, so
the task is unchanged) with the potential's dog term (weight --dog-weight, default
DOG_WEIGHT), normalised features, HYPERPARAMETERS below with the shaping's gamma equal to
PPO's (--gamma, default GAMMA); `--dog-weight 0 --gamma 0.99` is the recipe before them.
Training stops at --steps or --minutes, whichever comes first.
With --warm-start EXPERT (strombom, simple-dog, rand-dog or a program file) the policy is
first cloned from EXPERT's episodes (docs/environments.md#a-warm-start-behaviour-cloning:
--imitation-episodes of them, --imitation-epochs passes), within the same budget; --steps 0
measures the cloned policy alone.
Training episodes come from TRAINING_SEED + --seed, never the evaluation's (the scenario's
seed, stream 0, as `evolution.evaluate`); the policy acts deterministically when measured.
The last line is one JSON object: steps, minutes, CPU seconds and the measured fraction.
With --checkpoints DIR the policy is also saved every --checkpoint-steps steps (and once
cloned, at step 0) as DIR/steps-<n>.zip, with DIR/checkpoints.json listing each file's
steps and the training's wall and CPU seconds when it was saved: the points of
the learning study (`python -m evolution.study learning`).
"""

from __future__ import annotations

import argparse
from typing import Any

from .env import REWARDS

# The recipe's constants and the command's arguments, without stable-baselines3 (the command's
# help and its reference page need only the rl extra); training.py trains with them.

TRAINING_SEED = 20_140_719  # Strömbom et al.'s article number: any seed but the evaluation's
OBSERVATION = "normalised"
#: The discount of PPO and of the shaping: an episode is 500 steps, and pens are reached late
#: in it, so the horizon 1 / (1 - gamma) should exceed it (0.99's is 100 steps, and a sheep
#: penned at step 300 is worth 0.99^300 = 0.05 at the start); and each step's shaping term
#: carries (1 - gamma) |Phi(s')| whatever the dog does, a tenth of 0.99's at 0.999.
GAMMA = 0.999
#: The weight of the potential's dog term (each dog's distance to its steering point over
#: the field's diagonal): at full speed (3 a step) about 0.02 a step, against (1 - GAMMA) |Phi|
#: of about 0.001, so the dog is told at once to go behind the flock.
DOG_WEIGHT = 1.0
#: PPO's settings: SB3's defaults except rollout length and batch size, sized for 64 episodes
#: stepped together (16,384 steps an update, 8 minibatches of 2,048, 5 epochs).
HYPERPARAMETERS: dict[str, Any] = {
    "n_steps": 256,
    "batch_size": 2048,
    "n_epochs": 5,
    "gamma": GAMMA,
    "gae_lambda": 0.95,
    "learning_rate": 3e-4,
    "clip_range": 0.2,
    "ent_coef": 0.0,
    "policy_kwargs": {"net_arch": [64, 64]},
}
#: The warm start's sizes: 256 expert episodes (about 127,000 steps on the paper's one-dog
#: world, 8 s to record) and 30 passes over them (about 11 s); the actor's loss stops
#: falling by then.
IMITATION_EPISODES, IMITATION_EPOCHS = 256, 30
CHECKPOINTS = "checkpoints.json"


def build_parser() -> argparse.ArgumentParser:
    """The command's arguments (`python -m evolution.train_ppo`)."""
    summary, _, details = __doc__.strip().partition("\n\n")
    parser = argparse.ArgumentParser(
        prog="python -m evolution.train_ppo",
        description=" ".join(summary.split()),
        epilog=details,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("scenario", help="scenario YAML file to train on")
    parser.add_argument("--minutes", type=float, default=15.0, help="wall-time budget (default 15)")
    parser.add_argument(
        "--steps", type=int, default=5_000_000, help="step budget (default 5,000,000; 0 with --warm-start)"
    )
    parser.add_argument("--envs", type=int, default=64, help="episodes stepped together (default 64)")
    parser.add_argument("--reward", choices=REWARDS, default="shaped", help="default shaped")
    parser.add_argument("--gamma", type=float, default=GAMMA, help=f"PPO's and the shaping's (default {GAMMA})")
    parser.add_argument("--dog-weight", type=float, default=DOG_WEIGHT, help=f"default {DOG_WEIGHT}")
    parser.add_argument("--seed", type=int, default=0, help="training seed (PPO's and the episodes')")
    parser.add_argument(
        "--warm-start", metavar="EXPERT", help="clone EXPERT first: strombom, simple-dog, a program file"
    )
    parser.add_argument(
        "--imitation-episodes", type=int, default=IMITATION_EPISODES, help=f"default {IMITATION_EPISODES}"
    )
    parser.add_argument("--imitation-epochs", type=int, default=IMITATION_EPOCHS, help=f"default {IMITATION_EPOCHS}")
    parser.add_argument("--episodes", type=int, default=10_000, help="fresh episodes to measure on (default 10,000)")
    parser.add_argument("--record", metavar="FILE.rrd", help="also record 3 measured episodes for Rerun")
    parser.add_argument("--out", default="ppo-dog.zip", help="the policy file (default ppo-dog.zip)")
    parser.add_argument("--checkpoints", metavar="DIR", help="also save the policy along the way into DIR")
    parser.add_argument(
        "--checkpoint-steps", type=int, default=250_000, help="steps between checkpoints (default 250,000)"
    )
    return parser
