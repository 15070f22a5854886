#!/usr/bin/env python3
"""Plots of a `gridtrace accuracy` run: python3 app/accuracy_plot.py DIR/accuracy.json

Writes next to the JSON, per accuracy knob, KNOB.png: error against GPU time, the Pareto front
(no other point both faster and more accurate) joined, the default circled; per speed knob,
KNOB.png: time (median, p95 whisker) and grid MiB per value, the default outlined.
Needs Debian's python3-matplotlib; `gridtrace accuracy` runs this script where it is installed.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def pareto(points):
    """Indices of the points no other point dominates (time and error both no worse, one better)."""
    front = []
    for i, p in enumerate(points):
        dominated = any(
            q["t"] <= p["t"] and q["e"] <= p["e"] and (q["t"] < p["t"] or q["e"] < p["e"])
            for j, q in enumerate(points)
            if j != i
        )
        if not dominated:
            front.append(i)
    return sorted(front, key=lambda i: points[i]["t"])


def accuracy_plot(knob, device, path):
    pts = [
        {"t": p["time_ms_median"], "p95": p["time_ms_p95"], "e": p["error"]["value"], "label": p["value"],
         "default": p["default"]}
        for p in knob["points"]
    ]
    fig, ax = plt.subplots(figsize=(7.0, 4.4), dpi=90)
    front = pareto(pts)
    ax.plot([pts[i]["t"] for i in front], [pts[i]["e"] for i in front], "-s", color="#2a7", lw=2, ms=11,
            zorder=1, label="Pareto front (no point both faster and more accurate)")
    seen = {}
    for p in pts:
        ax.errorbar([p["t"]], [p["e"]], xerr=[[0], [max(0.0, p["p95"] - p["t"])]], fmt="o", color="#236",
                    ms=6, capsize=3, zorder=2)
        # Points of equal error get their labels stacked, not overprinted.
        k = seen.get(p["e"], 0)
        seen[p["e"]] = k + 1
        ax.annotate(p["label"], (p["t"], p["e"]), textcoords="offset points", xytext=(6, 5 - 9 * k), fontsize=7)
    defaults = [p for p in pts if p["default"]]
    if defaults:
        ax.scatter([p["t"] for p in defaults], [p["e"] for p in defaults], s=260, facecolors="none",
                   edgecolors="#d22", linewidths=2, zorder=3, label="default (circled)")
    ax.set_xlabel("GPU time, ms (sum over cases of the median; whisker to p95)")
    metric = knob["metric"]
    ax.set_ylabel("%s (%s)" % (metric["name"], metric.get("unit", "")))
    if max(p["e"] for p in pts) > 0 and metric.get("unit") == "pixels":
        ax.set_yscale("symlog", linthresh=1)
        ax.set_ylim(bottom=-0.5)
    ax.set_title("%s\n%s" % (knob["title"], device), fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="best", markerscale=0.6)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def speed_plot(knob, device, path):
    pts = knob["points"]
    labels = [p["value"] for p in pts]
    x = range(len(pts))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(8.0, 3.6), dpi=90)
    med = [p["time_ms_median"] for p in pts]
    p95 = [max(0.0, p["time_ms_p95"] - p["time_ms_median"]) for p in pts]
    edge = ["#d22" if p["default"] else "#236" for p in pts]
    a1.bar(x, med, yerr=[[0] * len(pts), p95], color="#8ac", edgecolor=edge, linewidth=2, capsize=3)
    a1.set_ylabel("GPU time, ms (median; whisker to p95)")
    mib = [p.get("grid_bytes", 0) / 1048576.0 for p in pts]
    a2.bar(x, mib, color="#cb8", edgecolor=edge, linewidth=2)
    a2.set_ylabel("grid MiB")
    for a in (a1, a2):
        a.set_xticks(list(x))
        a.set_xticklabels(labels, rotation=30, ha="right", fontsize=7)
        a.grid(True, axis="y", alpha=0.3)
    fig.suptitle("%s (default outlined red)\n%s" % (knob["title"], device), fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: accuracy_plot.py DIR/accuracy.json")
    src = sys.argv[1]
    with open(src) as f:
        doc = json.load(f)
    out = os.path.dirname(os.path.abspath(src))
    device = "%s, %s, %s suite" % (doc["device"], doc["date"], doc["suite"])
    for name in doc["knob_order"]:
        knob = doc["knobs"][name]
        path = os.path.join(out, name + ".png")
        if knob["kind"] == "accuracy":
            accuracy_plot(knob, device, path)
        else:
            speed_plot(knob, device, path)
        print("wrote %s" % path)


if __name__ == "__main__":
    main()
