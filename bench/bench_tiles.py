#!/usr/bin/python3
"""bench_tiles: issue 22's job. Mt Rainier's DEM (reprojected once to UTM 10N, full resolution) and a seeded
synthetic city of 20,000 footprints at its centre, as 4 x 4 tiles of a 72 km square, by python3 -m
terrabld.run_tiles with 1 worker and with 2, alternating; prints the wall times, their ratio of medians, the
peak memory of the tiles (the largest per tile), and whether the stitched shells are the same bytes. No
assertion.

Usage: bench/bench_tiles.py BUILD_DIR SHARED_DATA_DIR WORK_DIR [RUNS] [TILE_KM...]
BUILD_DIR: a build with bin/tbld-scene and lib/libterrabld.so. TILE_KM: more tile sizes to run once with 2
workers (peak memory against the tile's size; default 36 9).
"""
import hashlib
import json
import math
import os
import random
import shutil
import subprocess
import sys
import time

SIDE = 72000.0  # the square region, metres


def prepare(build, real, work):
    """The DEM in UTM (written once by the library) and the city's footprints (GeoJSON); returns paths and region."""
    env = env_of(build)
    dem, fp = os.path.join(work, "rainier_utm.tif"), os.path.join(work, "city20k.geojson")
    meta = os.path.join(work, "region.json")
    if os.path.exists(meta):
        with open(meta) as f:
            return dem, fp, json.load(f)["region"]
    code = """
import json, sys, terrabld
g = terrabld.read_grid(sys.argv[1])
g.write(sys.argv[2])
nx, ny, x0, y0, dx, dy = g.geometry
print(json.dumps([x0, y0, dx, dy, nx, ny]))
"""
    out = subprocess.run(["/usr/bin/python3", "-c", code, os.path.join(real, "srtm-mt-rainier-90m", "mt_rainier_90m.tif"),
                          dem], env=env, check=True, capture_output=True, text=True).stdout
    x0, y0, dx, dy, nx, ny = json.loads(out.strip().splitlines()[-1])
    cx, cy = x0 + (nx - 1) * dx / 2, y0 + (ny - 1) * dy / 2
    region = [cx - SIDE / 2, cy - SIDE / 2, cx + SIDE / 2, cy + SIDE / 2]
    rnd = random.Random(22)
    feats, k = [], 0
    # blocks of a street grid over 12 x 12 km around the centre (the corner of the four middle tiles), each block
    # a few houses with jitter, turned a little
    while len(feats) < 20000:
        bx, by = rnd.uniform(-6000, 6000), rnd.uniform(-6000, 6000)
        th = rnd.uniform(-0.3, 0.3)
        for h in range(rnd.randint(2, 6)):
            w, d = rnd.uniform(8, 22), rnd.uniform(8, 16)
            ox, oy = h * 26.0 + rnd.uniform(0, 3), rnd.uniform(0, 4)
            pts = [(ox, oy), (ox + w, oy), (ox + w, oy + d), (ox, oy + d), (ox, oy)]
            ring = [[cx + bx + math.cos(th) * px - math.sin(th) * py, cy + by + math.sin(th) * px + math.cos(th) * py]
                    for px, py in pts]
            feats.append({"type": "Feature", "properties": {"id": "b%d" % k, "height": round(rnd.uniform(4, 30), 1)},
                          "geometry": {"type": "Polygon", "coordinates": [ring]}})
            k += 1
            if len(feats) == 20000:
                break
    with open(fp, "w") as f:
        json.dump({"type": "FeatureCollection", "features": feats,
                   "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32610"}}}, f)
    with open(meta, "w") as f:
        json.dump({"region": region}, f)
    return dem, fp, region


def env_of(build):
    env = dict(os.environ)
    env["TERRABLD_LIBRARY"] = os.path.join(build, "lib", "libterrabld.so")
    env["PYTHONPATH"] = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bindings", "python")
    return env


def run(build, dem, fp, region, out, tile, workers):
    shutil.rmtree(out, ignore_errors=True)
    cmd = ["/usr/bin/python3", "-m", "terrabld.run_tiles", "--dem", dem, "--footprints", fp, "--region",
           ",".join(repr(v) for v in region), "--tile-size", str(tile), "--workers", str(workers), "--stitch", "-q",
           "-o", out, "--skip-outside", "--skip-invalid"]
    t0 = time.monotonic()
    p = subprocess.run(cmd, env=env_of(build), capture_output=True, text=True)
    dt = time.monotonic() - t0
    if p.returncode != 0:
        raise SystemExit("failed (%d): %s\n%s" % (p.returncode, " ".join(cmd), p.stderr[-3000:]))
    with open(os.path.join(out, "index.json")) as f:
        index = json.load(f)
    with open(os.path.join(out, "stitched.ply"), "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()[:16]
    return dt, index, digest


def median(xs):
    xs = sorted(xs)
    return xs[len(xs) // 2]


def main():
    build, real, work = sys.argv[1:4]
    runs = int(sys.argv[4]) if len(sys.argv) > 4 else 3
    more = [float(v) for v in sys.argv[5:]] or [36.0, 9.0]
    os.makedirs(work, exist_ok=True)
    dem, fp, region = prepare(build, real, work)
    times, peaks, digests, index = {1: [], 2: []}, {1: 0.0, 2: 0.0}, {1: set(), 2: set()}, None
    for _ in range(runs):
        for w in (1, 2):
            dt, index, dg = run(build, dem, fp, region, os.path.join(work, "out%d" % w), SIDE / 4, w)
            times[w].append(dt)
            peaks[w] = max(peaks[w], max(t["peak_rss_mb"] for t in index["tiles"]))
            digests[w].add(dg)
    st = index["stitched"]
    print("4 x 4 tiles of %.0f km, %d footprints, stitched: %d triangles, %d border loop(s), valid %s" % (
        SIDE / 4000, 20000, st["triangles"], st["check"]["border_loops"], st["check"]["valid"]))
    print("| workers | runs | wall (median) | all runs | largest tile peak MiB |")
    print("|---:|---:|---:|---|---:|")
    for w in (1, 2):
        print("| %d | %d | %.1f s | %s | %.0f |" % (w, runs, median(times[w]), ", ".join("%.1f" % t for t in times[w]),
                                                   peaks[w]))
    print("speed-up (1 worker / 2 workers, medians): %.2f" % (median(times[1]) / median(times[2])))
    print("stitched shell bytes, 1 worker %s, 2 workers %s: %s" % (
        sorted(digests[1]), sorted(digests[2]), "the same" if digests[1] == digests[2] and len(digests[1]) == 1
        else "DIFFERENT"))
    print("| tile km | tiles | largest tile peak MiB | median tile peak MiB | wall (2 workers) |")
    print("|---:|---:|---:|---:|---:|")
    for km in [SIDE / 4000] + more:
        dt, ix, _ = run(build, dem, fp, region, os.path.join(work, "out_size"), km * 1000, 2)
        pk = sorted(t["peak_rss_mb"] for t in ix["tiles"])
        print("| %.0f | %d | %.0f | %.0f | %.1f s |" % (km, len(pk), pk[-1], pk[len(pk) // 2], dt), flush=True)


if __name__ == "__main__":
    main()
