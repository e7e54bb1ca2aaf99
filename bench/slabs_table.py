import json, sys
# The slabs table of bench/README.md: python3 bench/slabs_table.py bench/results/loops.jsonl bench/results/slabs_2026-12-21.jsonl
ref={}
for l in open(sys.argv[1]):
    d=json.loads(l)
    if d.get('mode')!='exact' or 'factor' not in d: continue
    k=(d['shape'],d['points'],d['factor'])
    if k not in ref or d['delaunay_stage_ms']<ref[k]['delaunay_stage_ms']: ref[k]=d
print("| shape | points | d / spacing | slabs | largest slab (points) | points in all slabs | added past margins | Delaunay stage ms, one triangulation | in slabs | ratio | peak B/point, one triangulation | in slabs | same basis |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for l in open(sys.argv[2]):
    d=json.loads(l); k=(d['shape'],d['points'],d['factor']); r=ref[k]
    same = abs(d['basis_length']-r['basis_length'])<=1e-9*r['basis_length'] and d['edges']==r['edges'] and d['triangles']==r['triangles'] and d['tetrahedra']==r['tetrahedra']
    print(f"| {d['shape']} | {d['points']:,} | {d['factor']:g} | {d['blocks']} | {d['largest_block']:,} | {d['block_points_total']:,} | {d['block_inserted']:,} | {r['delaunay_stage_ms']:,.0f} | {d['delaunay_stage_ms']:,.0f} | {d['delaunay_stage_ms']/r['delaunay_stage_ms']:.1f} x | {r['peak_above_input_bytes_per_point']:,.0f} | {d['peak_above_input_bytes_per_point']:,.0f} | {'yes' if same else 'NO'} |")
