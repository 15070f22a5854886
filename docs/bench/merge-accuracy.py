#!/usr/bin/env python3
"""Joins `gridtrace accuracy` runs of single knobs (--knobs K, each with its own --out) into one
accuracy.json, as one run of all of them would have written it (knobs in the order given,
sweep_seconds summed). The device machine's runs sweep the full suite a knob at a time, so that a
run cut short keeps the knobs it finished.

    python3 docs/bench/merge-accuracy.py OUT.json RUN1/accuracy.json RUN2/accuracy.json ...
"""
import json
import sys

if len(sys.argv) < 3:
    sys.exit(__doc__)
out, runs = sys.argv[1], sys.argv[2:]
doc = None
for path in runs:
    with open(path) as f:
        d = json.load(f)
    if doc is None:
        doc = d
        continue
    for key in ("device", "driver", "suite", "format", "frames", "time_rule"):
        if d.get(key) != doc.get(key):
            sys.exit("%s: %s is %r, not %r as in %s" % (path, key, d.get(key), doc.get(key), runs[0]))
    for name in d["knob_order"]:
        if name in doc["knobs"]:
            sys.exit("%s: knob %s is in two runs" % (path, name))
        doc["knobs"][name] = d["knobs"][name]
        doc["knob_order"].append(name)
    doc["sweep_seconds"] = doc.get("sweep_seconds", 0) + d.get("sweep_seconds", 0)
with open(out, "w") as f:
    json.dump(doc, f, indent=1)
    f.write("\n")
print("%s: %d knobs from %d runs" % (out, len(doc["knob_order"]), len(runs)))
