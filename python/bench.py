"""Steps per second from Python: one gundamq environment and the native
vector environment (N = 1, 2, 4, 8, 16 by default) in both modes, beside
MiniGrid's MiniGrid-Empty-16x16-v0 on the same machine when the `minigrid`
package is installed (`pip install minigrid`).

    python python/bench.py [--seconds S] [--scenario NAME] [--num-envs 1,2,4,8,16] [--json]

Every environment is driven by uniformly random actions drawn beforehand
(so the figure is the environment's, not the sampler's), through
`gymnasium.make` and its default wrappers, resetting on episode ends.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time

# This file sits beside the package's sources (which lack the built
# extension): import the installed package, not the folder.
_here = os.path.dirname(os.path.abspath(__file__))
sys.path = [p for p in sys.path if os.path.abspath(p or os.curdir) != _here]

import gymnasium  # noqa: E402
import numpy as np  # noqa: E402

import gundamq  # noqa: E402,F401  (registers the environments)
from gundamq.vector import NavVectorEnv  # noqa: E402


def single(env, seconds: float, actions) -> float:
    env.reset(seed=0)
    n, k = 0, 0
    start = time.perf_counter()
    while True:
        for a in actions:
            _, _, terminated, truncated, _ = env.step(a)
            n += 1
            if terminated or truncated:
                k += 1
                env.reset(seed=k)
        if time.perf_counter() - start >= seconds:
            return n / (time.perf_counter() - start)


def vector(env, seconds: float, actions) -> float:
    env.reset(seed=0)
    n = 0
    start = time.perf_counter()
    while True:
        for a in actions:
            env.step(a)
            n += env.num_envs
        if time.perf_counter() - start >= seconds:
            return n / (time.perf_counter() - start)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seconds", type=float, default=5.0, help="per measurement (default 5)")
    p.add_argument("--scenario", default="empty", help="gundamq scenario (default: empty)")
    p.add_argument(
        "--num-envs", default="1,2,4,8,16", help="the vector environment's sizes, comma-separated (default 1,2,4,8,16)"
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    args = p.parse_args()
    if not args.seconds > 0:
        p.error("--seconds must be above 0")
    try:
        sizes = [int(n) for n in args.num_envs.split(",")]
    except ValueError:
        p.error(f"--num-envs takes comma-separated integers, got {args.num_envs!r}")
    if not all(1 <= n <= 1024 for n in sizes):
        p.error(f"--num-envs: each size must be in 1..=1024, got {args.num_envs!r}")
    rng = np.random.default_rng(0)
    one = [int(a) for a in rng.integers(0, 8, 1000)]
    results = {}
    for mode in ("grid", "continuous"):
        env = gymnasium.make("gundamq/Nav-v0", scenario=args.scenario, mode=mode)
        results[f"gundamq {mode}, 1 env"] = single(env, args.seconds, one)
        for n in sizes:
            actions = [rng.integers(0, 8, n) for _ in range(max(1, 1600 // n))]
            results[f"gundamq {mode}, NavVectorEnv({n})"] = vector(
                NavVectorEnv(n, scenario=args.scenario, mode=mode), args.seconds, actions
            )
    box = [rng.uniform(-1, 1, 2).astype(np.float32) for _ in range(1000)]
    env = gymnasium.make("gundamq/NavContinuous-v0", scenario=args.scenario)
    results["gundamq NavContinuous-v0 (Box), 1 env"] = single(env, args.seconds, box)
    try:
        import minigrid  # noqa: F401

        mg = gymnasium.make("MiniGrid-Empty-16x16-v0")
        results["MiniGrid-Empty-16x16-v0, 1 env"] = single(mg, args.seconds, [int(a) % 3 for a in one])
    except ImportError:
        results["MiniGrid-Empty-16x16-v0, 1 env"] = None
    machine = f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"
    if args.json:
        print(json.dumps({"scenario": args.scenario, "machine": machine, "steps_per_second": results}))
        return
    print(f"steps/s from Python on {machine} (scenario {args.scenario}, {args.seconds:g} s each)")
    for name, rate in results.items():
        print(f"  {name:<42} {'not installed' if rate is None else f'{rate:>10,.0f}'}")


if __name__ == "__main__":
    main()
