"""DQN on gundamq/Nav-v0, CleanRL style: the whole algorithm in one file,
top to bottom, every hyperparameter a flag with its default shown.

A small convolutional Q-network reads the newest frame of the observation
(the 16×16 window and coarse layers, 5 channels) and the goal vector, and
learns to reach the goal on random maps in grid mode (0.25 m cells, start
and goal in opposite corners), on a curriculum of (density, side) stages:
an empty 4 m room, then 5 m at 5 %, 6 m at 10 % and 8 m at 15 %. Every
`--eval-every` steps the policy (ε = 0.05, DQN's evaluation protocol)
drives 20 held-out maps (seeds 100 000+, never trained on) of the current
stage and of the last one; the learning curve goes to `--curve`.

    pip install ./python
    pip install torch            # CPU is enough; see examples/README.md
    python python/examples/dqn.py

Not part of the test suite (the tests do not need PyTorch).
"""

from __future__ import annotations

import argparse
import csv
import random
import time
from collections import deque

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

import gundamq  # noqa: F401  (registers the environments)
from gundamq.vector import NavVectorEnv


def parse_args():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seed", type=int, default=1, help="seeds torch, numpy, random and the maps")
    p.add_argument("--total-steps", type=int, default=80_000, help="environment steps, all environments together")
    p.add_argument("--num-envs", type=int, default=4, help="environments stepped together (NavVectorEnv)")
    p.add_argument("--stages", default="0:4,0.05:5,0.10:6,0.15:8",
                   help="curriculum DENSITY:SIDE (m) stages, equal shares of the steps; the last is evaluated")
    p.add_argument("--max-episode-steps", type=int, default=150, help="truncate episodes (0.25 m cells)")
    p.add_argument("--learning-rate", type=float, default=1e-3)
    p.add_argument("--buffer-size", type=int, default=50_000)
    p.add_argument("--gamma", type=float, default=0.97)
    p.add_argument("--tau", type=float, default=1.0, help="target network update rate (1 = hard copy)")
    p.add_argument("--target-every", type=int, default=1_000, help="steps between target updates")
    p.add_argument("--batch-size", type=int, default=128)
    p.add_argument("--start-e", type=float, default=1.0)
    p.add_argument("--end-e", type=float, default=0.05)
    p.add_argument("--exploration-fraction", type=float, default=0.2, help="share of the steps ε decays over")
    p.add_argument("--learning-starts", type=int, default=2_000)
    p.add_argument("--train-every", type=int, default=4, help="environment steps per gradient step")
    p.add_argument("--reward-scale", type=float, default=0.2, help="the env's rewards (goal +200) times this")
    p.add_argument("--eval-every", type=int, default=5_000)
    p.add_argument("--eval-episodes", type=int, default=20)
    p.add_argument("--eval-epsilon", type=float, default=0.05, help="DQN's evaluation ε (gundamq eval's too)")
    p.add_argument("--curve", default="dqn-curve.csv", help="learning curve CSV")
    p.add_argument("--threads", type=int, default=2, help="torch CPU threads")
    return p.parse_args()


def features(obs) -> tuple[np.ndarray, np.ndarray]:
    """The newest frame's 5 layers and its velocity and goal vectors."""
    grid = np.concatenate([obs["window"][:, -1], obs["coarse"][:, -1]], axis=1)
    vec = np.concatenate([obs["velocity"][:, -1], obs["goal"][:, -1]], axis=1)
    return grid.astype(np.float32), vec.astype(np.float32)


class QNetwork(nn.Module):
    def __init__(self, actions: int = 8):
        super().__init__()
        self.conv = nn.Sequential(
            nn.Conv2d(5, 32, 3, padding=1), nn.ReLU(), nn.MaxPool2d(2),  # 8×8
            nn.Conv2d(32, 64, 3, padding=1), nn.ReLU(), nn.MaxPool2d(2),  # 4×4
            nn.Flatten(),
        )
        self.head = nn.Sequential(nn.Linear(64 * 16 + 6, 256), nn.ReLU(), nn.Linear(256, actions))

    def forward(self, grid, vec):
        return self.head(torch.cat([self.conv(grid), vec], dim=1))


class ReplayBuffer:
    """Uniform replay of (grid, vec, action, reward, next grid, next vec, done)."""

    def __init__(self, size: int):
        self.size, self.n, self.i = size, 0, 0
        self.grid = np.zeros((size, 5, 16, 16), np.float32)
        self.vec = np.zeros((size, 6), np.float32)
        self.next_grid = np.zeros_like(self.grid)
        self.next_vec = np.zeros_like(self.vec)
        self.action = np.zeros(size, np.int64)
        self.reward = np.zeros(size, np.float32)
        self.done = np.zeros(size, np.float32)

    def add(self, g, v, a, r, ng, nv, d):
        k = self.i
        self.grid[k], self.vec[k], self.action[k], self.reward[k] = g, v, a, r
        self.next_grid[k], self.next_vec[k], self.done[k] = ng, nv, d
        self.i, self.n = (k + 1) % self.size, min(self.n + 1, self.size)

    def sample(self, batch: int, rng: np.random.Generator):
        k = rng.integers(0, self.n, batch)
        t = torch.from_numpy
        return (t(self.grid[k]), t(self.vec[k]), t(self.action[k]), t(self.reward[k]),
                t(self.next_grid[k]), t(self.next_vec[k]), t(self.done[k]))


def linear_schedule(start: float, end: float, duration: float, t: int) -> float:
    return max(end, start + (end - start) * t / duration)


def evaluate(q: QNetwork, scenario: str, episodes: int, max_steps: int, epsilon: float) -> float:
    """Success on held-out maps (seeds 100 000 + k), ε-greedy at DQN's
    evaluation ε (its draws seeded, so the score is reproducible)."""
    env = NavVectorEnv(episodes, scenario=scenario, max_episode_steps=max_steps)
    obs, _ = env.reset(seed=100_000)
    rng = np.random.default_rng(100_000)
    done = np.zeros(episodes, bool)
    reached = np.zeros(episodes, bool)
    while not done.all():
        with torch.no_grad():
            g, v = features(obs)
            actions = q(torch.from_numpy(g), torch.from_numpy(v)).argmax(1).numpy()
        explore = rng.random(episodes) < epsilon
        actions = np.where(explore, rng.integers(0, 8, episodes), actions)
        obs, _, terminated, truncated, info = env.step(actions)
        reached |= ~done & info["reached"]
        done |= terminated | truncated
    return float(reached.mean())


def main():
    args = parse_args()
    random.seed(args.seed)
    np.random.seed(args.seed)
    torch.manual_seed(args.seed)
    torch.set_num_threads(args.threads)
    rng = np.random.default_rng(args.seed)
    stages = [f"random:{s.strip()}" for s in args.stages.split(",")]
    stage_steps = args.total_steps // len(stages)

    q, target = QNetwork(), QNetwork()
    target.load_state_dict(q.state_dict())
    optimizer = torch.optim.Adam(q.parameters(), lr=args.learning_rate)
    buffer = ReplayBuffer(args.buffer_size)
    curve = open(args.curve, "w", newline="")
    log = csv.writer(curve)
    log.writerow(["step", "stage", "train_success_last100", "eval_success_this_stage", "eval_success_last_stage", "wall_s"])
    recent: deque = deque(maxlen=100)
    start = time.time()
    step, stage = 0, -1
    env = None
    while step < args.total_steps:
        if step // stage_steps != stage and step // stage_steps < len(stages):
            stage = step // stage_steps
            env = NavVectorEnv(args.num_envs, scenario=stages[stage], max_episode_steps=args.max_episode_steps)
            obs, _ = env.reset(seed=args.seed * 1_000_000 + stage * 10_000)
            ended = np.zeros(args.num_envs, bool)
        epsilon = linear_schedule(args.start_e, args.end_e, args.exploration_fraction * args.total_steps, step)
        g, v = features(obs)
        with torch.no_grad():
            greedy = q(torch.from_numpy(g), torch.from_numpy(v)).argmax(1).numpy()
        explore = rng.random(args.num_envs) < epsilon
        actions = np.where(explore, rng.integers(0, 8, args.num_envs), greedy)
        next_obs, rewards, terminated, truncated, info = env.step(actions)
        ng, nv = features(next_obs)
        for i in range(args.num_envs):
            if ended[i]:
                continue  # this step was the next-step autoreset: no transition
            buffer.add(g[i], v[i], actions[i], rewards[i] * args.reward_scale, ng[i], nv[i], float(terminated[i]))
            if terminated[i] or truncated[i]:
                recent.append(bool(info["reached"][i]))
        ended = terminated | truncated
        obs = next_obs
        step += args.num_envs

        if step > args.learning_starts and step % args.train_every < args.num_envs:
            bg, bv, ba, br, bng, bnv, bd = buffer.sample(args.batch_size, rng)
            with torch.no_grad():
                best = target(bng, bnv).max(1).values
                td_target = br + args.gamma * best * (1.0 - bd)
            value = q(bg, bv).gather(1, ba.unsqueeze(1)).squeeze(1)
            loss = F.smooth_l1_loss(value, td_target)
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
        if step % args.target_every < args.num_envs:
            for tp, qp in zip(target.parameters(), q.parameters()):
                tp.data.copy_(args.tau * qp.data + (1.0 - args.tau) * tp.data)
        if step % args.eval_every < args.num_envs or step >= args.total_steps:
            here = evaluate(q, stages[stage], args.eval_episodes, args.max_episode_steps, args.eval_epsilon)
            score = evaluate(q, stages[-1], args.eval_episodes, args.max_episode_steps, args.eval_epsilon)
            train = float(np.mean(recent)) if recent else float("nan")
            log.writerow([step, stages[stage], f"{train:.3f}", f"{here:.3f}", f"{score:.3f}", f"{time.time() - start:.0f}"])
            curve.flush()
            print(f"step {step:>7}  {stages[stage]:<16}  ε {epsilon:.2f}  train success {train:.2f}  "
                  f"held-out: this stage {here:.2f}, last stage {score:.2f}  {time.time() - start:.0f} s", flush=True)
    curve.close()


if __name__ == "__main__":
    main()
