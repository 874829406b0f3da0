"""render(): RGB frames of the world (robot, obstacles, goal, trail) and
a text map."""

import gymnasium
import numpy as np

import gundamq  # noqa: F401


def test_rgb_frame_shows_the_robot_where_it_is():
    env = gymnasium.make("gundamq/Nav-v0", scenario="empty", mode="continuous", render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(20):
        env.step(1)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert 470 <= frame.shape[1] <= 490
    d = env.unwrapped.description
    x, y = env.unwrapped._native.describe()["size"]
    # The robot's fill (#1f77b4 at 60 % on white) at its pose.
    _, _, _, _, info = env.step(1)
    frame = env.render()
    k = frame.shape[1] / x
    px, py = int(info["x"] * k), int((y - info["y"]) * k)
    r, g, b = frame[py, px].astype(int)
    assert b > r + 40 and b > 150, (r, g, b)
    assert d["footprint_radius"] > 0


def test_moving_obstacles_are_drawn():
    env = gymnasium.make("gundamq/Nav-v0", scenario="crossing", mode="grid", render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render().astype(int)
    orange = (frame[..., 0] > 200) & (frame[..., 1] > 120) & (frame[..., 1] < 200) & (frame[..., 2] < 120)
    assert orange.sum() > 50


def test_ansi_map():
    env = gymnasium.make("gundamq/Nav-v0", scenario="maze", render_mode="ansi")
    env.reset(seed=0)
    env.step(0)
    text = env.render()
    assert isinstance(text, str)
    rows = text.splitlines()
    assert len({len(r) for r in rows}) == 1
    assert text.count("R") == 1 and text.count("G") == 1 and "." in text and "#" in text


def test_render_without_a_mode_warns_and_returns_none():
    import warnings

    env = gymnasium.make("gundamq/Nav-v0", scenario="maze").unwrapped
    env.reset(seed=0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert env.render() is None
    assert any("render_mode" in str(w.message) for w in caught)
