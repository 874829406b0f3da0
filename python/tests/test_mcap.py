"""Recorded episodes as MCAP, read back with the `mcap` reader from PyPI:
the channels carry Foxglove's schemas, one message per frame, plan and
event of the timeline (read independently with `cbor2`), and a decoded
pose is the timeline's."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

cbor2 = pytest.importorskip("cbor2")
reader = pytest.importorskip("mcap.reader")

ROOT = Path(__file__).resolve().parents[2]
TOPICS = {
    "/scan": "foxglove.LaserScan",
    "/map": "foxglove.Grid",
    "/world": "foxglove.SceneUpdate",
    "/scene": "foxglove.SceneUpdate",
    "/robot/pose": "foxglove.PoseInFrame",
    "/tf": "foxglove.FrameTransform",
    "/robot/plan": "foxglove.PosesInFrame",
    "/events": "foxglove.Log",
}


def messages(path: Path):
    with open(path, "rb") as f:
        r = reader.make_reader(f)
        summary = r.get_summary()
        out = {topic: [] for topic in TOPICS}
        for _, channel, message in r.iter_messages():
            out[channel.topic].append((message.log_time, json.loads(message.data)))
    return summary, out


def test_a_recorded_comparison_opens_as_foxglove_channels(cli, tmp_path):
    out = tmp_path / "run"
    cli("compare", str(ROOT / "worlds/crossing.toml"), "--algos", "astar", "--modes", "continuous",
        "--seeds", "1", "--mcap", "--out", str(out))
    stem = out / "episodes" / "crossing-astar-continuous-s0"
    timeline = cbor2.loads((stem.with_suffix(".timeline")).read_bytes())
    assert timeline["format"] == "gundamq-timeline" and timeline["version"] == 1
    summary, got = messages(stem.with_suffix(".mcap"))
    topics = {c.topic: (summary.schemas[c.schema_id].name, c.message_encoding) for c in summary.channels.values()}
    assert topics == {t: (s, "json") for t, s in TOPICS.items() if t != "/scan"}, "no lidar, no scans"
    frames = timeline["frames"]
    assert len(got["/robot/pose"]) == len(got["/scene"]) == len(got["/tf"]) == len(frames)
    assert len(got["/robot/plan"]) == len(timeline["plans"])
    assert len(got["/events"]) == len(timeline["events"])
    assert len(got["/map"]) == len(got["/world"]) == 1
    # Frame 40's pose, at its time, as the timeline holds it.
    k = 40
    log_time, pose = got["/robot/pose"][k]
    assert log_time == round(frames[k]["t"] * 1e9)
    x, y, theta = frames[k]["pose"]
    p, q = pose["pose"]["position"], pose["pose"]["orientation"]
    assert (p["x"], p["y"]) == pytest.approx((x, y), abs=1e-6)
    assert 2 * math.atan2(q["z"], q["w"]) == pytest.approx(theta, abs=1e-6)
    # The robot, and every moving obstacle where it is active, is in the scene.
    active = sum(m is not None for m in frames[k]["movers"])
    entities = {e["id"]: e for e in got["/scene"][k][1]["entities"]}
    assert len(entities) == 1 + active and active == len(timeline["header"]["movers"])
    body = entities["robot"]["cylinders"][0]
    assert body["pose"]["position"]["x"] == pytest.approx(x, abs=1e-6)
    assert body["size"]["x"] == pytest.approx(2 * timeline["header"]["robot"]["radius"])
    grid = got["/map"][0][1]
    assert grid["column_count"] * grid["cell_size"]["x"] == pytest.approx(timeline["header"]["size"][0], abs=0.26)


def test_a_collision_is_an_event_on_the_log_channel(cli, tmp_path):
    mcap = tmp_path / "wall.mcap"
    cli("run", str(ROOT / "worlds/empty.toml"), "--controller", "wheels:-8,-8", "--mcap", str(mcap))
    _, got = messages(mcap)
    collisions = [m for _, m in got["/events"] if m["message"].startswith("collision with static")]
    assert collisions and all(m["level"] == 4 for m in collisions)


def test_a_lidar_robot_s_scans_become_laser_scans(cli, tmp_path):
    world = tmp_path / "room.toml"
    world.write_text(
        "[world]\nsize = [12.0, 8.0]\nresolution = 0.05\n[timing]\ntime_limit = 3.0\n[robot]\n"
        f"urdf = {json.dumps(str(ROOT / 'robots/turtlebot3_burger.urdf'))}\nstart = [2.0, 4.0, 0.0]\n"
        "[robot.lidar]\nbeams = 90\nnoise_std = 0.0\n[goal]\nposition = [10.0, 1.0]\n"
        "[[obstacles]]\nkind = \"box\"\ncenter = [5.5, 4.0]\nsize = [1.0, 1.0]\n"
    )
    mcap, timeline = tmp_path / "room.mcap", tmp_path / "room.timeline"
    cli("run", str(world), "--mcap", str(mcap), "--record", str(timeline))
    scans = cbor2.loads(timeline.read_bytes())["scans"]
    summary, got = messages(mcap)
    laser = [c for c in summary.channels.values() if c.topic == "/scan"]
    assert laser and summary.schemas[laser[0].schema_id].name == "foxglove.LaserScan"
    assert len(got["/scan"]) == len(scans) > 0
    first = got["/scan"][0][1]
    assert len(first["ranges"]) == len(scans[0]["ranges"]) == 90
    # The beam straight ahead meets the box's face, 3 m away less the scanner's mount.
    ahead = min(range(90), key=lambda i: abs(scans[0]["angle_min"] + i * scans[0]["angle_increment"]))
    assert first["ranges"][ahead] == pytest.approx(scans[0]["ranges"][ahead], rel=1e-6)
    assert 2.5 < first["ranges"][ahead] < 3.05
