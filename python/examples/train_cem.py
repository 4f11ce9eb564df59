#!/usr/bin/env python3
"""Trains a small agent in Python against an env server: the cross-entropy method over a
linear policy (discrete action = argmax of W_a·s, parameters = tanh(W_p·s)), numpy only.
Each generation evaluates `population` policies on `episodes_per` episodes each, in one
vector-environment session, keeps the best fifth and refits the Gaussian over the weights.
Prints the population's mean return per generation and the final greedy return.

    build/env_server/mpdqn-env-server --port 50051 &
    PYTHONPATH=python python3 python/examples/train_cem.py --generations 60
"""
import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import mpdqn  # noqa: E402


def act(weights, obs, spec):
    """weights: (n, K + P, S + 1) — one linear policy per environment."""
    x = np.concatenate([obs, np.ones((obs.shape[0], 1), dtype=np.float32)], axis=1)
    out = np.einsum("nos,ns->no", weights, x)
    k = spec.num_actions
    return np.argmax(out[:, :k], axis=1), np.tanh(out[:, k:])


def evaluate(env, weights, episodes_per, spec):
    """Mean return of each of the n policies (environment i runs policy i) over its episodes."""
    n = weights.shape[0]
    totals = np.zeros(n)
    counts = np.zeros(n, dtype=int)
    obs = env.reset()
    while (counts < episodes_per).any():
        actions, params = act(weights, obs, spec)
        obs, _, _, _, info = env.step(actions, params)
        for i in np.flatnonzero(info["_final_observation"]):
            if counts[i] < episodes_per:
                totals[i] += info["episode_return"][i]
                counts[i] += 1
    return totals / episodes_per


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--target", default="127.0.0.1:50051")
    p.add_argument("--domain", default="platform")
    p.add_argument("--generations", type=int, default=60)
    p.add_argument("--population", type=int, default=128)
    p.add_argument("--episodes_per", type=int, default=3)
    p.add_argument("--seed", type=int, default=1)
    a = p.parse_args()
    client = mpdqn.connect(a.target)
    rng = np.random.default_rng(a.seed)
    options = {"scale_actions": True, "scale_observations": True}
    spec = client.spec(a.domain, **options)
    shape = (spec.num_actions + spec.parameter_size, spec.observation_size + 1)
    mean, std = np.zeros(shape), np.ones(shape)
    elite = max(2, a.population // 5)
    start = time.time()
    with client.make_vec(a.domain, a.population, seed=a.seed, options=options) as env:
        for g in range(a.generations):
            weights = mean + std * rng.standard_normal((a.population,) + shape)
            scores = evaluate(env, weights, a.episodes_per, spec)
            best = weights[np.argsort(scores)[-elite:]]
            mean, std = best.mean(axis=0), best.std(axis=0) + 0.02
            print(f"generation {g + 1:3d}: population mean return {scores.mean():.4f}, "
                  f"best {scores.max():.4f}, {time.time() - start:.1f} s", flush=True)
    with client.make_vec(a.domain, 100, seed=a.seed + 10_000, options=options) as env:
        greedy = evaluate(env, np.broadcast_to(mean, (100,) + shape).copy(), 1, spec)
    print(f"{a.domain}: CEM mean policy, greedy return over 100 episodes (seeds "
          f"{a.seed + 10_000}..): {greedy.mean():.4f} ± {greedy.std():.4f}")


if __name__ == "__main__":
    main()
