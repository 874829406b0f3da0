"""The lidar observation (``observation="lidar"`` or ``"both"``): ranges
against analytic geometry, seeded noise, and the vector environment
(Gymnasium's checker on every combination is in ``test_checker.py``)."""

import math
from pathlib import Path

import numpy as np
import pytest
from gymnasium.vector import SyncVectorEnv

import gundamq  # noqa: F401  (registers the environments)
from gundamq.env import NavEnv
from gundamq.vector import NavVectorEnv

ROOT = Path(__file__).resolve().parents[2]
KOBUKI = ROOT / "robots" / "kobuki.urdf"


def test_the_fields_of_each_observation():
    d = NavEnv(scenario="maze").description
    assert d["observation"] == "grid" and d["lidar"] is None
    env = NavEnv(scenario="maze", observation="lidar")
    obs, _ = env.reset(seed=0)
    assert sorted(obs) == ["goal", "scan", "velocity"]
    lidar = env.description["lidar"]
    assert obs["scan"].shape == (lidar["beams"],) and obs["scan"].dtype == np.float32
    # The maze's Kobuki names no lidar: the default scanner, said so.
    assert lidar["sources"] == {"frame": "default", "numbers": "default"}
    both, _ = NavEnv(scenario="maze", observation="both").reset(seed=0)
    assert sorted(both) == ["coarse", "goal", "scan", "velocity", "window"]
    with pytest.raises(ValueError, match="observation must be one of"):
        NavEnv(scenario="maze", observation="camera")


def write_world(tmp_path, name, centre, statics, lidar="beams = 360\nnoise_std = 0.0\nrange_max = 10.0"):
    text = (
        f"[world]\nsize = [10.0, 10.0]\nresolution = 0.25\n[robot]\nurdf = {str(KOBUKI)!r}\n"
        f"start = [{centre[0]}, {centre[1]}, 0.0]\n[robot.lidar]\n{lidar}\n"
        f"[goal]\nposition = [{centre[0] + 1.0}, {centre[1]}]\n" + statics
    )
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return str(path)


def box(cx, cy, sx, sy, angle=0.0):
    return f'[[obstacles]]\nkind = "box"\ncenter = [{cx!r}, {cy!r}]\nsize = [{sx!r}, {sy!r}]\nangle = {angle!r}\n'


# A cell centre, so grid mode (at its cell's centre) and continuous mode
# stand at the same point.
CENTRE = (5.125, 5.125)


@pytest.mark.parametrize("mode", ["grid", "continuous"])
def test_at_the_centre_of_a_circular_room_every_beam_reads_its_radius(tmp_path, mode):
    # The room's wall: 360 thin boxes whose inner faces are tangent to the
    # circle of radius R, one facing each beam, so each beam meets a wall
    # at right angles at exactly R (its neighbours' faces lie farther on).
    r, thick = 3.0, 0.1
    half = r * math.tan(math.radians(0.5)) * 1.05
    walls = ""
    for j in range(360):
        a = -math.pi + j * math.tau / 360
        c = (CENTRE[0] + (r + thick / 2) * math.cos(a), CENTRE[1] + (r + thick / 2) * math.sin(a))
        walls += box(c[0], c[1], thick, 2 * half, a)
    env = NavEnv(scenario=write_world(tmp_path, "round", CENTRE, walls), mode=mode, observation="lidar")
    obs, _ = env.reset(seed=0)
    np.testing.assert_allclose(obs["scan"], r, atol=1e-6)


@pytest.mark.parametrize("mode", ["grid", "continuous"])
def test_a_box_at_a_known_pose_gives_the_analytic_ranges(tmp_path, mode):
    # A 1 m box 2 m ahead, turned 30°; the far walls are out of range.
    cx, cy, half, turn = CENTRE[0] + 2.0, CENTRE[1], 0.5, math.radians(30)
    lidar = "beams = 720\nnoise_std = 0.0\nrange_max = 4.0"
    env = NavEnv(scenario=write_world(tmp_path, "box", CENTRE, box(cx, cy, 1.0, 1.0, turn), lidar), mode=mode, observation="lidar")
    obs, _ = env.reset(seed=0)
    d = env.description["lidar"]
    # The ray's first crossing of the box's four faces, by slab clipping in its frame.
    c, s = math.cos(turn), math.sin(turn)
    ox, oy = CENTRE[0] - cx, CENTRE[1] - cy
    lx, ly = c * ox + s * oy, -s * ox + c * oy
    hits = 0
    for j, got in enumerate(obs["scan"]):
        a = d["angle_min"] + j * d["angle_increment"]
        dx, dy = math.cos(a), math.sin(a)
        ux, uy = c * dx + s * dy, -s * dx + c * dy
        t0, t1 = -math.inf, math.inf
        for p, u in ((lx, ux), (ly, uy)):
            if abs(u) < 1e-12:
                if abs(p) > half:
                    t0 = math.inf
                continue
            ta, tb = sorted(((-half - p) / u, (half - p) / u))
            t0, t1 = max(t0, ta), min(t1, tb)
        want = t0 if t0 <= t1 and t0 > 0 and t0 <= d["range_max"] else d["range_max"]
        hits += want < d["range_max"]
        assert abs(got - want) < 1e-6, f"beam {j} at {math.degrees(a):.2f}°: {got} against {want}"
    assert hits > 20


def test_noise_repeats_with_the_seed_and_the_vector_env_equals_single_envs():
    env = NavEnv(scenario="crossing", mode="continuous", observation="both")
    a, _ = env.reset(seed=5)
    b, _ = env.reset(seed=6)
    c, _ = env.reset(seed=5)
    np.testing.assert_array_equal(a["scan"], c["scan"])
    assert not np.array_equal(a["scan"], b["scan"])
    n = 3
    native = NavVectorEnv(n, scenario="crossing", mode="continuous", observation="both", max_episode_steps=20)
    sync = SyncVectorEnv(
        [lambda: NavEnv(scenario="crossing", mode="continuous", observation="both", max_episode_steps=20)] * n
    )
    assert native.single_observation_space == sync.single_observation_space
    o1, _ = native.reset(seed=3)
    o2, _ = sync.reset(seed=3)
    for k in o2:
        np.testing.assert_array_equal(o1[k], o2[k], err_msg=k)
    native.action_space.seed(0)
    for _ in range(30):
        act = native.action_space.sample()
        r1, r2 = native.step(act), sync.step(act)
        for k in r2[0]:
            np.testing.assert_array_equal(r1[0][k], r2[0][k], err_msg=k)
        np.testing.assert_array_equal(r1[1], r2[1])
