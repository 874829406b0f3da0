"""Bad arguments raise ValueError or Gymnasium's error types with clear
messages; none crashes the interpreter."""

import gymnasium
import numpy as np
import pytest

import gundamq
from gundamq.vector import NavVectorEnv


def test_unknown_scenario():
    with pytest.raises(ValueError, match="neither a file nor a shipped world"):
        gymnasium.make("gundamq/Nav-v0", scenario="atlantis")


def test_bad_random_map_side():
    with pytest.raises(ValueError, match="SIDE must be a whole number"):
        gymnasium.make("gundamq/Nav-v0", scenario="random:0.1:2")


def test_bad_density():
    with pytest.raises(ValueError, match=r"density must be in \[0, 0.5\)"):
        gymnasium.make("gundamq/Nav-v0", scenario="random:0.9")


def test_broken_scenario_file_names_the_file(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text("[world]\nsize = [10.0, -5.0]\nresolution = 0.25\n")
    with pytest.raises(ValueError, match="bad.toml"):
        gymnasium.make("gundamq/Nav-v0", scenario=str(f))


def test_bad_mode_and_render_mode():
    with pytest.raises(ValueError, match="mode must be 'grid' or 'continuous'"):
        gymnasium.make("gundamq/Nav-v0", mode="hover")
    # Gymnasium warns of the unknown mode before the environment refuses it.
    with pytest.warns(UserWarning, match="hologram"), pytest.raises(ValueError, match="render_mode"):
        gymnasium.make("gundamq/Nav-v0", render_mode="hologram")
    with pytest.raises(ValueError, match="mode must be 'continuous'"):
        gymnasium.make("gundamq/NavContinuous-v0", mode="grid")


def test_bad_robot():
    with pytest.raises(ValueError, match="neither a URDF file nor a shipped robot"):
        gymnasium.make("gundamq/Nav-v0", robot="r2d2")


@pytest.mark.parametrize("action", [8, -1, 2.5, "north", None, [1, 2]])
def test_discrete_actions_out_of_range(action):
    env = gymnasium.make("gundamq/Nav-v0", scenario="empty").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(action)
    # The environment is still usable.
    env.step(np.int64(2))


@pytest.mark.parametrize("action", [[2.0, 0.0], [0.0, -1.5], [np.nan, 0.0], [np.inf, 0.0], [0.1], 3])
def test_box_actions_out_of_range(action):
    env = gymnasium.make("gundamq/NavContinuous-v0", scenario="empty").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(np.asarray(action, dtype=np.float64))


def test_step_before_reset_and_after_the_end():
    env = gymnasium.make("gundamq/Nav-v0", scenario="maze").unwrapped
    with pytest.raises(gymnasium.error.ResetNeeded):
        env.step(0)
    env.reset(seed=0)
    terminated = False
    for _ in range(5):
        _, _, terminated, _, info = env.step(3)  # north-west, into the wall
        if terminated:
            break
    assert terminated and info["collision"]
    with pytest.raises(gymnasium.error.ResetNeeded):
        env.step(0)


def test_bad_max_episode_steps():
    with pytest.raises(ValueError, match="max_episode_steps"):
        gundamq.NavEnv(max_episode_steps=0)
    with pytest.raises(ValueError, match="max_episode_steps"):
        NavVectorEnv(2, max_episode_steps=2.5)


def test_bad_seeds_and_options():
    env = gymnasium.make("gundamq/Nav-v0").unwrapped
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=-1)
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=1.5)
    with pytest.raises(ValueError, match="options"):
        env.reset(options={"start": (1, 1)})


def test_vector_env_errors():
    with pytest.raises(ValueError, match="num_envs"):
        NavVectorEnv(0)
    env = NavVectorEnv(2, scenario="empty")
    with pytest.raises(gymnasium.error.ResetNeeded):
        env.step([0, 0])
    env.reset(seed=0)
    with pytest.raises(ValueError, match="actions"):
        env.step([0, 0, 0])
    with pytest.raises(ValueError, match="actions"):
        env.step([0, 9])
    with pytest.raises(ValueError, match="seeds"):
        env.reset(seed=[1, 2, 3])
    with pytest.raises(ValueError, match="continuous"):
        NavVectorEnv(2, mode="grid", continuous_actions=True)


def test_plan_and_compare_errors():
    with pytest.raises(ValueError, match="unknown algorithm"):
        gundamq.plan("maze", algo="teleport")
    with pytest.raises(ValueError, match="connectivity"):
        gundamq.plan("maze", connectivity=6)
    with pytest.raises(ValueError, match="start"):
        gundamq.plan(np.zeros((4, 4)))
    with pytest.raises(ValueError, match="2-D"):
        gundamq.plan(np.zeros(4), (0, 0), (3, 0))
    with pytest.raises(ValueError, match="outside|out of"):
        gundamq.plan(np.zeros((4, 4)), (0, 0), (9, 9))
    with pytest.raises(OSError, match="no_such.map"):
        gundamq.plan("no_such.map")
    with pytest.raises(ValueError, match="seeds"):
        gundamq.compare("maze", ["astar"], ["grid"], 0)
    with pytest.raises(ValueError, match="unknown mode"):
        gundamq.compare("maze", ["astar"], ["hover"], 1)
    with pytest.raises(ValueError, match="follower|pure-pursuit"):
        gundamq.compare("maze", ["astar"], ["continuous"], 1, follower="magnet")
