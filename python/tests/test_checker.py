"""Gymnasium's own checker passes, with no warning, for every registered
environment in every mode and observation it takes."""

import warnings

import gymnasium
import pytest
from gymnasium.utils.env_checker import check_env

import gundamq  # noqa: F401  (registers the environments)

ENVS = [
    ("gundamq/Nav-v0", {"scenario": "maze", "mode": "grid"}),
    ("gundamq/Nav-v0", {"scenario": "maze", "mode": "continuous"}),
    ("gundamq/Nav-v0", {"scenario": "crossing", "mode": "grid"}),
    ("gundamq/Nav-v0", {"scenario": "crossing", "mode": "continuous"}),
    ("gundamq/Nav-v0", {"scenario": "random:0.15", "mode": "grid"}),
    ("gundamq/NavContinuous-v0", {"scenario": "maze"}),
    ("gundamq/NavContinuous-v0", {"scenario": "warehouse"}),
]
CASES = [(env_id, dict(kw, observation=obs)) for obs in ("grid", "lidar", "both") for env_id, kw in ENVS]


@pytest.mark.parametrize("env_id,kwargs", CASES, ids=[f"{e}-{k}" for e, k in CASES])
def test_check_env_passes_without_warnings(env_id, kwargs):
    env = gymnasium.make(env_id, **kwargs)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    assert [str(w.message) for w in caught] == []


def test_both_environments_are_registered():
    assert "gundamq/Nav-v0" in gymnasium.registry
    assert "gundamq/NavContinuous-v0" in gymnasium.registry


def test_the_readme_one_liner():
    env = gymnasium.make("gundamq/Nav-v0", scenario="maze")
    obs, info = env.reset(seed=0)
    assert sorted(obs) == ["coarse", "goal", "velocity", "window"]
    assert obs["window"].shape == (10, 3, 16, 16)
    assert obs["coarse"].shape == (10, 2, 16, 16)
    assert obs["velocity"].shape == obs["goal"].shape == (10, 3)
    assert all(v.dtype == "float32" for v in obs.values())
    assert info["seed"] == 0 and not info["reached"]
