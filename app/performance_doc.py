#!/usr/bin/env python3
"""docs/performance.md from measured runs: what accuracy costs in time, and the peers.

    python3 app/performance_doc.py --lavapipe docs/accuracy/lavapipe-quick/accuracy.json \\
        [--gpu docs/accuracy/h100-full/accuracy.json] \\
        [--bench-lavapipe docs/bench/....json] [--bench-gpu docs/bench/....json] \\
        [--peers ../shared/PEERS.md] > docs/performance.md

Every figure comes from the files named: `gridtrace accuracy` JSON (knobs, points, time and
error), `gridtrace bench` JSON (our Mrays/s on the peers' cameras) and the peers' measured
figures in PEERS.md. The GPU run is optional: without it the document says which GPU figures are
missing. Plots are linked relative to the document's folder (--doc-dir, default docs).
"""
import argparse
import json
import os
import re
import sys


def load(path):
    with open(path) as f:
        return json.load(f)


def num(v):
    if v is None:
        return ""
    if isinstance(v, float) and v != int(v) and abs(v) < 100:
        return "%.3g" % v
    return "{:,.0f}".format(v)


def ms(v):
    return "%.3f" % v if v < 100 else "%.1f" % v


def point_by_key(knob, key):
    return knob["points"][knob["point_index"][key]]


def default_point(knob):
    for p in knob["points"]:
        if p["default"]:
            return p
    return None


def run_line(doc, path):
    return "%s (%s), %s suite, %s, %d timed frames per case, sweep %.0f s (`%s`)" % (
        doc["device"], doc["driver"], doc["suite"], doc["date"], doc["frames"], doc.get("sweep_seconds", 0), path)


def knob_table(knob, cpu=False):
    metrics = knob.get("metrics", [])
    head = "| value | time median ms | time p95 ms | time / default |" + (" CPU ms / frame |" if cpu else "")
    sep = "|---|---:|---:|---:|" + ("---:|" if cpu else "")
    for m in metrics:
        head += " %s |" % m
        sep += "---:|"
    head += " grid MiB |"
    sep += "---:|"
    rows = [head, sep]
    d = default_point(knob)
    for p in knob["points"]:
        v = p["value"]
        label = "**%s** (default)" % v if p["default"] else v
        if p.get("failed_cases"):
            label += " (some cases failed)"
        ratio = p["time_ms_median"] / d["time_ms_median"] if d and d["time_ms_median"] > 0 else None
        row = "| %s | %s | %s | %s |" % (label, ms(p["time_ms_median"]), ms(p["time_ms_p95"]),
                                         "%.2f" % ratio if ratio else "")
        if cpu:
            row += " %s |" % ms(p.get("cpu_ms_median", 0))
        for m in metrics:
            row += " %s |" % num(p["errors"][m])
        row += " %s |" % ("%.3f" % (p["grid_bytes"] / 1048576.0) if "grid_bytes" in p else "")
        rows.append(row)
    return "\n".join(rows)


def case_table(knob):
    """Accuracy knobs: the primary error of every case (rows) at every value (columns)."""
    metric = knob["metric"]["name"]
    pts = knob["points"]
    names = [c["case"] for c in pts[0]["cases"]]
    if len(names) < 2:
        return ""
    head = "| case (%s) |" % metric + "".join(" %s%s |" % (p["key"], " (default)" if p["default"] else "") for p in pts)
    rows = [head, "|---|" + "---:|" * len(pts)]
    for i, n in enumerate(names):
        cells = []
        for p in pts:
            c = p["cases"][i] if i < len(p["cases"]) else {}
            cells.append(num(c["errors"][metric]) if "errors" in c else "failed")
        rows.append("| %s | %s |" % (n, " | ".join(cells)))
    return "\n".join(rows)


def dominating(knob, point):
    """The points of the knob both no slower and no less accurate than `point`, one of them strictly
    (the plots' Pareto rule): empty where `point` is on the front."""
    t, e = point["time_ms_median"], point["error"]["value"]
    return [q for q in knob["points"] if q is not point and q["time_ms_median"] <= t and q["error"]["value"] <= e
            and (q["time_ms_median"] < t or q["error"]["value"] < e)]


# Why a default stays where a point of the sweep dominates it: the design reason, per knob. A
# knob whose default is off the front without a reason here is reported as such.
OFF_FRONT_REASON = {
    "triangle-test": "the points that dominate it run the baseline kernel, the floor tracer (textbook "
                     "uniform walk, Lambert shading, no empty-space skipping, adaptive grid, materials or "
                     "effects): they price the triangle test, they are not a setting of the real kernel, "
                     "which always runs the watertight test (docs/traversal.md)",
    "enlargement-uniform": "no smaller margin lost a hit on these cases, but the margin is what makes "
                           "insertion conservative where float rounding at a cell boundary would drop a "
                           "triangle (docs/traversal.md, \"Insertion is conservative\"); it is a guarantee, "
                           "kept at the price shown",
    "enlargement-adaptive": "no smaller margin lost a hit on these cases, but the 4-ulp margin covers the "
                            "rounding of voxel faces computed in float from lattice coordinates, which "
                            "grows with the coordinates' magnitude (docs/traversal.md); it is a guarantee, "
                            "kept at the price shown",
    "max-depth": "a deeper limit gives the same image on these scenes (both at RMSE 0 against the "
                 "converged reference) for no less work, so a deeper point measured faster is the run's "
                 "timing noise; the default depth is the scene's own (0 where nothing "
                 "reflects or refracts)",
}


def front_note(knob, name):
    """Whether the knob's default is on the Pareto front, and if not, what dominates it and why."""
    d = default_point(knob)
    if not d:
        return ""
    dom = dominating(knob, d)
    if not dom:
        return "on the front"
    q = min(dom, key=lambda p: p["time_ms_median"])
    why = OFF_FRONT_REASON.get(name, "no reason recorded")
    return "off the front (%s: %.2f× the time, %s %s): %s" % (
        q["value"], q["time_ms_median"] / d["time_ms_median"], num(q["error"]["value"]), knob["metric"]["name"], why)


def summary_rows(doc):
    """Per accuracy knob: the default against the fastest other point, and whether the default is
    on the Pareto front."""
    rows = []
    for name in doc["knob_order"]:
        k = doc["knobs"][name]
        if k["kind"] != "accuracy":
            continue
        d = default_point(k)
        others = [p for p in k["points"] if not p["default"]]
        if not d or not others:
            continue
        fastest = min(others, key=lambda p: p["time_ms_median"])
        metric = k["metric"]["name"]
        cpu = ""
        if doc.get("cpu_driver") and d.get("cpu_ms_median"):
            cpu = " (CPU time %.2f×)" % (fastest["cpu_ms_median"] / d["cpu_ms_median"])
        rows.append("| %s | %s: %s ms, %s %s | %s: %.2f× the time%s, %s %s | %s |" % (
            k["title"], d["value"], ms(d["time_ms_median"]), num(d["error"]["value"]), metric,
            fastest["value"], fastest["time_ms_median"] / d["time_ms_median"], cpu, num(fastest["error"]["value"]),
            metric, front_note(k, name)))
    return rows


# ---------------------------------------------------------------------------------------------
# PEERS.md: its tables, by the heading above them.
def parse_peers(path):
    tables = {}
    heading, header = None, None
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("## "):
                heading, header = line[3:].strip(), None
                continue
            if not line.startswith("|"):
                header = None if not line.strip() else header
                continue
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if header is None:
                header = cells
                tables.setdefault(heading, [])
            elif all(re.fullmatch(r":?-+:?", c) for c in cells):
                continue
            else:
                tables[heading].append(dict(zip(header, cells)))
    return tables


def first_number(s):
    m = re.search(r"[\d,]+(\.\d+)?", s or "")
    return float(m.group(0).replace(",", "")) if m else None


def norm_view(v):
    return v.replace("\u2212", "-").strip()


def find_table(tables, prefix):
    for h, rows in tables.items():
        if h and h.startswith(prefix):
            return h, rows
    return None, []


def col(row, start):
    for k, v in row.items():
        if k.startswith(start):
            return v
    return None


# Our primary Mrays/s on a camera, from bench rows: the default configuration and the best grid.
def ours(bench, scene, view, width):
    rows = [r for r in bench if r.get("scene") == scene and norm_view(r.get("view", "")) == norm_view(view)
            and r.get("width") == width and "mrays_pixels" in r]
    by = {r["variant"]: r for r in rows}
    d = by.get("primary-default")
    best = max((by[v] for v in ("primary-default", "primary-uniform", "primary-adaptive") if v in by),
               key=lambda r: r["mrays_pixels"], default=None)
    return d, best


# Our best trace-only Mrays/s on a camera: the trace-only variants (`primary-trace-only`,
# `primary-adaptive-trace-only`) or the primary variants' trace-only timing (bench --trace-only).
def trace_only_mrays(bench, scene, view, width):
    best = None
    for r in bench:
        if r.get("scene") != scene or norm_view(r.get("view", "")) != norm_view(view) or r.get("width") != width:
            continue
        if r.get("variant") in ("primary-trace-only", "primary-adaptive-trace-only") and "mrays_pixels" in r:
            m = r["mrays_pixels"]
        elif r.get("variant") in ("primary-default", "primary-uniform", "primary-adaptive") and r.get("trace_only_timing"):
            m = r["trace_only_timing"]["mrays_pixels"]
        else:
            continue
        if best is None or m > best[0]:
            best = (m, r["grid"])
    return best


def peer_section(out, tables, bench_lp, bench_gpu, lp_path, gpu_path):
    w = out.append
    w("## Peers, on the same cameras\n")
    w("Our figures are primary rays per second over every pixel (misses included) from `gridtrace bench` "
      "JSON (the accuracy sweep has no peer cameras); the peers' are the measured figures of PEERS.md. "
      "\"default\": the bench run's `primary-default` variant, with the grid it built; \"best grid\": the "
      "faster of `primary-default`, `primary-uniform` and `primary-adaptive` in the same run. Ratio = ours "
      "(best grid) / peer.\n")
    # Embree, same two cores as lavapipe.
    h, rows = find_table(tables, "Intel Embree")
    w("### lavapipe against %s\n" % (h or "Embree"))
    if not bench_lp:
        w("**Missing:** no lavapipe bench JSON given (`--bench-lavapipe`).\n")
    else:
        dev = bench_lp[0].get("device", "?")
        w("Ours: %s, `%s`, 512×512.\n" % (dev, lp_path))
        w("\"trace-only\": the same variants timed a second time with camera rays to their nearest hit and no "
          "shading (`bench --trace-only`), the work `rtcIntersect1` does; its ratio uses the faster grid. Empty "
          "where the run did not time it.\n")
        w("| scene | view | ours default Mrays/s | ours best grid | Embree rtcIntersect1 | ratio | ours trace-only | ratio | Embree rtcIntersect16 | ratio |")
        w("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
        for r in rows:
            scene = (col(r, "scene") or "").split()[0]
            view = norm_view(col(r, "view") or "")
            d, best = ours(bench_lp, scene, view, 512)
            e1, e16 = first_number(col(r, "rtcIntersect1")), first_number(col(r, "rtcIntersect16"))
            if not best:
                w("| %s | %s | no bench case | | %s | | | | %s | |" % (col(r, "scene"), view, num(e1), num(e16)))
                continue
            t = trace_only_mrays(bench_lp, scene, view, 512)
            tcells = ("%.1f (%s)" % t, "%.2f" % (t[0] / e1)) if t else ("", "")
            w("| %s | %s | %.1f (%s) | %.1f (%s) | %s | %.2f | %s | %s | %s | %.2f |" % (
                scene, view, d["mrays_pixels"] if d else 0, d["grid"] if d else "", best["mrays_pixels"], best["grid"],
                num(e1), best["mrays_pixels"] / e1, tcells[0], tcells[1], num(e16), best["mrays_pixels"] / e16))
        w("")
    # hagrid and NVIDIA's ray tracing on the H100.
    hh, hrows = find_table(tables, "GPU grid tracer: hagrid")
    nh, nrows = find_table(tables, "NVIDIA's own Vulkan")
    w("### H100 against hagrid and NVIDIA's Vulkan ray tracing\n")
    if not bench_gpu:
        w("**Missing:** no GPU bench JSON given (`--bench-gpu`).\n")
        return
    dev = bench_gpu[0].get("device", "?")
    w("Ours: %s, `%s`.\n" % (dev, gpu_path))
    w("\"trace-only\": the trace-only variants (camera rays to their nearest hit, t and triangle out, no "
      "shading), the work hagrid's kernel and a closest-hit ray-tracing pipeline time; its ratio uses the "
      "faster grid. Empty where the run did not time it.\n")
    w("| scene | camera, size | ours default Mrays/s | ours best grid | peer | peer Mrays/s | ratio | ours trace-only | ratio |")
    w("|---|---|---:|---:|---|---:|---:|---:|---:|")

    def trace_cells(scene, view, width, peer):
        t = trace_only_mrays(bench_gpu, scene, view, width)
        return ("%s (%s)" % (num(t[0]), t[1]), "%.2f" % (t[0] / peer)) if t else ("", "")

    for r in hrows:
        scene = (col(r, "scene") or "").split()[0]
        d, best = ours(bench_gpu, scene, "hagrid", 1920)
        peer = first_number(col(r, "primary"))
        if best and peer:
            w("| %s | hagrid's, 1920×1080 | %s (%s) | %s (%s) | hagrid | %s | %.2f | %s | %s |" % (
                (scene, num(d["mrays_pixels"]) if d else "", d["grid"] if d else "", num(best["mrays_pixels"]),
                 best["grid"], num(peer), best["mrays_pixels"] / peer) + trace_cells(scene, "hagrid", 1920, peer)))
    for r in nrows:
        label = col(r, "scene") or ""
        scene = label.split()[0]
        for size, view, width, key in (("1920×1080", "hagrid", 1920, "primary Mrays/s 1920"),
                                       ("3840×2160", "hagrid", 3840, "3840"),
                                       ("512×512", None, 512, "512")):
            peer_cell = col(r, key)
            peer = first_number(peer_cell)
            if view is None:  # the Embree table's camera, named in the cell: "1,329 (inside)"
                m = re.search(r"\(([^)]*)\)", peer_cell or "")
                view = m.group(1) if m else ""
            d, best = ours(bench_gpu, scene, view, width)
            if best and peer:
                w("| %s | %s, %s | %s (%s) | %s (%s) | NVIDIA VK_KHR_ray_tracing | %s | %.2f | %s | %s |" % (
                    (scene, "hagrid's" if view == "hagrid" else view, size, num(d["mrays_pixels"]) if d else "",
                     d["grid"] if d else "", num(best["mrays_pixels"]), best["grid"], num(peer),
                     best["mrays_pixels"] / peer) + trace_cells(scene, view, width, peer)))
    w("")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lavapipe", required=True, help="accuracy.json of a lavapipe run")
    ap.add_argument("--gpu", help="accuracy.json of a GPU run (optional)")
    ap.add_argument("--bench-lavapipe", help="bench JSON of a lavapipe run (Embree ratios)")
    ap.add_argument("--bench-gpu", help="bench JSON of a GPU run (hagrid / NVIDIA ratios)")
    ap.add_argument("--peers", help="PEERS.md with the peers' measured figures")
    ap.add_argument("--doc-dir", default="docs", help="folder of the written document (plot links are relative to it)")
    a = ap.parse_args()

    lp = load(a.lavapipe)
    gpu = load(a.gpu) if a.gpu else None
    out = []
    w = out.append
    w("# Performance: what accuracy costs in time\n")
    w("<!-- Generated by `python3 app/performance_doc.py %s`; do not edit by hand. -->\n" % " ".join(
        "'%s'" % x if " " in x else x for x in sys.argv[1:]))
    w("Each knob that trades accuracy for time is swept by `gridtrace accuracy` over its values on hard "
      "cases (closed meshes seen from inside, rays along cell planes and lattice diagonals, shadow rays at "
      "scales 1e-4 … 1e5) and ordinary scenes; every point's GPU time is measured with timestamps and its "
      "error against the double-precision brute force (engine/reference). Speed-only knobs give the same "
      "hits at every value: time and grid bytes. Default values are in bold; every table is the run's own "
      "JSON (`accuracy.md` beside it has the same figures).\n")
    w("How a point's figures add up: %s.\n" % lp["time_rule"].rstrip("."))
    w("## Runs\n")
    w("| device | run |")
    w("|---|---|")
    w("| CPU (lavapipe) | %s |" % run_line(lp, a.lavapipe))
    if gpu:
        w("| GPU | %s |" % run_line(gpu, a.gpu))
    else:
        w("| GPU | **missing**: no GPU accuracy run yet. On the H100: `gridtrace accuracy --suite full --out "
          "docs/accuracy/h100-full`, then regenerate with `--gpu docs/accuracy/h100-full/accuracy.json` |")
    w("\nThe lavapipe machine has two cores shared with other work: the same point measured twice can "
      "differ by tens of per cent, so read times as ratios within one run (the p95 column shows the "
      "spread; on a CPU driver the CPU time per frame, summed over the cases like the GPU time, is the "
      "work done, less disturbed by the neighbours' load). Errors are counts and do not vary between "
      "runs.\n")

    for label, doc in (("lavapipe", lp), ("GPU", gpu)):
        if not doc:
            continue
        rows = summary_rows(doc)
        if rows:
            w("### What accuracy costs, %s (%s)\n" % (label, doc["device"]))
            w("| knob | default | the fastest other value | the default and the Pareto front |")
            w("|---|---|---|---|")
            out.extend(rows)
            w("")

    doc_dir = os.path.abspath(a.doc_dir)
    for name in lp["knob_order"]:
        k = lp["knobs"][name]
        w("## %s (`%s`)\n" % (k["title"], name))
        w(k["setup"] + "." + (" Error: %s." % k["metric"].get("description", k["metric"]["name"])
                             if k["kind"] == "accuracy" else ""))
        cases = k["points"][0]["cases"]
        w("Cases: " + "; ".join("%s%s%s" % (c["case"], " %dx%d" % (c["width"], c["height"]) if "width" in c else "",
                                            " (%d rays)" % c["rays"] if "rays" in c else "")
                                for c in cases) + ".\n")
        for label, doc, path in (("lavapipe", lp, a.lavapipe), ("GPU", gpu, a.gpu)):
            w("**%s**%s\n" % (label, " (%s)" % doc["device"] if doc else ""))
            if not doc or name not in doc["knobs"]:
                w("GPU figures missing until a GPU run is added.\n" if not doc else "Not swept in this run.\n")
                continue
            w(knob_table(doc["knobs"][name], cpu=doc.get("cpu_driver", False)) + "\n")
            if doc["knobs"][name]["kind"] == "accuracy":
                ct = case_table(doc["knobs"][name])
                if ct:
                    w("Per case:\n\n" + ct + "\n")
            png = os.path.join(os.path.dirname(os.path.abspath(path)), name + ".png")
            if os.path.exists(png):
                w("![%s, %s](%s)\n" % (k["title"], label, os.path.relpath(png, doc_dir)))
            else:
                w("(no plot: %s was not written)\n" % os.path.relpath(png, doc_dir))

    tables = parse_peers(a.peers) if a.peers and os.path.exists(a.peers) else {}
    if not tables:
        w("## Peers\n\n**Missing:** PEERS.md not given or not found (`--peers`).\n")
    else:
        bench_lp = load(a.bench_lavapipe) if a.bench_lavapipe else None
        bench_gpu = load(a.bench_gpu) if a.bench_gpu else None
        peer_section(out, tables, bench_lp, bench_gpu, a.bench_lavapipe, a.bench_gpu)
    sys.stdout.write("\n".join(out).rstrip() + "\n")


if __name__ == "__main__":
    main()
