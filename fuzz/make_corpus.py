#!/usr/bin/env python3
"""Writes the seed corpus of the fuzz targets (fuzz/corpus/<target>/): small valid
inputs that reach deep into the code (a torus with a real loop) and small invalid ones
(truncated, corrupt headers, wrong types). Deterministic; rerun after a format change:
  python3 fuzz/make_corpus.py
Each file starts with the target's selector byte (see the target's header comment)."""
import math
import os
import struct

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def torus(n_major=16, n_minor=8, big=0.05, small=0.015):
    pts = []
    for i in range(n_major):
        u = 2 * math.pi * i / n_major
        for j in range(n_minor):
            v = 2 * math.pi * j / n_minor
            r = big + small * math.cos(v)
            pts.append((r * math.cos(u), r * math.sin(u), small * math.sin(v)))
    return pts


def put(target, name, data):
    d = os.path.join(ROOT, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def pcd_header(n, data="ascii", fields="x y z", size="4 4 4", typ="F F F", count="1 1 1"):
    return ("# .PCD v0.7\nVERSION 0.7\nFIELDS %s\nSIZE %s\nTYPE %s\nCOUNT %s\n"
            "WIDTH %d\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA %s\n"
            % (fields, size, typ, count, n, n, data)).encode()


def load_cloud():
    t = "fuzz_load_cloud"
    pts = torus()
    # selector: bits 0-2 extension (0 .pcd, 1 .ply, 2 .obj, 3 .stl, 4 .off), bits 3-7 d.
    sel = lambda ext, k=3: bytes([ext | (k << 3)])
    ascii_pts = "".join("%.6f %.6f %.6f\n" % p for p in pts).encode()
    bin_pts = b"".join(struct.pack("<3f", *p) for p in pts)
    put(t, "torus_ascii.pcd", sel(0) + pcd_header(len(pts)) + ascii_pts)
    put(t, "torus_binary.pcd", sel(0) + pcd_header(len(pts), "binary") + bin_pts)
    put(t, "torus_binary_truncated.pcd", sel(0) + pcd_header(len(pts), "binary") + bin_pts[:100])
    put(t, "points_too_many.pcd", sel(0) + pcd_header(10**9, "binary") + bin_pts[:24])
    put(t, "no_xyz.pcd", sel(0) + pcd_header(2, fields="a b c") + b"1 2 3\n4 5 6\n")
    put(t, "nan.pcd", sel(0) + pcd_header(3) + b"nan nan nan\n1 2 3\nnan 0 0\n")
    put(t, "rgb_double.pcd", sel(0) + pcd_header(2, fields="x y z rgb", size="8 8 8 4",
                                                   typ="F F F U", count="1 1 1 1")
        + b"0 0 0 4\n1 1 1 5\n")
    put(t, "binary_compressed_bad.pcd", sel(0) + pcd_header(4, "binary_compressed")
        + struct.pack("<II", 1000000, 12) + b"\x00" * 12)
    ply_head = ("ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
                "property float z\nend_header\n")
    put(t, "torus_ascii.ply", sel(1) + (ply_head % ("ascii", len(pts))).encode() + ascii_pts)
    put(t, "torus_binary.ply", sel(1) + (ply_head % ("binary_little_endian", len(pts))).encode()
        + bin_pts)
    put(t, "torus_be_truncated.ply", sel(1) + (ply_head % ("binary_big_endian", len(pts))).encode()
        + bin_pts[:50])
    tet_v = [(0, 0, 0), (0.1, 0, 0), (0, 0.1, 0), (0, 0, 0.1)]
    tet_f = [(0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)]
    mesh_ply = ("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
                "end_header\n").encode()
    mesh_ply += "".join("%g %g %g\n" % v for v in tet_v).encode()
    mesh_ply += "".join("3 %d %d %d\n" % f for f in tet_f).encode()
    put(t, "tetra_mesh.ply", bytes([1 | 8 | (2 << 3)]) + mesh_ply)
    obj = "".join("v %g %g %g\n" % v for v in tet_v) + "".join(
        "f %d %d %d\n" % tuple(i + 1 for i in f) for f in tet_f)
    put(t, "tetra.obj", sel(2) + obj.encode())
    put(t, "bad_index.obj", sel(2) + b"v 0 0 0\nv 1 0 0\nf 1 2 7\n")
    put(t, "relative.obj", sel(2) + b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3/1/1 -2//2 -1\n")
    stl = "solid t\n" + "".join(
        "facet normal 0 0 0\nouter loop\n" + "".join("vertex %g %g %g\n" % tet_v[i] for i in f)
        + "endloop\nendfacet\n" for f in tet_f) + "endsolid t\n"
    put(t, "tetra_ascii.stl", sel(3) + stl.encode())
    bin_stl = b"\x00" * 80 + struct.pack("<I", len(tet_f)) + b"".join(
        struct.pack("<12fH", 0, 0, 0, *tet_v[f[0]], *tet_v[f[1]], *tet_v[f[2]], 0) for f in tet_f)
    put(t, "tetra_binary.stl", sel(3) + bin_stl)
    put(t, "stl_count_lies.stl", sel(3) + bin_stl[:84 - 4] + struct.pack("<I", 10**8) + bin_stl[84:120])
    off = "OFF\n4 4 6\n" + "".join("%g %g %g\n" % v for v in tet_v) + "".join(
        "3 %d %d %d\n" % f for f in tet_f)
    put(t, "tetra.off", sel(4) + off.encode())
    put(t, "off_huge_counts.off", sel(4) + b"OFF\n999999999 999999999 0\n0 0 0\n")
    put(t, "garbage.pcd", sel(0) + bytes(range(256)))


def refine_loops():
    t = "fuzz_refine_loops"
    pts = torus()
    # flags: bit0 exact, bit1 raw points, bit2 keep tets, bit3 raw d, bit4 raw min diam,
    # bit5 slabs.
    raw = b"".join(struct.pack("<3f", *p) for p in pts)
    put(t, "torus_raw_exact", bytes([1 | 2 | 8 | 16]) + struct.pack("<f", 0.03)
        + struct.pack("<f", 0.0) + bytes([7]) + raw)
    put(t, "torus_raw_approx", bytes([2 | 8 | 16]) + struct.pack("<f", 0.03)
        + struct.pack("<f", 0.01) + bytes([3]) + raw)
    # grid torus: coordinates in 1/64 units (int8)
    grid = b""
    for (x, y, z) in torus(20, 8, 1.2, 0.4):
        grid += struct.pack("<3b", round(x * 64 / 2), round(y * 64 / 2), round(z * 64 / 2))
    put(t, "torus_grid_exact", bytes([1 | 4]) + bytes([40, 0, 5]) + grid)
    ring = b"".join(struct.pack("<3b", round(30 * math.cos(a)), round(30 * math.sin(a)), 0)
                    for a in [2 * math.pi * i / 24 for i in range(24)])
    put(t, "planar_ring_grid", bytes([1]) + bytes([40, 10, 1]) + ring)
    put(t, "collinear_grid", bytes([1]) + bytes([80, 0, 1]) + b"".join(
        struct.pack("<3b", i, 0, 0) for i in range(-20, 20)))
    put(t, "duplicates_grid", bytes([1 | 4]) + bytes([80, 0, 1]) + struct.pack("<3b", 1, 2, 3) * 40)
    put(t, "nan_inf_raw", bytes([1 | 2 | 8]) + struct.pack("<f", float("inf")) + bytes([0, 1])
        + struct.pack("<6f", float("nan"), 0, 0, float("inf"), 1, 1) + raw[:120])
    put(t, "huge_raw", bytes([1 | 2 | 8]) + struct.pack("<f", 3e38) + bytes([0, 1]) + b"".join(
        struct.pack("<3f", 1e30 * x, 1e30 * y, 1e30 * z) for (x, y, z) in pts[:40]))
    put(t, "tiny_raw", bytes([1 | 2 | 8]) + struct.pack("<f", 1e-29) + bytes([0, 1]) + b"".join(
        struct.pack("<3f", 1e-30 * x, 1e-30 * y, 1e-30 * z) for (x, y, z) in pts[:40]))
    put(t, "negative_d", bytes([1 | 8]) + struct.pack("<f", -1.0) + bytes([0, 1]) + grid[:30])
    # bit5: slabs of 8 + byte % 33 points (the byte after the roots), checked against one
    # triangulation.
    put(t, "torus_grid_slabs", bytes([1 | 4 | 32]) + bytes([40, 0, 5, 24]) + grid)
    put(t, "torus_raw_slabs", bytes([1 | 2 | 8 | 16 | 32]) + struct.pack("<f", 0.03)
        + struct.pack("<f", 0.0) + bytes([7, 40]) + raw)


def hand_file():
    t = "fuzz_hand_file"
    src = os.path.join(os.path.dirname(ROOT), "..", "data", "hands")
    for name, sel in (("example_hand.json", 0), ("example_hand.yaml", 1)):
        with open(os.path.join(src, name), "rb") as f:
            put(t, name, bytes([sel]) + f.read())
    put(t, "minimal.json", b"\x00" + b'{"name": "a", "height": 0.02, "radius": 0.03}')
    put(t, "phi_small.json", b"\x00" + b'{"name": "a", "height": 0.02, "radius": 0.03, "phi": 0.01}')
    put(t, "nested.json", b"\x00" + b'{"name": {"x": [1, 2]}, "height": "0.02"}')
    put(t, "truncated.json", b"\x00" + b'{"name": "a", "height": 0.0')
    put(t, "unknown_key.yaml", b"\x01" + b"name: a\nheight: 0.02\nradius: 0.03\ncolour: red\n")
    put(t, "quoted.yml", b"\x02" + b"name: 'it''s'\nheight: 2e-2 # cm\nradius: \"0.03\"\nsymmetric: no\nphi: ~\n")
    put(t, "nan.yaml", b"\x01" + b"name: a\nheight: nan\nradius: inf\n")
    put(t, "by_content.hand", b"\x03" + b'  {"name": "c", "height": 1e-3, "radius": 1e-3, "symmetric": true}')
    put(t, "list.yaml", b"\x01" + b"name: [a, b]\n- x\n---\n&anchor *ref\n")


if __name__ == "__main__":
    load_cloud()
    refine_loops()
    hand_file()
