#!/usr/bin/env python3
"""bench_buildings: tbld-buildings on the real footprint sets; prints a table (no assertions).

Usage: bench/bench_buildings.py BUILD_BIN_DIR SHARED_DATA_DIR
Cape Town: the mean ground reference against the file's ground_height (taken by geo3D from the same DEM).
"""
import json
import os
import struct
import subprocess
import sys
import tempfile
import time


def run(binary, *args):
    t0 = time.monotonic()
    p = subprocess.run([binary] + list(args), capture_output=True, text=True)
    return p.returncode, time.monotonic() - t0, p.stderr


def read_ply(path):
    with open(path, "rb") as f:
        head = b""
        while not head.endswith(b"end_header\n"):
            head += f.read(1)
        h = head.decode()
        nv = int(h.split("element vertex ")[1].split()[0])
        nf = int(h.split("element face ")[1].split()[0])
        v = [struct.unpack("<3d", f.read(24)) for _ in range(nv)]
        faces = []
        for _ in range(nf):
            n = f.read(1)[0]
            t = struct.unpack("<%dI" % n, f.read(4 * n))
            lab = f.read(1)[0]
            obj = struct.unpack("<i", f.read(4))[0]
            faces.append((t, lab, obj))
        return v, faces


def main():
    bindir, real = sys.argv[1], sys.argv[2]
    tb, tc = os.path.join(bindir, "tbld-buildings"), os.path.join(bindir, "tbld-check")
    tmp = tempfile.mkdtemp()
    ct = os.path.join(real, "capetown-university-estate")
    cases = [
        ("Cape Town (305, DEM 25 m)", ["--footprints", os.path.join(ct, "fp_proj_z-ue.geojson"), "--footprints-crs",
                                       "EPSG:32734", "--terrain", os.path.join(ct, "3318CD_clip_utm34s.tif")]),
        ("Delft (160 terraced, 9 m)", ["--footprints", os.path.join(real, "delft-3dfier-testarea", "bgt_pand.geojson"),
                                       "--default-height", "9", "--flat-ground", "0"]),
        ("Goteborg (DSM - DEM, p90)", ["--footprints", os.path.join(real, "goteborg-kronenhuset", "buildings.shp"),
                                       "--terrain", os.path.join(real, "goteborg-kronenhuset", "DEM_KRbig.tif"),
                                       "--dsm", os.path.join(real, "goteborg-kronenhuset", "DSM_KRbig.tif"),
                                       "--default-height", "10", "--skip-outside", "--skip-invalid"]),
        ("Boston (22,188, storeys)", ["--footprints", os.path.join(real, "boston-buildings-osgearth", "tfs_boston.zip"),
                                      "--levels-attr", "story_ht_", "--floor-height", "3.5", "--default-height", "3.5",
                                      "--flat-ground", "0", "--skip-invalid"]),
    ]
    print("| data | footprints -> solids | triangles | valid closed | defects | s (driver, incl. check) |")
    print("|---|---|---|---|---|---|")
    for name, args in cases:
        out = os.path.join(tmp, "b.ply")
        rc, dt, err = run(tb, *args, "-q", "-o", out)
        p = subprocess.run([tc, "-q", out], capture_output=True, text=True)
        r = json.loads(p.stdout)
        defects = ", ".join("%s %d" % (d["kind"], d["count"]) for d in r["defects"]) or "none"
        print("| %s | %s | %d | %s | %s | %.2f |" % (name, r["components"], r["triangles"],
                                                   "yes" if r["closed"] else "no", defects, dt))
        if name.startswith("Cape"):
            v, faces = read_ply(out)
            roof = {}
            for t, lab, obj in faces:
                if lab == 3:
                    roof[obj] = max(roof.get(obj, -1e9), max(v[i][2] for i in t))
            with open(os.path.join(ct, "fp_proj_z-ue.geojson")) as f:
                feats = json.load(f)["features"]
            diffs = [roof[i] - feats[i]["properties"]["building_height"] - feats[i]["properties"]["ground_height"]
                     for i in range(len(feats)) if i in roof]
            capetown = (len(diffs), sum(diffs) / len(diffs), sum(abs(d) for d in diffs) / len(diffs),
                        max(abs(d) for d in diffs))
    print()
    print("Cape Town mean ground vs ground_height over %d buildings: mean %+.2f m, mean |diff| %.2f m, "
          "max |diff| %.2f m" % capetown)


if __name__ == "__main__":
    main()
