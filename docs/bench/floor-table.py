#!/usr/bin/env python3
"""The device's defaults against the floor tracer, per case of a `gridtrace bench` JSON: the
default's primary frame (shaded, and trace-only where measured) against the floor tracer at its
best lambda (primary-baseline, -lambda4/8/16), and, where measured, the default with shadows
against the floor tracer with its shadow ray (baseline, -lambda4/8/16), as a Markdown table. Ratios are floor time /
default time: above 1 where the default is faster.

    python3 docs/bench/floor-table.py SUITE.json
"""
import json
import sys

rows = json.load(open(sys.argv[1]))
cases = {}
for r in rows:
    key = (r["scene"], r["view"], "%dx%d" % (r["width"], r["height"]))
    if "frame_ms_median" in r:  # rows of failed runs carry "error" instead
        cases.setdefault(key, {})[r["variant"]] = r


def ms(c, v):
    return c[v]["frame_ms_median"] if v in c else None


def best_floor(c, prefix):
    floors = [(ms(c, prefix + v), prefix + v) for v in ("baseline", "baseline-lambda4", "baseline-lambda8",
                                                        "baseline-lambda16") if prefix + v in c]
    return min(floors) if floors else (None, None)


print("| case | default grid | default primary ms | trace-only ms | best floor ms (variant) | floor / default | floor / trace-only "
      "| default + shadows ms | best floor + shadows ms (variant) | floor / default, shadows |")
print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
for key, c in cases.items():
    f, fv = best_floor(c, "primary-")
    if "primary-default" not in c or f is None:
        continue
    d = ms(c, "primary-default")
    t = ms(c, "primary-trace-only")
    fs, fsv = best_floor(c, "")
    ds = ms(c, "default")
    shadow = ("%.4f | %.4f (%s) | %.2f" % (ds, fs, fsv, fs / ds)) if fs is not None and ds else " | | "
    print("| %s %s %s | %s | %.4f | %s | %.4f (%s) | %.2f | %s | %s |" % (
        key[0], key[1], key[2], c["primary-default"]["grid"], d, "%.4f" % t if t else "", f,
        fv.replace("primary-", ""), f / d, "%.2f" % (f / t) if t else "", shadow))
