"""gundamq from Python: Gymnasium environments over gundamq's grid and
Rapier 2D physics worlds, its planners, and its comparison runs.

Importing the package registers the environments::

    import gymnasium, gundamq
    env = gymnasium.make("gundamq/Nav-v0", scenario="maze", mode="grid")
    obs, info = env.reset(seed=0)

- ``gundamq/Nav-v0``: ``Discrete(8)`` compass actions (E, NE, N, NW, W, SW,
  S, SE) in ``mode="grid"`` or ``"continuous"``.
- ``gundamq/NavContinuous-v0``: a ``Box(-1, 1, (2,))`` action
  ``(v / v_max, ω / ω_max)`` driving the physics robot for one control
  period.

``gundamq.plan`` runs one planner query and ``gundamq.compare`` a
comparison run; ``gundamq.vector.NavVectorEnv`` steps N environments on
worker threads.
"""

from __future__ import annotations

import gymnasium

from ._native import __version__
from .env import NavContinuousEnv, NavEnv
from .runs import compare, plan

__all__ = ["NavEnv", "NavContinuousEnv", "plan", "compare", "__version__"]


def _register() -> None:
    for env_id, entry in (
        ("gundamq/Nav-v0", "gundamq.env:NavEnv"),
        ("gundamq/NavContinuous-v0", "gundamq.env:NavContinuousEnv"),
    ):
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point=entry)


_register()
