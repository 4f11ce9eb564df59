#!/usr/bin/env python3
"""Python client throughput: environment steps (actions) per second at 1, 16 and 256
environments per session against a real mpdqn-env-server on loopback, beside the C++ client's
figures from mpdqn-bench-env (Grpc/platform-v1/N: the same Session stream, its server in the
benchmark's process) run in the same sitting. Requests are pre-drawn (64 rounds), as in the
C++ benchmark, so the figures are the client and transport, not the random draws.

    /usr/bin/python3 python/examples/bench_client.py [--build build] [--seconds 5] [--out FILE.jsonl]
"""
import argparse
import json
import os
import re
import socket
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(REPO, "python"))
import mpdqn  # noqa: E402


def python_rate(target, domain, n, seconds):
    client = mpdqn.connect(target)
    with client.make_vec(domain, n, seed=7) as env:
        spec = env.spec
        rng = np.random.default_rng(1)
        rounds = [(rng.integers(0, spec.num_actions, n),
                   rng.uniform(spec.parameter_low, spec.parameter_high,
                               (n, spec.parameter_size)).astype(np.float32)) for _ in range(64)]
        env.reset()
        for i in range(10):  # warm-up
            env.step(*rounds[i % 64])
        steps, start = 0, time.perf_counter()
        while time.perf_counter() - start < seconds:
            env.step(*rounds[steps % 64])
            steps += 1
        elapsed = time.perf_counter() - start
    client.close()
    return steps * n / elapsed


def cpp_rates(build, domain, sizes, seconds):
    bench = os.path.join(build, "tools", "bench", "mpdqn-bench-env")
    pattern = "|".join(str(n) for n in sizes)
    out = subprocess.run([bench, f"--benchmark_filter=^Grpc/{domain}-v1/({pattern})/",
                          f"--benchmark_min_time={seconds}", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    rates = {}
    for b in json.loads(out)["benchmarks"]:
        m = re.match(rf"Grpc/{domain}-v1/(\d+)/", b["name"])
        if m:
            rates[int(m.group(1))] = b["actions/s"]
    return rates


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--build", default=os.path.join(REPO, "build"))
    p.add_argument("--domain", default="platform")
    p.add_argument("--seconds", type=float, default=5.0)
    p.add_argument("--out")
    a = p.parse_args()
    sizes = [1, 16, 256]
    with tempfile.TemporaryDirectory() as d:
        port_file = os.path.join(d, "port")
        server = subprocess.Popen([os.path.join(a.build, "env_server", "mpdqn-env-server"),
                                   "--port=0", f"--port_file={port_file}"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            for _ in range(200):
                if os.path.exists(port_file):
                    break
                time.sleep(0.05)
            target = f"127.0.0.1:{int(open(port_file).read())}"
            py = {n: python_rate(target, a.domain, n, a.seconds) for n in sizes}
        finally:
            server.terminate()
            server.wait()
    cpp = cpp_rates(a.build, a.domain, sizes, a.seconds)
    print(f"{'envs':>6} {'python actions/s':>17} {'C++ actions/s':>14} {'python / C++':>13}")
    rows = []
    for n in sizes:
        ratio = py[n] / cpp[n] if cpp.get(n) else float("nan")
        print(f"{n:>6} {py[n]:>17.0f} {cpp.get(n, float('nan')):>14.0f} {ratio:>13.3f}")
        rows.append({"kind": "python_client_bench", "domain": a.domain, "num_envs": n,
                     "python_actions_per_s": round(py[n], 1),
                     "cpp_actions_per_s": round(cpp.get(n, float("nan")), 1),
                     "ratio": round(ratio, 4), "seconds": a.seconds,
                     "machine": socket.gethostname(),
                     "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())})
    if a.out:
        with open(a.out, "a") as f:
            for r in rows:
                f.write(json.dumps(r) + "\n")


if __name__ == "__main__":
    main()
