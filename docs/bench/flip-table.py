#!/usr/bin/env python3
"""Prints, for each case of bench JSON files, the frame time of a flip variant over its base
variant (time with the switch flipped / time with the device's default), one column per file
(rounds), and the geometric mean per pair over the cases.

  flip-table.py FLIP BASE[,FLIP2:BASE2...] SUITE.json [SUITE2.json ...]
  e.g. flip-table.py texel-flip:default,primary-texel-flip:primary-default r1.json r2.json
"""
import json, math, sys

def key(r):
    return (r["scene"], r.get("view", ""), f'{r["width"]}x{r["height"]}')

def main():
    pairs = [p.split(":") for p in sys.argv[1].split(",")]
    runs = []
    for f in sys.argv[2:]:
        rows = json.load(open(f))
        runs.append({(key(r), r["variant"]): r["frame_ms_median"] for r in rows})
    cases = []
    for (k, v) in runs[0]:
        if k not in cases:
            cases.append(k)
    print("| scene | view | res | " + " | ".join(f"{a} / {b} r{i + 1}" for a, b in pairs for i in range(len(runs))) + " |")
    print("|---|---|---|" + "---:|" * (len(pairs) * len(runs)))
    logs = {(a, i): [] for a, _ in pairs for i in range(len(runs))}
    for k in cases:
        cells = []
        for a, b in pairs:
            for i, run in enumerate(runs):
                fa, fb = run.get((k, a)), run.get((k, b))
                if fa and fb:
                    cells.append(f"{fa / fb:.2f}")
                    logs[(a, i)].append(math.log(fa / fb))
                else:
                    cells.append("")
        print(f"| {k[0]} | {k[1]} | {k[2]} | " + " | ".join(cells) + " |")
    print("| geometric mean | | | " + " | ".join(
        f"{math.exp(sum(logs[(a, i)]) / len(logs[(a, i)])):.3f}" if logs[(a, i)] else ""
        for a, _ in pairs for i in range(len(runs))) + " |")

if __name__ == "__main__":
    main()
