#!/usr/bin/env python3
"""Figure 4 of the paper from tools/experiments/table1.sh's curve files: per domain, every
algorithm's running average of the training score — return on Platform and HFO, P(goal) on
Goal — over the last 5000 episodes, *including* exploration, mean over the seeds with the
standard error shaded (as the paper draws it); beside it the same algorithms' periodic greedy
evaluations (100 episodes, ε = 0, no parameter noise; mean ± standard error over seeds), which
the paper does not show. The curve files hold 100-episode block means, so the window is 50
blocks (the first points average fewer).

It also prints the learning speed behind the paper's "MP-DQN learns significantly faster than
P-DQN": per domain and algorithm, the mean training score (exploration included) over the first
quarter of the budget and over all of it (the area under the training curve), mean ± std over
seeds, and MP-DQN against P-DQN with Welch's test (table1_summary.welch) and a bootstrap 95 %
interval.

    /usr/bin/python3 tools/experiments/figure4.py [docs/results/table1/curves] [--out docs/figure4.png]
        [--window 5000] [--domains "platform goal hfo"]
"""
import argparse
import glob
import json
import os
import sys

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from table1_summary import bootstrap_ci, welch  # noqa: E402

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
NAMES = {"qpamdp": "Q-PAMDP", "paddpg": "PA-DDPG", "pdqn": "P-DQN", "spdqn": "SP-DQN", "mpdqn": "MP-DQN"}
COLOURS = {"qpamdp": "tab:purple", "paddpg": "tab:red", "pdqn": "tab:blue", "spdqn": "tab:orange",
           "mpdqn": "tab:green"}
TITLES = {"platform": "Platform", "goal": "Robot Soccer Goal", "hfo": "Half Field Offense"}


def running(blocks, window_blocks):
    c = np.cumsum(np.insert(np.asarray(blocks, dtype=float), 0, 0.0))
    out = np.empty(len(blocks))
    for i in range(len(blocks)):
        lo = max(0, i + 1 - window_blocks)
        out[i] = (c[i + 1] - c[lo]) / (i + 1 - lo)
    return out


def mean_se(rows):
    """Mean and standard error over runs, on the common prefix."""
    n = min(len(r) for r in rows)
    a = np.array([r[:n] for r in rows])
    se = a.std(axis=0, ddof=1) / np.sqrt(len(rows)) if len(rows) > 1 else np.zeros(n)
    return a.mean(axis=0), se


def train_field(domain):
    """The curve files' training score the paper plots: P(goal) on Goal, return elsewhere."""
    return "train_goal" if domain == "goal" else "train_return"


def learning_speed(runs, domains):
    """Markdown: mean training score over the first quarter and the whole budget, per
    algorithm, and MP-DQN against P-DQN."""
    out = ["| domain | algorithm | seeds | training score, first quarter | whole budget |",
           "|---|---|---|---|---|"]
    tests = []
    for domain in domains:
        field = train_field(domain)
        speed = {}
        for algorithm in NAMES:
            rs = runs.get((domain, algorithm))
            if not rs:
                continue
            n = min(len(r[field]) for r in rs)
            q = [float(np.mean(r[field][:max(1, n // 4)])) for r in rs]
            w = [float(np.mean(r[field][:n])) for r in rs]
            speed[algorithm] = (q, w)
            cells = [f"{np.mean(v):.3f} ± {np.std(v, ddof=1):.3f}" if len(v) > 1 else f"{v[0]:.3f}" for v in (q, w)]
            out.append(f"| {TITLES.get(domain, domain)} | {NAMES[algorithm]} | {len(rs)} | {cells[0]} | {cells[1]} |")
        if all(k in speed and len(speed[k][0]) >= 2 for k in ("mpdqn", "pdqn")):
            for i, part in enumerate(("first quarter", "whole budget")):
                x, y = speed["mpdqn"][i], speed["pdqn"][i]
                _, _, pv = welch(x, y)
                lo, hi = bootstrap_ci(x, y)
                tests.append(f"* {TITLES.get(domain, domain)}, {part}: MP-DQN − P-DQN = "
                             f"{np.mean(x) - np.mean(y):+.3f}, Welch p = {pv:.3f}, bootstrap 95 % "
                             f"interval [{lo:+.3f}, {hi:+.3f}] ({len(x)} vs {len(y)} seeds)")
    return "\n".join(out + [""] + tests)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("curves", nargs="?", default=os.path.join(REPO, "docs", "results", "table1", "curves"))
    p.add_argument("--out", default=os.path.join(REPO, "docs", "figure4.png"))
    p.add_argument("--window", type=int, default=5000)
    p.add_argument("--domains", default="platform goal hfo")
    a = p.parse_args()
    files = sorted(glob.glob(os.path.join(a.curves, "*.json")))
    if not files:
        sys.exit(f"figure4: no curve files in {a.curves} (tools/experiments/table1.sh writes them)")
    runs = {}
    for f in files:
        c = json.load(open(f))
        # Table 1 runs only: an ablation's curve (table1.sh --tag) is <domain>_<algorithm>_<tag>_seed<k>.
        if c.get("tag") or os.path.basename(f) != f"{c['domain']}_{c['algorithm']}_seed{c['seed']}.json":
            continue
        runs.setdefault((c["domain"], c["algorithm"]), []).append(c)
    domains = [d for d in a.domains.split() if any(k[0] == d for k in runs)]
    fig, axes = plt.subplots(len(domains), 2, figsize=(12, 3.6 * len(domains)), squeeze=False)
    for row, domain in enumerate(domains):
        goal = domain == "goal"
        what = "P(goal)" if goal else "return"
        left, right = axes[row]
        for algorithm in NAMES:
            rs = runs.get((domain, algorithm))
            if not rs:
                continue
            block = rs[0]["block"]
            label = f"{NAMES[algorithm]} ({len(rs)} seed{'s' if len(rs) > 1 else ''})"
            series = [running(r[train_field(domain)], max(1, a.window // block)) for r in rs]
            m, se = mean_se(series)
            x = (np.arange(len(m)) + 1) * block
            left.plot(x, m, color=COLOURS[algorithm], label=label, lw=1.2)
            left.fill_between(x, m - se, m + se, color=COLOURS[algorithm], alpha=0.25, lw=0)
            evals = [r["evals"] for r in rs if r["evals"]]
            if evals:
                n = min(len(e) for e in evals)
                ex = np.array([e[0] for e in evals[0][:n]])
                m, se = mean_se([[v[2] if goal else v[1] for v in e[:n]] for e in evals])
                right.plot(ex, m, color=COLOURS[algorithm], label=label, lw=1.2, marker=".", ms=3)
                right.fill_between(ex, m - se, m + se, color=COLOURS[algorithm], alpha=0.25, lw=0)
        left.set_title(f"{TITLES.get(domain, domain)}: training {what}, running mean over {a.window} episodes")
        right.set_title(f"{TITLES.get(domain, domain)}: greedy evaluations (100 episodes each)")
        for ax in (left, right):
            ax.set_xlabel("training episodes")
            ax.set_ylabel(what)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, loc="lower right")
    fig.suptitle("Figure 4: mean over seeds, shaded ± one standard error", fontsize=10)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(learning_speed(runs, domains))
    print(f"[figure4] wrote {a.out} ({sum(len(v) for v in runs.values())} runs: " +
          ", ".join(f"{d} {NAMES[k]} ×{len(v)}" for (d, k), v in sorted(runs.items())) + ")")


if __name__ == "__main__":
    main()
