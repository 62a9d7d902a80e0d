"""A learned policy as a controller (`--controller policy.zip`): saved, loaded by the
commands, run on the batch engine with one batched forward pass a step, and measured as
stepping the environment with that policy measures it. Needs the rl-train extra."""

from __future__ import annotations

import json
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from helpers import SCENARIOS, python_output

pytest.importorskip("stable_baselines3")

from stable_baselines3 import PPO  # the saved policies' model, built here (tests/test_layering.py's DIRECT)

from evolution import evaluate, render, replay
from shepherd_pymunk.controllers.kinds import LEARNED_POLICY, ControllerBatch, ControllerError
from shepherd_pymunk.controllers.loading import load_controller, sheep_program_from_text
from shepherd_pymunk.engines.simulate import run_episodes, simulate
from shepherd_pymunk.inputs.reading import POLICY_METADATA
from shepherd_pymunk.learning.policy import METADATA, PolicyError, load_policy, policy_input, save_policy
from shepherd_pymunk.learning.sb3 import HerdingSB3VecEnv
from shepherd_pymunk.scenario.loading import load_scenario

EPISODES = 12


@pytest.fixture(scope="module")
def policy_file(tmp_path_factory: pytest.TempPathFactory) -> tuple:
    """A small PPO policy, trained for 2,048 steps on a short one-dog world, saved."""
    scenario = load_scenario(SCENARIOS / "one_dog.yaml").with_overrides(**{"simulation.steps": 120})
    envs = HerdingSB3VecEnv(scenario, 8, seed=99, reward="shaped")
    model = PPO("MlpPolicy", envs, n_steps=256, batch_size=512, n_epochs=2, seed=1, device="cpu")
    model.learn(total_timesteps=2048)
    folder = tmp_path_factory.mktemp("policy")
    path = save_policy(model, folder / "dog.zip", scenario, "normalised")
    scenario_file = folder / "short.yaml"
    scenario_file.write_text(f"extends: {SCENARIOS / 'one_dog.yaml'}\nsimulation:\n  steps: 120\n", encoding="utf-8")
    return scenario, model, path, scenario_file


def stepped_captured(scenario, model, episodes: int, seed: int) -> list[int]:
    """Each episode's captured count, stepping the vector environment with the policy's
    deterministic actions on all episodes' observations (episode e in sub-environment e)."""
    envs = HerdingSB3VecEnv(scenario, episodes, seed=seed)
    observation = envs.reset()
    captured = np.full(episodes, -1)
    while (captured < 0).any():
        actions, _ = model.predict(observation, deterministic=True)
        observation, _, dones, infos = envs.step(actions)
        for e in np.flatnonzero(dones & (captured < 0)):
            captured[e] = infos[e]["captured"]
    return captured.tolist()


def evaluate_command(*arguments: object) -> subprocess.CompletedProcess:
    """`python -m evolution.evaluate arguments...`, run to its end."""
    command = [sys.executable, "-m", "evolution.evaluate", *map(str, arguments)]
    return subprocess.run(command, capture_output=True, text=True)


def test_evaluate_with_a_policy_gives_the_environment_s_captured_counts(policy_file, capsys) -> None:
    scenario, model, path, scenario_file = policy_file
    expected = stepped_captured(scenario, model, EPISODES, seed=7)
    policy = load_controller(str(path), scenario)
    assert policy.kind == LEARNED_POLICY
    assert run_episodes(scenario, policy, EPISODES, seed=7).captured.tolist() == expected
    evaluate.main([str(scenario_file), "--controller", str(path), "--episodes", str(EPISODES), "--seed", "7", "--json"])
    report = json.loads(capsys.readouterr().out)
    assert report["mean"] == pytest.approx(np.mean(expected) / scenario.sheep.count, abs=1e-12)


def test_a_policy_s_trajectories_replay_and_render(policy_file, tmp_path, capsys) -> None:
    scenario, _, path, scenario_file = policy_file
    results = run_episodes(scenario, load_policy(path, scenario), 2, seed=3, trajectories=True)
    assert results.trajectories.sheep.shape == (2, scenario.simulation.steps + 1, scenario.sheep.count, 2)
    assert results.captured.tolist() == run_episodes(scenario, load_policy(path, scenario), 2, seed=3).captured.tolist()
    assert (
        replay.main(
            [str(scenario_file), "--controller", str(path), "--episodes", "2", "--out", str(tmp_path / "p.rrd")]
        )
        == 0
    )
    assert render.main([str(scenario_file), "--controller", str(path), "--out", str(tmp_path / "p.png")]) == 0
    assert (tmp_path / "p.rrd").stat().st_size > 0 and (tmp_path / "p.png").stat().st_size > 0


def test_the_policy_reads_what_the_adapter_gives_it(policy_file) -> None:
    scenario, _, path, _ = policy_file
    policy = load_policy(path, scenario)
    envs = HerdingSB3VecEnv(scenario, 3, seed=1)
    observation = envs.vector.reset(seed=1)[0]
    assert np.array_equal(envs.policy_input(observation), policy_input(observation))
    assert policy.forces(observation).shape == (3, 1, 2)


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["--engine", "pymunk"], "a learned policy runs on the kernel engine's rules only"),
        (["--controller", "missing.zip"], "missing.zip: cannot read the policy"),
    ],
)
def test_bad_policy_arguments_exit_2_with_one_line(policy_file, arguments: list, message: str) -> None:
    _, _, path, scenario_file = policy_file
    command = [
        sys.executable,
        "-m",
        "evolution.evaluate",
        str(scenario_file),
        "--controller",
        str(path),
        "--episodes",
        "2",
    ]
    result = subprocess.run(command + arguments, capture_output=True, text=True)
    assert result.returncode == 2 and message in result.stderr and len(result.stderr.splitlines()) == 1


def test_the_engines_refuse_a_policy_where_it_cannot_run(policy_file) -> None:
    scenario, _, path, _ = policy_file
    policy = load_policy(path, scenario)
    seeds = np.arange(2, dtype=np.uint64)
    with pytest.raises(ControllerError, match="runs alone"):
        simulate(scenario, [policy, load_controller("strombom", scenario)], np.array([0, 1]), seeds)
    with pytest.raises(ControllerError, match="against the paper's sheep only"):
        run_episodes(scenario, policy, 2, sheep=sheep_program_from_text("pair(0.0, 0.0)", scenario))
    with pytest.raises(ControllerError, match="no compiled code"):
        ControllerBatch.of([policy])


def test_a_policy_of_other_features_is_refused(policy_file) -> None:
    _, _, path, _ = policy_file
    command = [
        sys.executable,
        "-m",
        "evolution.evaluate",
        str(SCENARIOS / "three_dogs.yaml"),
        "--controller",
        str(path),
    ]
    result = subprocess.run(command, capture_output=True, text=True)
    assert result.returncode == 2 and "trained on 1 dog(s)" in result.stderr


def test_without_the_extra_one_line_names_it(policy_file) -> None:
    _, _, path, scenario_file = policy_file
    code = (
        "import sys; sys.modules['stable_baselines3'] = None; from evolution.cli import run_command; "
        "from evolution.evaluate import main; run_command(main)"
    )
    result = subprocess.run(
        [sys.executable, "-c", code, str(scenario_file), "--controller", str(path)], capture_output=True, text=True
    )
    assert result.returncode == 2 and "rl-train extra" in result.stderr and len(result.stderr.splitlines()) == 1


def test_the_package_and_the_commands_import_neither_torch_nor_stable_baselines3() -> None:
    code = (
        "import sys, shepherd_pymunk, evolution.evaluate, evolution.replay, evolution.render; "
        "print(sorted(m for m in ('torch', 'stable_baselines3') if m in sys.modules))"
    )
    assert python_output(code) == "[]\n"


def test_explain_refuses_a_policy_in_one_line(policy_file, tmp_path) -> None:
    _, _, path, scenario_file = policy_file
    command = [sys.executable, "-m", "evolution.explain", str(scenario_file), "--controller", str(path)]
    result = subprocess.run([*command, "--out", str(tmp_path / "x")], capture_output=True, text=True)
    assert result.returncode == 2 and "a learned policy controller, not a program tree" in result.stderr


#: The metadata save_policy writes for a one-dog scenario.
GOOD_METADATA = {
    "algorithm": "PPO",
    "observation": "normalised",
    "scenario": "one_dog",
    "dogs": 1,
    "features": ["dog_x", "dog_y", "nfs_x", "nfs_y"],
    "feature_frame": "absolute",
}


def archive_with(folder: Path, metadata: bytes) -> Path:
    """A zip archive holding `metadata` as its shepherd.json (and nothing else)."""
    path = folder / "policy.zip"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr(METADATA, metadata)
    return path


@pytest.mark.parametrize(
    ("metadata", "message"),
    [
        ([1, 2], "shepherd.json: must be a JSON object of the policy's fields (got an array)"),
        ("PPO", "must be a JSON object of the policy's fields (got a string)"),
        (None, "must be a JSON object of the policy's fields (got null)"),
        ({**GOOD_METADATA, "dogs": "1"}, "'dogs' must be an integer (got '1')"),
        ({**GOOD_METADATA, "dogs": True}, "'dogs' must be an integer (got True)"),
        ({**GOOD_METADATA, "features": "dog_x"}, "'features' must be a list (got 'dog_x')"),
        ({**GOOD_METADATA, "features": [1, 2]}, "'features' must be a list of feature names"),
        ({**GOOD_METADATA, "algorithm": 3}, "'algorithm' must be a string (got 3)"),
        ({**GOOD_METADATA, "observation": "pixels"}, "'observation' must be one of features, normalised, state"),
        ({key: value for key, value in GOOD_METADATA.items() if key != "observation"}, "has no 'observation'"),
        ({}, "has no 'algorithm'"),
    ],
)
def test_a_policy_with_malformed_metadata_is_refused_in_one_line(metadata, message: str, tmp_path: Path) -> None:
    path = archive_with(tmp_path, json.dumps(metadata).encode())
    with pytest.raises(PolicyError) as error:
        load_policy(path, load_scenario(SCENARIOS / "one_dog.yaml"))
    assert str(error.value).startswith(f"{path}: ") and message in str(error.value) and "\n" not in str(error.value)


@pytest.mark.parametrize(
    ("metadata", "message"),
    [
        (b"{not json", "cannot read the policy (not a policy saved by save_policy)"),
        (b"[" * 100_000 + b"]" * 100_000, "cannot read the policy (not a policy saved by save_policy)"),
        (b"\xff\xfe{}", "shepherd.json: not UTF-8 text"),
        (b" " * (POLICY_METADATA.limit + 1), f"shepherd.json: larger than {POLICY_METADATA.limit:,} bytes"),
    ],
)
def test_policy_metadata_that_is_not_json_text_or_too_large_is_refused(metadata: bytes, message: str, tmp_path) -> None:
    path = archive_with(tmp_path, metadata)
    with pytest.raises(PolicyError, match=f"^{path}: .*") as error:
        load_policy(path, load_scenario(SCENARIOS / "one_dog.yaml"))
    assert message in str(error.value)


def test_a_policy_that_is_no_archive_is_refused_without_reading_it(tmp_path: Path) -> None:
    scenario = load_scenario(SCENARIOS / "one_dog.yaml")
    no_zip = tmp_path / "text.zip"
    no_zip.write_text("not an archive", encoding="utf-8")
    (tmp_path / "folder.zip").mkdir()
    for path, reason in (
        (no_zip, "not a policy saved by save_policy"),
        (tmp_path / "folder.zip", "a folder"),
        ("/dev/zero", "not a regular file"),
    ):
        with pytest.raises(PolicyError, match=f"{path}: cannot read the policy") as error:
            load_policy(path, scenario)
        assert reason in str(error.value)


def test_evaluate_refuses_malformed_policy_metadata_with_exit_2(tmp_path: Path) -> None:
    path = archive_with(tmp_path, json.dumps({**GOOD_METADATA, "dogs": [1]}).encode())
    result = evaluate_command(SCENARIOS / "one_dog.yaml", "--controller", path, "--episodes", "2")
    assert (
        result.returncode == 2 and "'dogs' must be an integer" in result.stderr and len(result.stderr.splitlines()) == 1
    )
