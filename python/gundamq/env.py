"""The Gymnasium environments: thin classes over the Rust environment
(``gundamq._native.NativeEnv``), which holds every rule, world and reward.

Observation (a ``Dict`` of float32 arrays, exactly the Rust environment's
inputs; ``H`` = 10 frames of history, oldest first, ``W`` = 16 cells, row 0
at the bottom of the map):

- ``window`` ``[H, 3, W, W]``: static obstacles, moving obstacles and the
  goal (projected onto the border when outside) at the scenario's
  resolution, centred on the robot's cell; 1 = yes, 0 = no.
- ``coarse`` ``[H, 2, W, W]``: the share of blocked cells of each 4×4-cell
  block, and the goal's block, over 4× the window's reach.
- ``velocity`` ``[H, 3]``: the measured ``v_x``, ``v_y`` (m/s, world frame)
  and ``ω`` (rad/s); bounded by twice the robot's speed limits.
- ``goal`` ``[H, 3]``: the goal's unit direction (world frame) and its
  distance over the coarse window's half-width, capped at 1.
- ``scan`` ``[N]`` (``observation="lidar"`` or ``"both"``): the robot's
  lidar ranges now, m, counter-clockwise from ``angle_min`` in steps of
  ``angle_increment`` in the scanner's frame (``description["lidar"]``),
  clipped to ``[range_min, range_max]``: a beam that returns nothing reads
  ``range_max``, the box's high. The scanner is the robot's own (its URDF's
  lidar frame and Gazebo sensor block, or the scenario's ``[robot.lidar]``),
  else a TurtleBot3 LDS-like default on the axle; its noise is seeded by
  the episode's seed. ``"lidar"`` drops ``window`` and ``coarse``.

``info`` carries the reward terms (``reward_progress``, ``reward_collision``,
``reward_smoothness``, ``reward_terminal``), ``reached``, ``collision``,
``distance`` (Manhattan, cells), ``time`` (simulated s), ``steps``, the pose
``x``, ``y``, ``theta`` and the episode's ``seed``.

Episodes end *terminated* on reaching the goal or on a collision, and
*truncated* at the scenario's time limit (pass ``max_episode_steps`` to
``gymnasium.make`` for a shorter one). ``reset(seed=S)`` runs episode S: the
same episode ``gundamq compare`` runs as seed S, and for generated
scenarios (``random:0.15``) the same map; ``reset()`` without a seed draws
the episode's seed from the environment's ``np_random``.
"""

from __future__ import annotations

import math
import operator
from typing import Any, Optional

import gymnasium
import numpy as np
from gymnasium import spaces

from . import _native

#: Every field, in the order the native buffers come.
FIELDS = ("window", "coarse", "velocity", "goal", "scan")
OBSERVATIONS = ("grid", "lidar", "both")


def check_observation(observation: Any) -> str:
    if observation not in OBSERVATIONS:
        raise ValueError(f"observation must be one of {OBSERVATIONS}, got {observation!r}")
    return observation


def observation_space(d: dict) -> spaces.Dict:
    """The ``Dict`` space of the observation sizes ``d`` (``describe()``)."""
    h, w = d["history"], d["window"]
    bound = np.array(d["velocity_bound"], dtype=np.float32)
    every = {
        "window": lambda: spaces.Box(0.0, 1.0, (h, 3, w, w), np.float32),
        "coarse": lambda: spaces.Box(0.0, 1.0, (h, 2, w, w), np.float32),
        "velocity": lambda: spaces.Box(
            np.tile(-bound, (h, 1)), np.tile(bound, (h, 1)), (h, 3), np.float32
        ),
        "goal": lambda: spaces.Box(-1.0, 1.0, (h, 3), np.float32),
        "scan": lambda: spaces.Box(
            d["lidar"]["range_min"], d["lidar"]["range_max"], (d["lidar"]["beams"],), np.float32
        ),
    }
    return spaces.Dict({name: every[name]() for name in d["fields"]})


def to_observation(raw, space: spaces.Dict, batch: tuple = ()) -> dict:
    """The float32 byte buffers of the fields ``space`` has as arrays of
    their shapes, ``batch`` in front (each array owns its buffer: nothing
    is shared between steps)."""
    return {
        name: np.frombuffer(buf, dtype=np.float32).reshape(batch + space[name].shape)
        for name, buf in zip(FIELDS, raw)
        if name in space.spaces
    }


def episode_seed(seed: Any) -> int:
    """A seed as the Rust side takes it: an integer in [0, 2**64)."""
    try:
        s = operator.index(seed)
    except TypeError:
        raise ValueError(f"seed must be an integer, got {seed!r}") from None
    if not 0 <= s < 2**64:
        raise ValueError(f"seed must be in [0, 2**64), got {s}")
    return s


def check_max_steps(n: Any) -> Optional[int]:
    if n is None:
        return None
    try:
        steps = operator.index(n)
    except TypeError:
        raise ValueError(f"max_episode_steps must be an integer, got {n!r}") from None
    if steps < 1:
        raise ValueError(f"max_episode_steps must be at least 1, got {steps}")
    return steps


class NavEnv(gymnasium.Env):
    """Navigate to the goal in a gundamq world.

    Args:
        scenario: a shipped world (``maze``, ``simple``, ``complex``,
            ``spiral``, ``empty``, ``crossing``, ``door``, ``warehouse``,
            ``dynamic-15``), a scenario file (``path/to/world.toml``),
            ``random:DENSITY`` (a 20 m random map per seed) or
            ``dynamic:DENSITY`` (a random map with obstacles appearing).
        mode: ``"grid"`` (one cell per step) or ``"continuous"`` (the Rapier
            physics world; one control period per step).
        robot: a URDF file or shipped robot (``kobuki``,
            ``turtlebot3_burger``, ``platform_600``); default: the scenario's.
        render_mode: ``None``, ``"rgb_array"`` or ``"ansi"``.
        render_width: width of ``rgb_array`` frames, pixels.
        max_episode_steps: truncate after this many steps, in Rust
            (``gymnasium.make(..., max_episode_steps=N)`` does the same with
            its ``TimeLimit`` wrapper); default: at the time limit only.
        phases: ``"seeded"`` starts the scripted traffic a seeded time into
            its cycle for every reset seed but 0, so a world without random
            walks gives each seed another encounter; ``"as-written"`` starts
            it as the file writes it; default: the scenario file's rule
            (as written unless it says ``phases = "seeded"``).
        observation: ``"grid"`` (the rasterized windows, velocity and goal:
            GundamQ's inputs), ``"lidar"`` (the scan, velocity and goal) or
            ``"both"``.
    """

    metadata = {"render_modes": ["rgb_array", "ansi"], "render_fps": 10}
    _velocity_actions = False

    def __init__(
        self,
        scenario: str = "maze",
        mode: str = "grid",
        robot: Optional[str] = None,
        render_mode: Optional[str] = None,
        render_width: int = 480,
        max_episode_steps: Optional[int] = None,
        phases: Optional[str] = None,
        observation: str = "grid",
    ):
        check_observation(observation)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}"
            )
        if not isinstance(scenario, str):
            raise ValueError(f"scenario must be a string (a world name, a .toml path or random:DENSITY), got {scenario!r}")
        if mode not in ("grid", "continuous"):
            raise ValueError(f"mode must be 'grid' or 'continuous', got {mode!r}")
        render_width = int(render_width)
        if not 16 <= render_width <= _native.MAX_RENDER_WIDTH:
            raise ValueError(
                f"render_width must be in 16..={_native.MAX_RENDER_WIDTH} pixels, got {render_width!r}"
            )
        steps = check_max_steps(max_episode_steps)
        self._native = _native.NativeEnv(
            scenario, mode, robot, self._velocity_actions, steps, phases, observation
        )
        self.description = self._native.describe()
        d = self.description
        w, h = d["size"]
        if render_width * math.ceil(render_width * h / w) > _native.MAX_RENDER_PIXELS:
            raise ValueError(
                f"render_width {render_width} makes frames of this {w}×{h} m world larger than "
                f"{_native.MAX_RENDER_PIXELS} pixels; give a smaller render_width"
            )
        self.observation_space = observation_space(d)
        self.action_space = self._make_action_space()
        self.render_mode = render_mode
        self.render_width = int(render_width)
        self.mode = mode
        self._needs_reset = True

    def _make_action_space(self) -> spaces.Space:
        return spaces.Discrete(8)

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        if seed is not None:
            seed = episode_seed(seed)
        if options:
            raise ValueError(f"reset takes no options, got {sorted(options)}")
        super().reset(seed=seed)
        s = seed if seed is not None else int(self.np_random.integers(0, 2**63 - 1))
        raw, _, _, _, info = self._native.reset(s)
        self._needs_reset = False
        return to_observation(raw, self.observation_space), info

    def step(self, action):
        if self._needs_reset:
            raise gymnasium.error.ResetNeeded(
                "the episode has ended (or not begun): call reset() before step()"
            )
        raw, reward, terminated, truncated, info = self._step(action)
        self._needs_reset = terminated or truncated
        return to_observation(raw, self.observation_space), reward, terminated, truncated, info

    def _step(self, action):
        try:
            a = operator.index(action)
        except TypeError:
            if isinstance(action, np.ndarray) and action.shape == ():
                return self._step(action.item())
            raise ValueError(f"action must be an integer in 0..8, got {action!r}") from None
        if not 0 <= a < 8:
            raise ValueError(f"action must be in 0..8 (E, NE, N, NW, W, SW, S, SE), got {a}")
        return self._native.step(a)

    def render(self):
        if self.render_mode is None:
            gymnasium.logger.warn(
                "render() called without a render_mode: pass render_mode='rgb_array' or 'ansi' to gymnasium.make"
            )
            return None
        if self.render_mode == "ansi":
            return self._native.render_ansi()
        w, h, rgb = self._native.render_rgb(self.render_width)
        return np.frombuffer(rgb, dtype=np.uint8).reshape(h, w, 3)

    def close(self):
        pass


class NavContinuousEnv(NavEnv):
    """Continuous control of the physics robot: the action is
    ``(v / v_max, ω / ω_max)`` in ``[-1, 1]²`` (the robot's speed limits are
    in ``env.unwrapped.description``), held for one control period; the
    physics ramps it within the acceleration limits. Always continuous
    mode."""

    _velocity_actions = True

    def __init__(
        self,
        scenario: str = "maze",
        robot: Optional[str] = None,
        render_mode: Optional[str] = None,
        render_width: int = 480,
        max_episode_steps: Optional[int] = None,
        mode: str = "continuous",
        phases: Optional[str] = None,
        observation: str = "grid",
    ):
        if mode != "continuous":
            raise ValueError("gundamq/NavContinuous-v0 drives the physics robot: mode must be 'continuous'")
        super().__init__(
            scenario, mode, robot, render_mode, render_width, max_episode_steps, phases, observation
        )

    def _make_action_space(self) -> spaces.Space:
        return spaces.Box(-1.0, 1.0, (2,), np.float32)

    def _step(self, action):
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (2,):
            raise ValueError(f"action must be (v / v_max, ω / ω_max), shape (2,), got shape {a.shape}")
        if not np.all(np.isfinite(a)) or np.any(np.abs(a) > 1.0):
            raise ValueError(f"action must lie in [-1, 1]², got {a.tolist()}")
        return self._native.step_velocity(float(a[0]), float(a[1]))
