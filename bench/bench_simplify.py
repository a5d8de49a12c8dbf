#!/usr/bin/env python3
"""bench_simplify: tbld-simplify on the paper's three kinds of case; prints a table (no assertions).

Usage: bench/bench_simplify.py BUILD_BIN_DIR SHARED_DATA_DIR [MESHCHECK]
(1) the Cape Town joined shell (tbld-scene --demo --no-simplify: terrain and 305 buildings);
(2) terrain alone: the Cape Town DEM clip and Fuji at full resolution, and Fuji's adaptive TIN (tbld-terrain
    --max-error), each simplified within the terrain's own error bound;
(3) a city centre: the Sionna Munich buildings (tbld-solids) joined by U* to a seeded bumpy terrain of 5 m cells.
Faces before and after, polygons, contours, terrain TINs, the ratio, the Hausdorff distance and the smallest
angle measured by meshcheck (when given), the faces left below the minimum angle and the time, beside the
paper's 13.2 / 29.5 / 44.2 %; then OpenMesh's quadric Decimater at the same face count on the Cape Town
shell (bench/om_decimate.cpp, built here when libopenmesh-dev is installed), its time alternating with ours.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

from bench_buildings import run
from bench_ustar import munich_join

LINE = re.compile(r"(\d+) triangles -> (\d+) polygons \((\d+) terrain TINs\), (\d+) contours -> (\d+) triangles "
                  r"\([0-9.]+ %; (\d+) polygons kept their faces; (\d+) points added, smallest angle ([0-9.]+) degrees, "
                  r"(\d+) faces below [0-9.]+; (?:\d+ slivers below [0-9.]+ degrees?, \d+ more forced by the input; )?"
                  r"TIN error ([0-9.]+) m\).*cluster ([0-9.]+) s, triangulate ([0-9.]+) s")


def measure(mc, src, out):
    if not mc:
        return "", ""
    h = json.loads(subprocess.run([mc, "--hausdorff", src, out, "20000"], capture_output=True, text=True).stdout)
    rep = subprocess.run([mc, out], capture_output=True, text=True).stdout
    m = json.loads(re.sub(r"\b(-?inf|nan)\b", "null", rep))
    return "%.3f" % h["hausdorff"], "%s (valid %s)" % (m.get("min_angle_deg"), "yes" if m.get("valid") else "NO")


def openmesh(bindir, mc, tmp, name, src, args, runs=5):
    """OpenMesh's quadric Decimater at the face count tbld-simplify reaches: both meshes' deviation, and both
    times in-process (ours: cluster + triangulate from tbld-simplify's log; theirs: om_decimate's own), the two
    alternating runs times, the ratio of medians."""
    here = os.path.dirname(os.path.abspath(__file__))
    tool = os.path.join(tmp, "om_decimate")
    if not os.path.exists(tool):
        p = subprocess.run(["g++", "-O2", "-std=c++17", "-o", tool, os.path.join(here, "om_decimate.cpp"),
                            "-lOpenMeshCore", "-lOpenMeshTools"], capture_output=True, text=True)
        if p.returncode != 0:
            print("\n(OpenMesh comparison skipped: libopenmesh-dev not installed)")
            return
    ours = src.replace(".ply", "_ours.ply")
    off = src.replace(".ply", ".off")
    run(os.path.join(bindir, "tbld-convert"), "-q", src, "-o", off)
    om = src.replace(".ply", "_om.off")
    t_ours, t_om, m = [], [], None
    for _ in range(runs):
        rc, _, err = run(os.path.join(bindir, "tbld-simplify"), src, "-o", ours, *args)
        m = LINE.search(err)
        if rc != 0 or not m:
            return
        t_ours.append(float(m.group(11)) + float(m.group(12)))
        p = subprocess.run([tool, off, om, m.group(5)], capture_output=True, text=True)
        t_om.append(float(p.stdout.split()[1]))
    a, b = sorted(t_ours)[runs // 2], sorted(t_om)[runs // 2]
    print("\nOpenMesh Decimater on %s, %d alternating runs: ours %.3f s, OpenMesh %.3f s (medians, in-process), "
          "ratio ours / OpenMesh %.2f" % (name, runs, a, b, a / b))
    if not mc:
        return
    rows = []
    for label, out in (("tbld-simplify " + " ".join(args), ours), ("OpenMesh Decimater (quadric)", om)):
        h = json.loads(subprocess.run([mc, "--hausdorff", src, out, "20000"], capture_output=True, text=True).stdout)
        rep = json.loads(re.sub(r"\b(-?inf|nan)\b", "null", subprocess.run([mc, out], capture_output=True,
                                                                              text=True).stdout))
        rows.append("| %s | %s | %s | %d | %.3f | %s | %s | %s |" % (
            name, label, m.group(1), rep["faces"], h["hausdorff"], "yes" if rep["valid"] else "NO",
            rep["self_intersections"], rep["boundary_loops"]))
    print("\n| case | method | faces in | faces out | Hausdorff m | valid | self-intersections | border loops |")
    print("|---|---|---|---|---|---|---|---|")
    print("\n".join(rows))


def row(bindir, mc, name, src, args, paper=""):
    out = src.replace(".ply", "_s%d.ply" % abs(hash(tuple(args))))
    rc, dt, err = run(os.path.join(bindir, "tbld-simplify"), src, "-o", out, *args)
    m = LINE.search(err)
    if rc != 0 or not m:
        print("| %s | %s | failed: %s |" % (name, " ".join(args), err.strip().splitlines()[-1] if err else rc))
        return
    before, polys, tins, contours, after, kept, added, amin, below, tin_err, tc, tt = m.groups()
    h, angle = measure(mc, src, out)
    print("| %s | %s | %s | %s | %s (%s TIN) | %s | %.1f %% | %s | %s | %s | %s | %s | %.2f + %.2f s | %s |" % (
        name, " ".join(args), before, after, polys, tins, contours, 100.0 * int(after) / int(before), h, tin_err,
        angle, below, kept, float(tc), float(tt), paper))


def main():
    bindir, real = sys.argv[1], sys.argv[2]
    mc = sys.argv[3] if len(sys.argv) > 3 else ""
    tmp = tempfile.mkdtemp()
    print("| case | options | faces in | faces out | polygons | contours | ratio | Hausdorff m | TIN error m | "
          "smallest angle (meshcheck) | faces below min angle | polygons kept | cluster + triangulate | paper |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    # (1) the joined shell
    shell = os.path.join(tmp, "capetown_shell.ply")
    run(os.path.join(bindir, "tbld-scene"), "--demo", "--no-simplify", "-q", "-o", shell)
    row(bindir, mc, "Cape Town shell", shell, ["--tol", "0.5", "--angle", "2"], "44.2 % (6332 -> 2803)")
    row(bindir, mc, "Cape Town shell", shell, ["--tol", "0.5", "--angle", "2", "--min-angle", "20"])
    row(bindir, mc, "Cape Town shell", shell, ["--tol-terrain", "0.5", "--tol-buildings", "0.1", "--angle", "2"])
    row(bindir, mc, "Cape Town shell, planes only", shell, ["--tol", "0.5", "--angle", "2", "--terrain-planes"])
    # (2) terrain alone
    ct = os.path.join(tmp, "capetown_dem.ply")
    run(os.path.join(bindir, "tbld-terrain"), "-q", "--grid",
        os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples", "data", "capetown",
                     "3318CD_clip_utm34s.tif"), "-o", ct)
    for tol in ("0.5", "1"):
        row(bindir, mc, "Cape Town DEM (hmm: 25.8 % at 0.5, 16.6 % at 1)", ct, ["--tol", tol])
    fuji = os.path.join(tmp, "fuji.ply")
    asc = os.path.join(real, "fuji", "fuji_512x512.asc")
    if os.path.exists(asc):
        run(os.path.join(bindir, "tbld-terrain"), "-q", "--grid", asc, "-o", fuji)
        row(bindir, mc, "Fuji full resolution", fuji, ["--tol", "5"], "29.5 % (5606 -> 1658)")
        row(bindir, mc, "Fuji full resolution", fuji, ["--tol", "5", "--min-angle", "20"])
        tin = os.path.join(tmp, "fuji_tin.ply")
        run(os.path.join(bindir, "tbld-terrain"), "-q", "--grid", asc, "--max-error", "5", "-o", tin)
        row(bindir, mc, "Fuji adaptive TIN (5 m)", tin, ["--tol", "5"])
    # (3) a city centre
    meshes = os.path.join(real, "sionna-munich", "meshes")
    if os.path.isdir(meshes):
        solids = os.path.join(tmp, "munich_solids.ply")
        run(os.path.join(bindir, "tbld-solids"), meshes, "--exclude", "ground.ply", "--parts-sep", "-itu_",
            "--bottom", "-1", "--skip-invalid", "-q", "-o", solids)
        joined = os.path.join(tmp, "munich_joined.ply")
        munich_join(bindir, tmp, solids, joined)
        row(bindir, mc, "Sionna Munich on bumpy terrain", joined, ["--tol-terrain", "0.5", "--tol-buildings", "0.1"],
            "13.2 % (2983 -> 394)")
        row(bindir, mc, "Sionna Munich on bumpy terrain", joined,
            ["--tol-terrain", "0.5", "--tol-buildings", "0.1", "--min-angle", "20"])
    openmesh(bindir, mc, tmp, "Cape Town shell", shell, ["--tol", "0.5", "--angle", "2"])


if __name__ == "__main__":
    main()
