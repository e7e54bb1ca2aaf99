#!/usr/bin/env python3
"""Turns bench/results/loops.jsonl into the Markdown tables of bench/README.md."""
import json
import sys

rows = [json.loads(l) for l in open(sys.argv[1] if len(sys.argv) > 1 else "bench/results/loops.jsonl") if l.strip()]
# Optional second file: an earlier run, for the "earlier / now" column.
before = {}
if len(sys.argv) > 2:
    for l in open(sys.argv[2]):
        if l.strip():
            r = json.loads(l)
            if "status" not in r and r.get("mode") == "exact":
                k = (r["shape"], r["points"], r.get("factor", 0))
                # the fastest of an earlier run's repeats, as its own table showed
                if k not in before or (r["delaunay_stage_ms"] + r["loop_stage_ms"] <
                                       before[k]["delaunay_stage_ms"] + before[k]["loop_stage_ms"]):
                    before[k] = r
# A configuration measured several times (run_bench.sh with REPEAT > 1): the fastest run
# wins (by Delaunay + loop stage, the whole pipeline, or the triangulation), so that a
# run slowed by the machine's other load does not stand for the code; the repeats must
# agree on the basis.
def cost(r):
    if r["mode"] == "pipeline":
        return r["pipeline_ms"]
    if r["mode"] == "cgal_only":
        return r["triangulation_ms"]
    return r["delaunay_stage_ms"] + r["loop_stage_ms"]

cfg = {}
for r in rows:
    if "status" in r:
        continue
    key = (r["shape"], r["points"], r.get("factor", 0), r["mode"])
    old = cfg.get(key)
    if old is not None and "basis_length" in r and abs(old["basis_length"] - r["basis_length"]) > 1e-9 * max(1.0, r["basis_length"]):
        raise SystemExit(f"repeated runs of {key} disagree on the basis length")
    if old is None or cost(r) < cost(old):
        cfg[key] = r
timeouts = [r for r in rows if "status" in r]

def f(x, nd=0):
    return f"{x:,.{nd}f}"

print("| shape | points | d / spacing | components | rank H1 | CGAL triangulation ms | K_d extraction ms | loop stage ms (exact, 2 threads) | loop stage CPU ms | loops / Delaunay stage | loops / CGAL triangulation | loops / Delaunay, earlier run | exact vs plain | approximate ms | approximate length excess | peak B/point above input (exact) | peak B/point by the end of the Delaunay stage | peak, earlier run |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for (shape, n, fac, mode), r in sorted(cfg.items()):
    if mode != "exact":
        continue
    plain = cfg.get((shape, n, fac, "plain"))
    approx = cfg.get((shape, n, fac, "approximate"))
    ratio = r["loop_stage_ms"] / max(r["delaunay_stage_ms"], 1e-9)
    ratio_t = r["loop_stage_ms"] / max(r["triangulation_ms"], 1e-9)
    vs_plain = f"{plain['loop_stage_ms'] / max(r['loop_stage_ms'], 1e-9):.0f} x faster" if plain else ""
    if approx:
        excess = 100.0 * (approx["basis_length"] - r["basis_length"]) / max(r["basis_length"], 1e-12)
        ap = f(approx["loop_stage_ms"], 1)
        ex = f"{excess:+.1f} %"
    else:
        ap = ex = ""
    b = before.get((shape, n, fac))
    if b is not None and abs(b["basis_length"] - r["basis_length"]) > 1e-9 * max(1.0, r["basis_length"]):
        raise SystemExit(f"basis length changed for {shape} {n} {fac}: {b['basis_length']} -> {r['basis_length']}")
    # The earlier run was on another machine: compare the ratios to the Delaunay stage.
    speedup = f"{b['loop_stage_ms'] / max(b['delaunay_stage_ms'], 1e-9):.2f}" if b else ""
    print(f"| {shape} | {n:,} | {fac:g} | {r['components']:,} | {r['rank']:,} | {f(r['triangulation_ms'], 1)} | "
          f"{f(r['extraction_ms'], 1)} | {f(r['loop_stage_ms'], 1)} | {f(r.get('loop_stage_cpu_ms', 0), 1)} | {ratio:.2f} | {ratio_t:.2f} | {speedup} | {vs_plain} | {ap} | {ex} | "
          f"{f(r['peak_above_input_bytes_per_point'])} | "
          f"{f(r['delaunay_peak_above_input_bytes_per_point']) if 'delaunay_peak_above_input_bytes_per_point' in r else ''} | "
          f"{f(b['peak_above_input_bytes_per_point']) if b else ''} |")
print()
print("CGAL's triangulation alone (the same insertion, nothing else):")
print()
print("| shape | points | finite cells | cells / point | triangulation ms | peak B/point above input |")
print("|---|---|---|---|---|---|")
for (shape, n, fac, mode), r in sorted(cfg.items()):
    if mode == "cgal_only":
        print(f"| {shape} | {n:,} | {r['cells']:,} | {r['cells'] / n:.1f} | {f(r['triangulation_ms'], 1)} | {f(r['peak_above_input_bytes_per_point'])} |")
pipe = [r for k, r in sorted(cfg.items()) if k[3] == "pipeline"]
if pipe:
    print()
    print("| mug, d = 8 x spacing, Franka Panda, min loop diameter 0.03 m | CGAL triangulation ms | Delaunay stage ms | loops ms | volumes ms | frames ms | pipeline / Delaunay stage | pipeline / CGAL triangulation |")
    print("|---|---|---|---|---|---|---|---|")
    for r in pipe:
        print(f"| {r['points']:,} points ({r['volumes']} loop points, {r['grasps']} grasps) | {f(r['triangulation_ms'], 1)} | {f(r['delaunay_stage_ms'], 1)} | "
              f"{f(r['loop_stage_ms'], 1)} | {f(r['volumes_ms'], 1)} | {f(r['frames_ms'], 1)} | {r['pipeline_over_delaunay']:.2f} | "
              f"{r['pipeline_ms'] / max(r['triangulation_ms'], 1e-9):.2f} |")
if timeouts:
    print()
    print("Runs that did not finish within the time limit:")
    print()
    for t in timeouts:
        print(f"- `pcl_loops_bench {t['args']}`: {t['status']}")
