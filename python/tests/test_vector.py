"""NavVectorEnv equals N single environments stepped in turn by
Gymnasium's own SyncVectorEnv (next-step autoreset), episode ends included."""

import gymnasium
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv

from gundamq.env import NavContinuousEnv, NavEnv
from gundamq.vector import NavVectorEnv


def assert_same(native, sync):
    (o1, r1, te1, tr1, i1), (o2, r2, te2, tr2, i2) = native, sync
    for k in o2:
        np.testing.assert_array_equal(o1[k], o2[k], err_msg=k)
    np.testing.assert_array_equal(r1, r2)
    np.testing.assert_array_equal(te1, te2)
    np.testing.assert_array_equal(tr1, tr2)
    assert set(i1) == set(i2)
    for k in i2:
        np.testing.assert_array_equal(np.asarray(i1[k]), np.asarray(i2[k]), err_msg=k)


@pytest.mark.parametrize(
    "scenario,mode,continuous",
    [("random:0.2", "grid", False), ("crossing", "continuous", False), ("door", "continuous", True)],
)
def test_native_vector_env_equals_sync_vector_env(scenario, mode, continuous):
    n = 4
    # Short episodes, so that time-limit ends come as well as collisions.
    steps = 30
    native = NavVectorEnv(n, scenario=scenario, mode=mode, continuous_actions=continuous, max_episode_steps=steps)
    if continuous:
        sync = SyncVectorEnv([lambda: NavContinuousEnv(scenario=scenario, max_episode_steps=steps)] * n)
    else:
        sync = SyncVectorEnv([lambda: NavEnv(scenario=scenario, mode=mode, max_episode_steps=steps)] * n)
    assert native.metadata["autoreset_mode"] == sync.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    assert native.single_observation_space == sync.single_observation_space
    assert native.observation_space == sync.observation_space
    assert native.action_space == sync.action_space
    o1, i1 = native.reset(seed=7)
    o2, i2 = sync.reset(seed=7)
    assert_same((o1, 0, 0, 0, i1), (o2, 0, 0, 0, i2))
    native.action_space.seed(1)
    ends = 0
    for _ in range(150):
        a = native.action_space.sample()
        r1, r2 = native.step(a), sync.step(a)
        assert_same(r1, r2)
        ends += int(np.sum(r1[2] | r1[3]))
    # Random actions collide often: the autoresets were exercised.
    assert ends >= 3


def test_each_environment_has_its_own_seed():
    env = NavVectorEnv(3, scenario="random:0.15")
    obs, info = env.reset(seed=10)
    assert list(info["seed"]) == [10, 11, 12]
    maps = {obs["coarse"][i, -1, 0].tobytes() for i in range(3)}
    assert len(maps) == 3


def test_serial_and_parallel_stepping_agree():
    a = NavVectorEnv(5, scenario="crossing", mode="continuous")
    b = NavVectorEnv(5, scenario="crossing", mode="continuous")
    b._native.parallel = False
    a.reset(seed=0)
    b.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(40):
        act = rng.integers(0, 8, 5)
        assert_same(a.step(act), b.step(act))
