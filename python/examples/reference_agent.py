#!/usr/bin/env python3
"""Runs a third-party agent written for gym-platform — the reference MP-DQN's
run_platform_pdqn.py (cycraig/MP-DQN), unmodified — against an mpdqn env server: the only
change is the environment it is handed (mpdqn.gym_compat's Platform-v0 in place of
gym-platform's). The reference and a gym 0.10 (or a stand-in of its core, spaces, seeding,
registration, TimeLimit and Monitor) are not part of this project: give their directories.

    build/env_server/mpdqn-env-server --port 50051 &
    /usr/bin/python3 python/examples/reference_agent.py --reference ../MP-DQN --gym ../gym-0.10 \\
        --target 127.0.0.1:50051 -- --multipass True --episodes 3000 --seed 1 \\
        --evaluation-episodes 500 --visualise False
Needs Debian's python3-torch and python3-click (the reference's own imports)."""
import argparse
import os
import runpy
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--reference", required=True, help="a checkout of cycraig/MP-DQN")
    p.add_argument("--gym", required=True, help="a directory holding the `gym` package (0.10)")
    p.add_argument("--target", default="127.0.0.1:50051")
    p.add_argument("--script", default="run_platform_pdqn.py")
    p.add_argument("args", nargs=argparse.REMAINDER, help="after --: the script's own options")
    a = p.parse_args()
    args = a.args[1:] if a.args[:1] == ["--"] else a.args
    sys.path[:0] = [os.path.join(HERE, ".."), a.gym, a.reference]
    import mpdqn.gym_compat as compat
    compat.install_gym_platform(a.target)
    print(f"[reference_agent] {a.script} {' '.join(args)} against the env server at {a.target}",
          flush=True)
    sys.argv = [a.script] + args
    runpy.run_path(os.path.join(a.reference, a.script), run_name="__main__")


if __name__ == "__main__":
    main()
