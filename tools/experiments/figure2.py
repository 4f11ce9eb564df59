#!/usr/bin/env python3
"""Figure 2 from mpdqn-sensitivity's JSON files (tools/experiments/figure2.sh): per agent,
every action's Q-value in one Platform state where *run* is the greedy action, as the leap
parameter is swept over its range (the other parameters at the actor's values; a dashed line
at the actor's own leap value), with the share of (state, swept action j) pairs in which
sweeping j's parameters changes which of the other actions is best (mpdqn-sensitivity) in the
panel's title.

    /usr/bin/python3 tools/experiments/figure2.py docs/results/figure2/*.json --out docs/figure2.png
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ACTIONS = ["run", "hop", "leap"]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("files", nargs="+")
    p.add_argument("--out", default="docs/figure2.png")
    a = p.parse_args()
    runs = [json.load(open(f)) for f in a.files]
    order = {"pdqn": 0, "mpdqn": 1, "spdqn": 2}
    runs.sort(key=lambda r: (order.get(r["algorithm"], 9), len(r["label"]), r["label"]))
    fig, axes = plt.subplots(1, len(runs), figsize=(4.2 * len(runs), 3.6), squeeze=False)
    for ax, r in zip(axes[0], runs):
        f = r.get("figure")
        share = r["flipped_pairs"] / r["pairs"] if r["pairs"] else 0.0
        ax.set_title(f"{r['label']}\nflips: {r['flipped_pairs']}/{r['pairs']} ({share:.1%}); "
                     f"greedy return {r['mean_return']:.2f}", fontsize=9)
        if not f:
            ax.text(0.5, 0.5, "no state with the greedy action", ha="center", transform=ax.transAxes)
            continue
        for k, q in enumerate(f["q"]):
            ax.plot(f["values"], q, label=f"Q({ACTIONS[k] if k < 3 else k})", lw=1.3)
        ax.axvline(f["actor_params"][f["sweep_param"]], color="grey", ls="--", lw=1)
        ax.set_xlabel("leap parameter (scaled to [-1, 1])")
        ax.set_ylabel("Q")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Figure 2: Q-values in a Platform state where run is greedy, sweeping the leap parameter", fontsize=10)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"[figure2] wrote {a.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
