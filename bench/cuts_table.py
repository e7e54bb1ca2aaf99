#!/usr/bin/env python3
"""Table of the cut certificates' runs (bench/README.md, "Cut certificates").

Reads JSON lines of pcl_loops_bench with a "variant" field added by the command in
bench/README.md: "cuts" / "no_cuts" / "plain" at 4k points, "cuts_any_size" / "default"
at 50k and 300k. Prints the fastest loop stage of each configuration, the settled
vertices and the certificates' work, and stops with an error if two variants of one
configuration differ in their basis length (relative 1e-9).
"""
import json
import sys
from collections import defaultdict


def main(path):
    runs = defaultdict(list)
    for line in open(path):
        line = line.strip()
        if not line.startswith("{"):
            continue
        d = json.loads(line)
        if "variant" not in d or "loop_stage_ms" not in d:
            continue
        runs[(d["shape"], d["points"], d["factor"], d["variant"])].append(d)
    configs = sorted({k[:3] for k in runs}, key=lambda k: (k[1], k[0], k[2]))
    for cfg in configs:
        lengths = [r["basis_length"] for v in ("cuts", "no_cuts", "plain", "cuts_any_size", "default")
                   for r in runs.get(cfg + (v,), [])]
        if lengths and max(lengths) - min(lengths) > 1e-9 * max(lengths):
            sys.exit("basis lengths differ for %s: %s" % (cfg, lengths))

    def best(cfg, v):
        rs = runs.get(cfg + (v,), [])
        return min(rs, key=lambda r: r["loop_stage_ms"]) if rs else None

    def row(*cells):
        print("| " + " | ".join(str(c) for c in cells) + " |")

    print("| shape | points | d / spacing | rank | Delaunay stage ms | loop stage ms, certificates | without | ratio | settled, certificates | without | certificate queue pops | loops certified by them | gave up | exact vs plain, certificates | without |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for cfg in configs:
        if cfg[1] > 4000:
            continue
        a, b, p = best(cfg, "cuts"), best(cfg, "no_cuts"), best(cfg, "plain")
        if not a or not b:
            continue
        n = len(runs[cfg + ("cuts",)])
        row(cfg[0], "{:,}".format(cfg[1]), "%g" % cfg[2], a["rank"], "%.1f" % a["delaunay_stage_ms"],
            "%.1f" % a["loop_stage_ms"], "%.1f" % b["loop_stage_ms"],
            "%.2f x" % (a["loop_stage_ms"] / b["loop_stage_ms"]), "{:,}".format(a["settled"]),
            "{:,}".format(b["settled"]), "{:,}".format(a["cut_settled"]), a["cut_certified"], a["cut_failures"],
            "%.0f x" % (p["loop_stage_ms"] / a["loop_stage_ms"]) if p else "",
            "%.0f x" % (p["loop_stage_ms"] / b["loop_stage_ms"]) if p else "")
    print()
    print("| shape | points | d / spacing | loop stage ms, certificates at any size | default (none past 16384 vertices) | ratio | settled, certificates | default | certificate queue pops | loops certified by them | gave up |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for cfg in configs:
        if cfg[1] <= 4000:
            continue
        a, b = best(cfg, "cuts_any_size"), best(cfg, "default")
        if not a or not b:
            continue
        row(cfg[0], "{:,}".format(cfg[1]), "%g" % cfg[2], "%.1f" % a["loop_stage_ms"], "%.1f" % b["loop_stage_ms"],
            "%.2f x" % (a["loop_stage_ms"] / b["loop_stage_ms"]), "{:,}".format(a["settled"]),
            "{:,}".format(b["settled"]), "{:,}".format(a["cut_settled"]), a["cut_certified"], a["cut_failures"])


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "bench/results/cuts_2026-12-22_s19.jsonl")
