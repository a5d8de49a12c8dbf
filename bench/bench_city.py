#!/usr/bin/python3
"""bench_city: issue 19's city jobs, this build (A) beside another (B, the commit before), alternating A and B
run by run; prints the medians of the wall times, the peak memory and the ratio of the medians (no assertions).

Usage: bench/bench_city.py A_BIN_DIR B_BIN_DIR SHARED_DATA_DIR BOSTON_DIR [RUNS] [JOB...]
BOSTON_DIR: the inputs bench_ustar.py keeps (bench/bench_ustar.py BIN ../shared/data/real BOSTON_DIR).
Jobs: check (tbld-check of a 513 x 513 grid and of Fuji's 1 m TIN), ustar1k ustar5k ustar10k ustar22k
(tbld-ustar, Boston buildings on the 1M-face terrain), rainier (tbld-ustar, Mt Rainier's adaptive terrain at
2 m + 12 box buildings near its centre), munich (docs/cli.md's tbld-solids command), boston (the boston-dem
reproduction's tbld-scene command: reading, extrusion, U*, simplification, check, write). Default: all.
"""
import os
import struct
import subprocess
import sys
import time

from bench_buildings import read_ply
from bench_ustar import write_ply


def timed(cmd):
    """Wall seconds and peak MiB of one run (the exit status must be 0)."""
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=dict(os.environ))
    _, status, use = os.wait4(p.pid, 0)
    dt = time.monotonic() - t0
    err = p.stderr.read().decode(errors="replace")
    p.stderr.close()
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit("failed (%d): %s\n%s" % (os.waitstatus_to_exitcode(status), " ".join(cmd), err[-2000:]))
    return dt, use.ru_maxrss / 1024.0


def rainier_inputs(b, real, tmp):
    """Mt Rainier's adaptive terrain at 2 m and 12 boxes of 20 x 30 m near its centre, from 5 m below the
    lowest terrain vertex under them to 20 m above the highest."""
    terrain = os.path.join(tmp, "rainier_terrain.ply")
    boxes = os.path.join(tmp, "rainier_boxes.ply")
    if os.path.exists(boxes):
        return terrain, boxes
    subprocess.run(b("tbld-terrain", "-q", "--grid", os.path.join(real, "srtm-mt-rainier-90m", "mt_rainier_90m.tif"),
                     "--max-error", "2", "-o", terrain), check=True)
    v, _ = read_ply(terrain)
    xs, ys = sorted(p[0] for p in v), sorted(p[1] for p in v)
    cx, cy = xs[len(xs) // 2], ys[len(ys) // 2]
    verts, faces = [], []
    quad = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4), (1, 2, 6), (1, 6, 5), (2, 3, 7),
            (2, 7, 6), (3, 0, 4), (3, 4, 7)]
    for k in range(12):
        x0, y0 = cx + 400.0 * (k % 4), cy + 400.0 * (k // 4)
        x1, y1 = x0 + 20.0, y0 + 30.0
        near = [p[2] for p in v if x0 - 200 <= p[0] <= x1 + 200 and y0 - 200 <= p[1] <= y1 + 200]
        z0, z1 = min(near) - 5.0, max(near) + 20.0
        base = len(verts)
        verts += [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0), (x0, y0, z1), (x1, y0, z1), (x1, y1, z1),
                  (x0, y1, z1)]
        faces += [(tuple(base + i for i in t), 1 if f < 2 else 2 if f < 4 else 3, k) for f, t in enumerate(quad)]
    write_ply(boxes, verts, faces)
    return terrain, boxes


def jobs(bindir, real, boston, tmp):
    """Each job's command for the binaries in bindir (the inputs made once, by bindir's tools); a build copied
    elsewhere runs with its own lib/ beside bin/ (its RUNPATH names the folder it was built in)."""
    lib = os.path.join(os.path.dirname(os.path.abspath(bindir)), "lib")
    def b(tool, *args):
        return ["env", "LD_LIBRARY_PATH=" + lib, os.path.join(bindir, tool)] + list(args)
    out = os.path.join(tmp, "out_%s.ply" % os.path.basename(os.path.dirname(bindir.rstrip("/"))))
    grid = os.path.join(tmp, "grid513.ply")
    tin = os.path.join(tmp, "fuji_tin.ply")
    fuji = os.path.join(real, "fuji", "fuji_512x512.asc")
    if not os.path.exists(tin):
        subprocess.run(b("tbld-terrain", "-q", "--grid", fuji, "-o", grid), check=True)
        subprocess.run(b("tbld-terrain", "-q", "--grid", fuji, "--max-error", "1", "-o", tin), check=True)
    terrain = os.path.join(boston, "terrain.ply")
    j = {"check": [b("tbld-check", "-q", grid), b("tbld-check", "-q", tin)]}
    for name, k in (("ustar1k", 1000), ("ustar5k", 5000), ("ustar10k", 10000), ("ustar22k", 1000000000)):
        j[name] = [b("tbld-ustar", "-q", terrain, os.path.join(boston, "b%d.ply" % k), "-o", out)]
    rt, rb = rainier_inputs(b, real, tmp)
    j["rainier"] = [b("tbld-ustar", "-q", rt, rb, "-o", out)]
    j["munich"] = [b("tbld-solids", os.path.join(real, "sionna-munich", "meshes"), "--exclude", "ground.ply",
                     "--parts-sep", "-itu_", "--bottom", "-1", "--skip-invalid", "-q", "-o", out)]
    dem = os.path.join(tmp, "boston_dem.asc")
    if not os.path.exists(dem):
        here = os.path.dirname(os.path.abspath(real.rstrip("/")))
        subprocess.run(["/usr/bin/python3", os.path.join(here, "repro", "boston-dem", "make_dem.py")], cwd=tmp,
                       check=True)
    j["boston"] = [b("tbld-scene", "--dem", dem, "--max-error", "0.5", "--footprints",
                     os.path.join(real, "boston-buildings-osgearth", "tfs_boston.zip"), "--levels-attr", "story_ht_",
                     "--floor-height", "3.5", "--default-height", "3.5", "--skip-invalid", "-q", "-o", out)]
    return j


def median(xs):
    xs = sorted(xs)
    return xs[len(xs) // 2]


def main():
    a_bin, b_bin, real, boston = sys.argv[1:5]
    runs = int(sys.argv[5]) if len(sys.argv) > 5 else 3
    wanted = sys.argv[6:]
    tmp = os.path.join(boston, "city")
    os.makedirs(tmp, exist_ok=True)
    ja, jb = jobs(a_bin, real, boston, tmp), jobs(b_bin, real, boston, tmp)
    print("| job | command | runs | A wall (median) | B wall (median) | A/B | A peak MiB | B peak MiB |")
    print("|---|---|---|---|---|---|---|---|")
    for name in wanted or list(ja):
        for ca, cb in zip(ja[name], jb[name]):
            ta, tb, ma, mb = [], [], 0.0, 0.0
            for _ in range(runs):
                for cmd, ts, side in ((ca, ta, "a"), (cb, tb, "b")):
                    dt, mem = timed(cmd)
                    ts.append(dt)
                    if side == "a":
                        ma = max(ma, mem)
                    else:
                        mb = max(mb, mem)
            shown = " ".join(os.path.basename(x) if os.sep in x else x for x in ca[2:])
            print("| %s | `%s` | %d | %.2f s | %.2f s | %.2f | %.0f | %.0f |" % (
                name, shown, runs, median(ta), median(tb), median(ta) / median(tb), ma, mb), flush=True)


if __name__ == "__main__":
    main()
