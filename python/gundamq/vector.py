"""``NavVectorEnv``: N gundamq environments stepped in Rust on worker
threads, returning stacked arrays (a ``gymnasium.vector.VectorEnv``).

Autoreset is Gymnasium's default next-step mode
(``metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP``): after an
environment's episode ends, the following ``step`` resets it (its action
is ignored, its reward is 0 and both flags are False). Each environment
has its own ``np_random``, seeded as a single environment's is, and draws
its autoreset seeds from it: ``NavVectorEnv(n, ...)`` steps exactly as
``gymnasium.vector.SyncVectorEnv`` over n ``NavEnv`` s does, only faster.
"""

from __future__ import annotations

from typing import Optional, Sequence, Union

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from . import _native
from .env import check_max_steps, check_observation, episode_seed, observation_space, to_observation


# The native side's info buffers: float64 but for these (lib.rs, info_buffer).
_INFO_DTYPES = {"reached": np.bool_, "collision": np.bool_, "steps": np.int64, "seed": np.uint64}


class NavVectorEnv(gymnasium.vector.VectorEnv):
    """N environments of one configuration.

    Args:
        num_envs: how many.
        scenario, mode, robot, phases, observation: as for ``NavEnv``.
        continuous_actions: ``Box`` actions ``(v / v_max, ω / ω_max)`` as
            ``gundamq/NavContinuous-v0`` (mode must be continuous).
        max_episode_steps: truncate each episode after this many steps.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int,
        scenario: str = "maze",
        mode: str = "grid",
        robot: Optional[str] = None,
        continuous_actions: bool = False,
        max_episode_steps: Optional[int] = None,
        phases: Optional[str] = None,
        observation: str = "grid",
    ):
        check_observation(observation)
        n = int(num_envs)
        if not 1 <= n <= _native.MAX_VECTOR_ENVS:
            raise ValueError(f"num_envs must be in 1..={_native.MAX_VECTOR_ENVS}, got {num_envs!r}")
        if mode not in ("grid", "continuous"):
            raise ValueError(f"mode must be 'grid' or 'continuous', got {mode!r}")
        if continuous_actions and mode != "continuous":
            raise ValueError("continuous_actions drive the physics robot: mode must be 'continuous'")
        steps = check_max_steps(max_episode_steps)
        self._native = _native.NativeVectorEnv(
            n, scenario, mode, robot, bool(continuous_actions), steps, phases, observation
        )
        self.description = self._native.describe()
        self.num_envs = n
        self.continuous_actions = bool(continuous_actions)
        self.single_observation_space = observation_space(self.description)
        self.single_action_space = (
            spaces.Box(-1.0, 1.0, (2,), np.float32) if continuous_actions else spaces.Discrete(8)
        )
        self.observation_space = batch_space(self.single_observation_space, n)
        self.action_space = batch_space(self.single_action_space, n)
        self._rngs: list = [None] * n
        self._autoreset = np.zeros(n, dtype=bool)
        # Every info key is present for every environment: one read-only
        # mask, shared by every step's infos instead of made anew for each key.
        self._present = np.ones(n, dtype=bool)
        self._present.flags.writeable = False
        self._started = False
        self.render_mode = None

    def _draw(self, i: int) -> int:
        if self._rngs[i] is None:
            self._rngs[i], _ = seeding.np_random(None)
        return int(self._rngs[i].integers(0, 2**63 - 1))

    def _result(self, out):
        raw, rewards, terminated, truncated, info = out
        obs = to_observation(raw, self.single_observation_space, (self.num_envs,))
        infos = {}
        present = self._present
        for key, buffer in info.items():
            infos[key] = np.frombuffer(buffer, dtype=_INFO_DTYPES.get(key, np.float64))
            infos["_" + key] = present
        return (
            obs,
            np.asarray(rewards, dtype=np.float64),
            np.asarray(terminated, dtype=bool),
            np.asarray(truncated, dtype=bool),
            infos,
        )

    def reset(
        self,
        *,
        seed: Union[int, Sequence[Optional[int]], None] = None,
        options: Optional[dict] = None,
    ):
        if options:
            raise ValueError(f"reset takes no options, got {sorted(options)}")
        if seed is None:
            seeds = [None] * self.num_envs
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"{len(seeds)} seeds for {self.num_envs} environments")
        episode = []
        for i, s in enumerate(seeds):
            if s is None:
                episode.append(self._draw(i))
            else:
                s = episode_seed(s)
                self._rngs[i], _ = seeding.np_random(s)
                episode.append(s)
        self._autoreset[:] = False
        self._started = True
        obs, _, _, _, infos = self._result(self._native.reset(episode))
        return obs, infos

    def step(self, actions):
        if not self._started:
            raise gymnasium.error.ResetNeeded("call reset() before step()")
        if self._autoreset.any():
            resets = [self._draw(i) if done else None for i, done in enumerate(self._autoreset)]
        else:
            resets = [None] * self.num_envs
        if self.continuous_actions:
            a = np.asarray(actions, dtype=np.float64)
            if a.shape != (self.num_envs, 2):
                raise ValueError(f"actions must have shape ({self.num_envs}, 2), got {a.shape}")
            live = ~self._autoreset
            if not np.all(np.isfinite(a[live])) or np.any(np.abs(a[live]) > 1.0):
                raise ValueError("actions must lie in [-1, 1]² (v / v_max, ω / ω_max)")
            out = self._native.step_velocity(np.nan_to_num(a).clip(-1, 1).tolist(), resets)
        else:
            a = np.asarray(actions)
            if a.shape != (self.num_envs,) or a.dtype.kind not in "iu":
                raise ValueError(f"actions must be {self.num_envs} integers in 0..8, got {actions!r}")
            if a.min() < 0 or a.max() >= 8:
                raise ValueError(f"actions must be in 0..8 (E, NE, N, NW, W, SW, S, SE), got {a.tolist()}")
            out = self._native.step(a.tolist(), resets)
        obs, rewards, terminated, truncated, infos = self._result(out)
        self._autoreset = terminated | truncated
        return obs, rewards, terminated, truncated, infos

    def close_extras(self, **kwargs):
        pass
