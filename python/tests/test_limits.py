"""The Box-action environment drives the physics robot within its limits:
measured speeds never exceed the speed limits, and speed changes per
control period never exceed the acceleration limits."""

import gymnasium
import numpy as np
import pytest

import gundamq  # noqa: F401


@pytest.mark.parametrize("scenario,robot", [("empty", None), ("warehouse", None), ("maze", "turtlebot3_burger")])
def test_random_box_actions_respect_the_robot_limits(scenario, robot):
    env = gymnasium.make("gundamq/NavContinuous-v0", scenario=scenario, robot=robot)
    d = env.unwrapped.description
    v_max, w_max = d["max_linear_speed"], d["max_angular_speed"]
    a_max, dt = d["max_linear_acceleration"], d["control_period"]
    rng = np.random.default_rng(0)
    obs, _ = env.reset(seed=0)
    speeds, turns, jumps = [], [], []
    previous = 0.0
    for k in range(600):
        # Full-scale commands, flipping often, to press against the limits.
        action = np.sign(rng.uniform(-1, 1, 2)).astype(np.float32)
        obs, _, terminated, truncated, info = env.step(action)
        vx, vy, w = (float(x) for x in obs["velocity"][-1])
        speed = np.hypot(vx, vy)
        if not info["collision"]:  # a shove is not the drive's doing
            speeds.append(speed)
            turns.append(abs(w))
            jumps.append(abs(speed - previous))
        previous = speed
        if terminated or truncated:
            obs, _ = env.reset(seed=k)
            previous = 0.0
    assert len(speeds) > 50
    assert max(speeds) <= v_max * 1.02 + 1e-6
    assert max(turns) <= w_max * 1.02 + 1e-6
    # The drive reaches its limits (the actions were full scale) ...
    assert max(speeds) >= 0.9 * v_max and max(turns) >= 0.9 * w_max
    # ... but only as fast as the acceleration limit allows.
    assert max(jumps) <= a_max * dt * 1.05 + 1e-6


def test_speed_limit_scales_the_action():
    env = gymnasium.make("gundamq/NavContinuous-v0", scenario="empty")
    d = env.unwrapped.description
    env.reset(seed=0)
    for _ in range(60):
        obs, *_ = env.step(np.array([0.5, 0.0], dtype=np.float32))
    vx, vy, _ = obs["velocity"][-1]
    assert np.hypot(vx, vy) == pytest.approx(0.5 * d["max_linear_speed"], rel=0.02)
