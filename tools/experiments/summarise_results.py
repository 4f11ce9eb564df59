#!/usr/bin/env python3
"""Summarises paper_results.sh output: mean ± std over seeds of the final greedy evaluation.

    tools/experiments/summarise_results.py runs/paper-results-*/results.jsonl
"""
import json
import statistics
import sys
from collections import defaultdict

rows = defaultdict(list)
for path in sys.argv[1:]:
    with open(path) as f:
        for line in f:
            r = json.loads(line)
            rows[(r["domain"], r["algorithm"])].append(r)


def ms(values):
    if len(values) == 1:
        return f"{values[0]:.3f}"
    return f"{statistics.mean(values):.3f} ± {statistics.stdev(values):.3f}"


print("| domain | algorithm | seeds | train episodes | greedy return (1000 ep.) | P(goal) | wall time per run (s) |")
print("|---|---|---|---|---|---|---|")
for (domain, algorithm), rs in sorted(rows.items()):
    rets = [r["eval"]["mean_return"] for r in rs]
    goals = [r["eval"]["p_goal"] for r in rs]
    walls = [r["wall_s"] for r in rs]
    eps = sorted({r["eval"]["train_episodes"] for r in rs})
    seeds = ",".join(str(r["seed"]) for r in rs)
    print(f"| {domain} | {algorithm} | {seeds} | {'/'.join(map(str, eps))} | {ms(rets)} | {ms(goals)} | {statistics.mean(walls):.0f} |")
