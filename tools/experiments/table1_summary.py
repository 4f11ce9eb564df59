#!/usr/bin/env python3
"""Table 1 from tools/experiments/table1.sh's results, beside the paper's values.

Prints, per algorithm, mean ± std over seeds (and the number of seeds) of the greedy score on
each domain — Platform: return; Goal: P(goal); HFO: P(goal) and steps to goal (per goal
episode) — next to the paper's Table 1 (read from ../shared/spec/results.md). With --write
FILE, the table also replaces the part of FILE between <!-- table1:begin --> and
<!-- table1:end --> (appended when the markers are missing).

    /usr/bin/python3 tools/experiments/table1_summary.py [docs/results/table1/results.jsonl]
        [--spec ../shared/spec/results.md] [--write docs/results.md]
"""
import argparse
import json
import os
import re
import statistics
import sys
from collections import defaultdict

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
NAMES = {"qpamdp": "Q-PAMDP", "paddpg": "PA-DDPG", "pdqn": "P-DQN", "spdqn": "SP-DQN", "mpdqn": "MP-DQN"}
COLUMNS = [("platform", "greedy_return_mean", "Platform: return"),
           ("goal", "p_goal", "Goal: P(goal)"),
           ("hfo", "p_goal", "HFO: P(goal)"),
           ("hfo", "steps_to_goal", "HFO: steps to goal")]


def paper_table(spec):
    """{algorithm name: [4 cells]} from the spec's Table 1."""
    rows = {}
    if not os.path.exists(spec):
        return rows
    for line in open(spec):
        cells = [c.strip().replace("*", "") for c in line.strip().strip("|").split("|")]
        if len(cells) == 5 and cells[0] in NAMES.values():
            rows[cells[0]] = cells[1:]
    return rows


def cell(values):
    if not values:
        return "—"
    if len(values) == 1:
        return f"{values[0]:.3f} (1 seed)"
    return f"{statistics.mean(values):.3f} ± {statistics.stdev(values):.3f} ({len(values)} seeds)"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("results", nargs="?", default=os.path.join(REPO, "docs", "results", "table1", "results.jsonl"))
    p.add_argument("--spec", default=os.path.join(REPO, "..", "shared", "spec", "results.md"))
    p.add_argument("--write")
    a = p.parse_args()
    runs = defaultdict(list)  # (domain, algorithm) → rows, one per seed (the newest line wins)
    latest = {}
    for line in open(a.results):
        if line.strip():
            r = json.loads(line)
            latest[(r["domain"], r["algorithm"], r["seed"])] = r
    for (domain, algorithm, _), r in sorted(latest.items()):
        runs[(domain, algorithm)].append(r)
    paper = paper_table(a.spec)
    episodes = sorted({(r["domain"], r["episodes"]) for rs in runs.values() for r in rs})
    out = ["| algorithm | " + " | ".join(c[2] for c in COLUMNS) + " |",
           "|---|" + "---|" * len(COLUMNS)]
    for key, name in NAMES.items():
        ours = [cell([r[field] for r in runs.get((domain, key), [])]) for domain, field, _ in COLUMNS]
        theirs = paper.get(name, ["—"] * len(COLUMNS))
        if all(c == "—" for c in ours) and name not in paper:
            continue
        out.append(f"| {name} (ours) | " + " | ".join(ours) + " |")
        out.append(f"| {name} (paper) | " + " | ".join(theirs) + " |")
    out.append("")
    out.append("Budgets run: " + ", ".join(f"{d} {n} episodes" for d, n in episodes) +
               f". Greedy evaluation, 1000 episodes per run (ε = 0, no parameter noise). Source: "
               f"{os.path.relpath(a.results, REPO)}.")
    text = "\n".join(out)
    print(text)
    if a.write:
        block = f"<!-- table1:begin -->\n{text}\n<!-- table1:end -->"
        doc = open(a.write).read() if os.path.exists(a.write) else ""
        if "<!-- table1:begin -->" in doc and "<!-- table1:end -->" in doc:
            doc = re.sub(r"<!-- table1:begin -->.*?<!-- table1:end -->", lambda m: block, doc, flags=re.S)
        else:
            doc = doc.rstrip("\n") + "\n\n## Table 1 (tools/experiments/table1.sh)\n\n" + block + "\n"
        open(a.write, "w").write(doc)
        print(f"[table1_summary] wrote the table into {a.write}", file=sys.stderr)


if __name__ == "__main__":
    main()
