#!/usr/bin/env python3
"""A random policy on an env server through the Python client, with its mean return.

    build/env_server/mpdqn-env-server --port 50051 &
    PYTHONPATH=python python3 python/examples/random_agent.py --domain platform --episodes 1000
"""
import argparse
import sys
import os
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import mpdqn  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--target", default="127.0.0.1:50051")
    p.add_argument("--domain", default="platform")
    p.add_argument("--episodes", type=int, default=1000)
    p.add_argument("--num_envs", type=int, default=16)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--token_file")
    p.add_argument("--tls_ca")
    a = p.parse_args()
    client = mpdqn.connect(a.target, token_file=a.token_file, tls_ca=a.tls_ca)
    rng = np.random.default_rng(a.seed)
    returns, goals = [], 0
    start = time.time()
    with client.make_vec(a.domain, a.num_envs, seed=a.seed, options={"scale_actions": True}) as env:
        spec = env.spec
        env.reset()
        while len(returns) < a.episodes:
            actions = rng.integers(0, spec.num_actions, a.num_envs)
            params = rng.uniform(spec.parameter_low, spec.parameter_high, (a.num_envs, spec.parameter_size))
            _, _, _, _, info = env.step(actions, params)
            for i in np.flatnonzero(info["_final_observation"]):
                returns.append(info["episode_return"][i])
                goals += bool(info["goal_scored"][i])
    returns = np.array(returns[:a.episodes])
    print(f"{a.domain}: random policy, {len(returns)} episodes: mean return {returns.mean():.4f} "
          f"± {returns.std():.4f}, P(goal) {goals / len(returns):.3f}, {time.time() - start:.1f} s")


if __name__ == "__main__":
    main()
