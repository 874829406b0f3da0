"""The observations, rewards and flags the Python environment returns are
the Rust environment's, as `gundamq observe` (the CLI, not the binding)
prints them, for the same scenario, seed and actions."""

import gymnasium
import numpy as np
import pytest

import gundamq  # noqa: F401

CASES = [
    ("maze", "grid", 0, [0, 0, 2, 2, 1]),
    ("crossing", "grid", 3, [0] * 30),
    ("crossing", "continuous", 1, [0, 1, 1, 0, 7, 0, 0, 2] * 4),
    ("random:0.15", "grid", 5, [1, 1, 0, 2, 1, 1, 3, 1]),
    ("dynamic-15", "continuous", 2, [1] * 25),
]


def fields_of(line):
    h, c, w, _ = line["shape"]
    frames = np.array(line["frames"], dtype=np.float32).reshape(h, c, w, w)
    vector = np.array(line["vector"], dtype=np.float32).reshape(h, 6)
    return {"window": frames[:, :3], "coarse": frames[:, 3:5], "velocity": vector[:, :3], "goal": vector[:, 3:]}


@pytest.mark.parametrize("scenario,mode,seed,actions", CASES)
def test_python_observations_equal_the_rust_ones(cli, scenario, mode, seed, actions):
    lines = cli.json_lines("observe", scenario, "--mode", mode, "--seed", str(seed), "--actions", ",".join(map(str, actions)))
    env = gymnasium.make("gundamq/Nav-v0", scenario=scenario, mode=mode)
    obs, info = env.reset(seed=seed)
    steps = [(obs, 0.0, False, False, info)]
    for a in actions[: len(lines) - 1]:
        steps.append(env.step(a))
    assert len(steps) == len(lines)
    for (obs, reward, terminated, truncated, info), line in zip(steps, lines):
        rust = fields_of(line)
        for k in rust:
            np.testing.assert_array_equal(obs[k], rust[k], err_msg=f"{k} at step {line['steps']}")
        assert reward == pytest.approx(line["reward"], abs=0, rel=0)
        assert (terminated, truncated) == (line["terminated"], line["truncated"])
        assert (info["reached"], info["collision"], info["steps"]) == (line["reached"], line["collision"], line["steps"])
        assert info["time"] == line["time"]
