#!/usr/bin/env python3
"""The slabs table of bench/README.md ("Slabs"): runs with --block-points against the
fastest run of one triangulation of the same configuration.

  python3 bench/slabs_table.py bench/results/loops.jsonl bench/results/slabs_2026-12-21.jsonl
"""
import json
import sys

ref = {}
for line in open(sys.argv[1]):
    d = json.loads(line)
    if d.get("mode") != "exact" or "factor" not in d or "delaunay_stage_ms" not in d:
        continue
    k = (d["shape"], d["points"], d["factor"])
    if k not in ref or d["delaunay_stage_ms"] < ref[k]["delaunay_stage_ms"]:
        ref[k] = d
print("| shape | points | d / spacing | slabs | at once | largest slab (points) | points in all slabs "
      "| added past margins | Delaunay stage ms, one triangulation | in slabs | ratio "
      "| peak B/point, one triangulation | in slabs | of which by the end of the Delaunay stage "
      "| same complex and basis |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for line in open(sys.argv[2]):
    d = json.loads(line)
    k = (d["shape"], d["points"], d["factor"])
    if "status" in d:
        print(f"| {k[0]} | {k[1]:,} | {k[2]:g} | {d['status']} |  |  |  |  |  |  |  |  |  |  |  |")
        continue
    r = ref[k]
    same = (abs(d["basis_length"] - r["basis_length"]) <= 1e-9 * r["basis_length"]
            and d["edges"] == r["edges"] and d["triangles"] == r["triangles"]
            and d["tetrahedra"] == r["tetrahedra"] and d["rank"] == r["rank"])
    print(f"| {d['shape']} | {d['points']:,} | {d['factor']:g} | {d['blocks']} | {d.get('block_workers', 1)} "
          f"| {d['largest_block']:,} | {d['block_points_total']:,} | {d['block_inserted']:,} "
          f"| {r['delaunay_stage_ms']:,.0f} | {d['delaunay_stage_ms']:,.0f} "
          f"| {d['delaunay_stage_ms'] / r['delaunay_stage_ms']:.1f} x "
          f"| {r['peak_above_input_bytes_per_point']:,.0f} | {d['peak_above_input_bytes_per_point']:,.0f} "
          f"| {d['delaunay_peak_above_input_bytes_per_point']:,.0f} | {'yes' if same else 'NO'} |")
