#!/usr/bin/env python3
"""bench_ustar: U* of terrain + buildings; prints a table (no assertions).

Usage: bench/bench_ustar.py BUILD_BIN_DIR SHARED_DATA_DIR [KEEP_DIR]
Sionna Munich: tbld-solids (1,188 building meshes made solids, overlapping ones joined), then tbld-ustar on a
seeded bumpy terrain of 5 m cells under them.
Cape Town: the bundled demo (tbld-scene --demo, 305 buildings on the 110 x 129 DEM at full resolution).
Boston: the 22k footprints extruded on flat ground (tbld-buildings), then joined by tbld-ustar to a seeded
synthetic terrain of about 1M triangles over their extent (full resolution, bumps of 0.4 m so every base
stays below it and every roof above); 1k, 5k, 10k and all buildings, taken nearest the centre first (the inputs
stay in KEEP_DIR as terrain.ply and b1000.ply, b5000.ply, b10000.ply, b1000000000.ply when it is given).
"""
import math
import os
import random
import re
import struct
import sys
import tempfile

from bench_buildings import read_ply, run


def write_ply(path, v, faces):
    with open(path, "wb") as f:
        f.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty double x\nproperty double y\n"
                 "property double z\nelement face %d\nproperty list uchar uint vertex_indices\nproperty uchar label\n"
                 "property int object\nend_header\n" % (len(v), len(faces))).encode())
        f.write(b"".join(struct.pack("<3d", *p) for p in v))
        f.write(b"".join(struct.pack("<B3IBi", 3, *t, lab, obj) for t, lab, obj in faces))


def subset(v, faces, objects):
    keep = [fc for fc in faces if fc[2] in objects]
    used = sorted({i for t, _, _ in keep for i in t})
    new = {o: n for n, o in enumerate(used)}
    return [v[i] for i in used], [(tuple(new[i] for i in t), lab, obj) for t, lab, obj in keep]


def main():
    bindir, real = sys.argv[1], sys.argv[2]
    tmp = sys.argv[3] if len(sys.argv) > 3 else tempfile.mkdtemp()  # keeps the inputs there (bench_city.py)
    print("| case | footprints | terrain triangles | output triangles | valid | U* s | s per 1k buildings |")
    print("|---|---|---|---|---|---|---|")
    demo = os.path.join(tmp, "demo.ply")
    rc, dt, err = run(os.path.join(bindir, "tbld-scene"), "--demo", "-o", demo)
    m = re.search(r"U\*[^\n]*?([0-9.]+) s", err)
    tri = re.search(r"check +(\d+) triangles", err)
    print("| Cape Town demo (tbld-scene) | 305 | full res 110 x 129 | %s | %s | %s | |" % (
        tri.group(1) if tri else "?", "yes" if rc == 0 else "NO (%d)" % rc, m.group(1) if m else "%.2f (driver)" % dt))
    solids = os.path.join(tmp, "boston.ply")
    rc, dt, err = run(os.path.join(bindir, "tbld-buildings"), "-q", "--footprints",
                      os.path.join(real, "boston-buildings-osgearth", "tfs_boston.zip"), "--levels-attr", "story_ht_",
                      "--floor-height", "3.5", "--default-height", "3.5", "--flat-ground", "0", "--skip-invalid",
                      "-o", solids)
    if rc not in (0, 1):
        print("tbld-buildings failed:", err)
        return
    v, faces = read_ply(solids)
    # blocks = pieces connected through edges (a block's faces carry the ids of its several footprints)
    up = list(range(len(faces)))

    def find(a):
        while up[a] != a:
            up[a] = up[up[a]]
            a = up[a]
        return a
    by_edge, count = {}, {}
    for fi, (t, _, _) in enumerate(faces):
        for k in range(3):
            e = (min(t[k], t[(k + 1) % 3]), max(t[k], t[(k + 1) % 3]))
            count[e] = count.get(e, 0) + 1
            if e in by_edge:
                x, y = find(fi), find(by_edge[e])
                if x != y:
                    up[x] = y
            else:
                by_edge[e] = fi
    block = [find(fi) for fi in range(len(faces))]
    # blocks on a non-manifold edge or vertex (tbld-buildings' open defect at alternating-height corners) are
    # left out
    bad, at_vertex = set(), {}
    for e, n in count.items():
        if n > 2:
            bad.add(block[by_edge[e]])
    for fi, (t, _, _) in enumerate(faces):
        for i in t:
            at_vertex.setdefault(i, set()).add(block[fi])
    for s_ in at_vertex.values():
        if len(s_) > 1:
            bad |= s_
    cent = {}
    for fi, (t, _, _) in enumerate(faces):
        c = cent.setdefault(block[fi], [0.0, 0.0, 0])
        for i in t:
            c[0] += v[i][0]
            c[1] += v[i][1]
            c[2] += 1
    faces = [(t, lab, block[fi]) for fi, (t, lab, _) in enumerate(faces)]  # selected by block below
    xs, ys = [p[0] for p in v], [p[1] for p in v]
    x0, x1, y0, y1 = min(xs) - 5, max(xs) + 5, min(ys) - 5, max(ys) + 5
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    order = sorted((o for o in cent if o not in bad),
                   key=lambda o: (cent[o][0] / cent[o][2] - cx) ** 2 + (cent[o][1] / cent[o][2] - cy) ** 2)
    # the terrain: 708 x 708 samples over the extent, seeded smooth bumps of 0.4 m
    n = 708
    rng = random.Random(7)
    waves = [(rng.uniform(0.002, 0.02), rng.uniform(0.002, 0.02), rng.uniform(0, 6.28)) for _ in range(6)]
    asc = os.path.join(tmp, "terrain.asc")
    dx, dy = (x1 - x0) / (n - 1), (y1 - y0) / (n - 1)
    cell = max(dx, dy)
    with open(asc, "w") as f:
        f.write("ncols %d\nnrows %d\nxllcenter %.6f\nyllcenter %.6f\ncellsize %.9f\n" % (n, n, x0, y0, cell))
        for j in reversed(range(n)):
            y = y0 + j * cell
            f.write(" ".join("%.4f" % (0.4 / 6 * sum(math.sin(a * (x0 + i * cell) + b * y + c) for a, b, c in waves))
                             for i in range(n)) + "\n")
    terrain = os.path.join(tmp, "terrain.ply")
    rc, dt, err = run(os.path.join(bindir, "tbld-terrain"), "-q", "--grid", asc, "--grid-crs", "EPSG:32619",
                      "-o", terrain)
    if rc != 0:
        print("tbld-terrain failed:", err)
        return
    nt = 2 * (n - 1) * (n - 1)
    nobj = {}
    for fi, (t, lab, obj) in enumerate(read_ply(solids)[1]):
        nobj.setdefault(faces[fi][2], set()).add(obj)
    for k in (1000, 5000, 10000, 10 ** 9):  # and all
        sel, nfp = set(), 0   # blocks nearest the centre until k footprints
        for o in order:
            if nfp >= k:
                break
            sel.add(o)
            nfp += len(nobj[o])
        sv, sf = subset(v, faces, sel)
        path = os.path.join(tmp, "b%d.ply" % k)
        write_ply(path, sv, sf)
        out = os.path.join(tmp, "joined%d.ply" % k)
        rc, dt, err = run(os.path.join(bindir, "tbld-ustar"), terrain, path, "-o", out)
        m = re.search(r"U\* ([0-9.]+) s", err)
        tri = re.search(r"-> (\d+) triangles", err)
        us = float(m.group(1)) if m else float("nan")
        print("| Boston, synthetic terrain | %d (%d blocks) | %d | %s | %s | %.2f | %.3f |" % (
            nfp, len(sel), nt, tri.group(1) if tri else "?", "yes" if rc == 0 else "NO (%d)" % rc, us, us / nfp * 1000))
        if rc != 0:
            print("  " + err.strip().splitlines()[-1])
    print("\n%d of %d Boston blocks left out: on a non-manifold edge or vertex of tbld-buildings' output." % (
        len(bad), len(cent)))
    munich(bindir, real, tmp)


def munich_join(bindir, tmp, solids, out):
    """Joins solids by U* to the seeded bumpy terrain the CLI test uses (300 x 245 samples, 5 m) into out;
    returns tbld-ustar's exit status and log."""
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "cli"))
    from test_solids_cli import write_bumps
    asc = os.path.join(tmp, "munich_terrain.asc")
    write_bumps(asc)
    terrain = os.path.join(tmp, "munich_terrain.ply")
    run(os.path.join(bindir, "tbld-terrain"), "-q", "--grid", asc, "-o", terrain)
    rc, _, err = run(os.path.join(bindir, "tbld-ustar"), terrain, solids, "-o", out)
    return rc, err


def munich(bindir, real, tmp):
    """Sionna Munich: tbld-solids (solids + union), then tbld-ustar on a seeded bumpy terrain at 5 m."""
    meshes = os.path.join(real, "sionna-munich", "meshes")
    solids = os.path.join(tmp, "munich_solids.ply")
    rc, dt, err = run(os.path.join(bindir, "tbld-solids"), meshes, "--exclude", "ground.ply", "--parts-sep", "-itu_",
                      "--bottom", "-1", "--skip-invalid", "-o", solids)
    m = re.search(r"(\d+) buildings .*-> (\d+) solids \((\d+) unfit left out, (\d+) in (\d+) overlapping groups, "
                  r"(\d+) of them grown[^,]*, (\d+) left out\).*-> (\d+) pieces, (\d+) triangles.*union ([0-9.]+) s", err)
    print("\n| Sionna Munich | buildings | solids | unfit, left out | in overlap groups | grown 1 mm | not joined | "
          "union triangles | union s | terrain triangles | joined triangles | valid | U* s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    if rc != 0 or not m:
        print("tbld-solids failed:", err.strip().splitlines()[-1])
        return
    rc2, err2 = munich_join(bindir, tmp, solids, os.path.join(tmp, "munich_joined.ply"))
    j = re.search(r"-> (\d+) triangles.*U\* ([0-9.]+) s", err2)
    b, s_, unfit, joined, groups, grown, nj, pieces, tri, us = m.groups()
    print("| bumpy terrain, 5 m | %s | %s | %s | %s (%s groups) | %s | %s | %s | %s | %d | %s | %s | %s |" % (
        b, s_, unfit, joined, groups, grown, nj, tri, us, 2 * 299 * 244, j.group(1) if j else "?",
        "yes" if rc2 == 0 else "NO (%d)" % rc2, j.group(2) if j else "?"))


if __name__ == "__main__":
    main()
