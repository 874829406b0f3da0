"""The same seed gives the same episode; different seeds of a generated
scenario give different maps; unseeded resets follow the seeded stream."""

import gymnasium
import numpy as np
import pytest

import gundamq


def rollout(env, seed, actions):
    obs, info = env.reset(seed=seed)
    trace = [(obs, 0.0, False, False, info)]
    for a in actions:
        step = env.step(a)
        trace.append(step)
        if step[2] or step[3]:
            break
    return trace


def same(t1, t2):
    assert len(t1) == len(t2)
    for (o1, r1, te1, tr1, i1), (o2, r2, te2, tr2, i2) in zip(t1, t2):
        for k in o1:
            np.testing.assert_array_equal(o1[k], o2[k])
        assert (r1, te1, tr1) == (r2, te2, tr2)
        assert i1 == i2


@pytest.mark.parametrize("mode", ["grid", "continuous"])
@pytest.mark.parametrize("scenario", ["crossing", "random:0.15", "dynamic-15"])
def test_same_seed_same_episode(mode, scenario):
    rng = np.random.default_rng(3)
    actions = [int(a) for a in rng.integers(0, 8, 60)]
    a = rollout(gymnasium.make("gundamq/Nav-v0", scenario=scenario, mode=mode), 11, actions)
    b = rollout(gymnasium.make("gundamq/Nav-v0", scenario=scenario, mode=mode), 11, actions)
    same(a, b)


def test_box_actions_are_reproducible_too():
    rng = np.random.default_rng(5)
    actions = rng.uniform(-1, 1, (80, 2)).astype(np.float32)
    a = rollout(gymnasium.make("gundamq/NavContinuous-v0", scenario="warehouse"), 2, actions)
    b = rollout(gymnasium.make("gundamq/NavContinuous-v0", scenario="warehouse"), 2, actions)
    same(a, b)


def test_generated_maps_change_with_the_seed():
    env = gymnasium.make("gundamq/Nav-v0", scenario="random:0.15")
    maps = [env.reset(seed=s)[0]["coarse"][-1, 0].tobytes() for s in range(4)]
    assert len(set(maps)) == 4


def test_unseeded_resets_follow_the_seeded_stream():
    env = gymnasium.make("gundamq/Nav-v0", scenario="random:0.2")
    env.reset(seed=42)
    first = [env.reset()[1]["seed"] for _ in range(3)]
    env.reset(seed=42)
    again = [env.reset()[1]["seed"] for _ in range(3)]
    assert first == again and len(set(first)) == 3


@pytest.mark.parametrize("mode", ["grid", "continuous"])
def test_max_episode_steps_truncates_in_rust(mode):
    env = gundamq.NavEnv(scenario="empty", mode=mode, max_episode_steps=7)
    env.reset(seed=0)
    flags = [env.step(2)[2:4] for _ in range(7)]
    assert flags[:6] == [(False, False)] * 6 and flags[6] == (False, True)



def traced(env, seed, actions):
    """Every observation of a rollout, copied, with its info but the seed."""
    out = []
    for obs, _, _, _, info in rollout(env, seed, actions):
        out.append(({k: v.copy() for k, v in obs.items()}, {k: v for k, v in info.items() if k != "seed"}))
    return out


def equal(a, b):
    return len(a) == len(b) and all(
        x[1] == y[1] and all(np.array_equal(x[0][k], y[0][k]) for k in x[0]) for x, y in zip(a, b)
    )


@pytest.mark.parametrize("mode", ["grid", "continuous"])
def test_seeded_phases_give_a_scripted_world_another_encounter_per_seed(mode):
    # `crossing` has no random walks: as written, every seed meets the same traffic.
    actions = [0] * 120  # east, along the corridor into the crossing traffic
    written = gymnasium.make("gundamq/Nav-v0", scenario="crossing", mode=mode)
    assert equal(traced(written, 1, actions), traced(written, 2, actions))
    seeded = gymnasium.make("gundamq/Nav-v0", scenario="crossing", mode=mode, phases="seeded")
    assert not equal(traced(seeded, 1, actions), traced(seeded, 2, actions))
    assert equal(traced(seeded, 0, actions), traced(written, 0, actions)), "seed 0 is the world as written"
    assert equal(traced(seeded, 5, actions), traced(seeded, 5, actions))


def test_seeded_phases_in_the_vector_env_and_bad_names():
    from gundamq.vector import NavVectorEnv

    def frames(venv):
        venv.reset(seed=[1, 2])
        seen = []
        for _ in range(120):
            obs = venv.step(np.zeros(2, dtype=np.int64))[0]
            seen.append(all(np.array_equal(obs[k][0], obs[k][1]) for k in obs))
        return seen

    assert all(frames(NavVectorEnv(2, scenario="crossing")))
    assert not all(frames(NavVectorEnv(2, scenario="crossing", phases="seeded")))
    with pytest.raises(ValueError, match="`shuffled` is not a phase rule; use as-written or seeded"):
        gymnasium.make("gundamq/Nav-v0", scenario="crossing", phases="shuffled")
