"""Hardening II: no size the Python API accepts can abort the interpreter,
a plain string stands for one item (or a comma-separated list, as on the
command line), and Ctrl-C during a comparison run raises
KeyboardInterrupt between episodes."""

import os
import signal
import threading
import time

import gymnasium
import numpy as np
import pytest

import gundamq
from gundamq import _native
from gundamq.vector import NavVectorEnv


def test_render_sizes_are_checked_before_anything_is_allocated():
    with pytest.raises(ValueError, match=r"render_width must be in 16\.\.=4096"):
        gymnasium.make("gundamq/Nav-v0", render_mode="rgb_array", render_width=10**6)
    with pytest.raises(ValueError, match="render_width"):
        gymnasium.make("gundamq/Nav-v0", render_mode="rgb_array", render_width=8)
    env = gymnasium.make("gundamq/Nav-v0", scenario="empty", render_mode="rgb_array", render_width=_native.MAX_RENDER_WIDTH)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape[1] <= _native.MAX_RENDER_WIDTH + 1 and frame.shape[2] == 3


def test_vector_env_counts_and_map_arrays_have_limits():
    with pytest.raises(ValueError, match=f"num_envs must be in 1..={_native.MAX_VECTOR_ENVS}"):
        NavVectorEnv(10**7, scenario="empty")
    too_big = np.zeros((4100, 4100), dtype=bool)
    with pytest.raises(ValueError, match="more than the 16777216 cells"):
        gundamq.plan(too_big, (0, 0), (1, 1))


def test_a_plain_string_is_one_item_or_a_command_line_list():
    one = gundamq.compare("empty", algos="astar", modes="grid", seeds=1)
    assert [(r["algo"], r["mode"]) for r in one] == [("astar", "grid")]
    two = gundamq.compare("empty", algos="astar,bfs", modes="grid", seeds=1)
    assert [r["algo"] for r in two] == ["astar", "bfs"]
    with pytest.raises(ValueError, match="algos must be a string or a list of strings"):
        gundamq.compare("empty", algos=[1], modes="grid", seeds=1)
    with pytest.raises(ValueError, match="jobs must be at most"):
        gundamq.compare("empty", algos="astar", modes="grid", seeds=1, jobs=10**6)


def test_ctrl_c_interrupts_a_comparison_run_between_episodes():
    # Far more episodes than the test waits for: only the interrupt ends it.
    sent = []

    def interrupt():
        time.sleep(1.0)
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupt, daemon=True).start()
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        gundamq.compare("maze", algos="astar", modes="continuous", seeds=100_000, jobs=1)
    ended = time.monotonic()
    assert sent, "the run ended before the interrupt was sent"
    # Generous for a loaded CI machine; the promise is one episode's time.
    assert ended - sent[0] < 10.0, f"interrupt took {ended - sent[0]:.1f} s (run began {sent[0] - start:.1f} s before)"
