"""Seeded random scenes through tbld-scene: each run is a valid shell with the expected borders or a clean
input error, and the same bytes for every thread count.

Usage: random_scenes.py FIRST COUNT [--bin DIR] [--tmp DIR] [--jobs N] [--keep]
Each seed makes a DEM (hills, cliffs, terraces, flats, voids; 0.5-25 m cells; corner or centre registration;
UTM coordinates) and footprints (rectangles, rotated, L shapes, courtyards with or without a building inside,
touching, corner-touching, overlapping, contained, duplicated, slivers of 1 mm-10 cm, towers, on cliffs,
across the DEM border, on the sample lattice), and options (ground modes, skip flags, full or adaptive
terrain, simplified or not). A failure prints the seed and the command that replays it; the exit status is
the number of failures (capped at 100).
"""
import argparse
import concurrent.futures
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile

NODATA = -9999.0
TIMEOUT = 120  # seconds per run: a hang is a failure


class Scene:
    pass


def terrain(rng):
    """A grid: kind, size, cell, origin, registration, heights (rows north to south) and void boxes."""
    s = Scene()
    s.nx, s.ny = rng.randint(8, 48), rng.randint(8, 48)
    s.cell = rng.choice([0.5, 1.0, 2.0, 5.0, 10.0, 25.0, round(rng.uniform(0.5, 25), 3)])
    s.corner = rng.random() < 0.5
    s.x0 = 300000 + rng.randint(0, 50000) + rng.choice([0.0, 0.5, rng.random()])
    s.y0 = 6200000 + rng.randint(0, 50000) + rng.choice([0.0, 0.25, rng.random()])
    s.kind = rng.choice(["hills", "cliff", "terraces", "flat", "flat0", "mixed"])
    base = 0.0 if s.kind == "flat0" else rng.uniform(-50, 2000)
    amp = rng.uniform(0.2, 30)
    fx, fy = rng.uniform(0.05, 0.6), rng.uniform(0.05, 0.6)
    step = rng.uniform(1, 10)
    ang = rng.uniform(0, math.pi)
    drop = rng.uniform(3, 40)
    cpos = rng.uniform(0.3, 0.7)
    z = []
    for j in range(s.ny):  # row j from the south
        row = []
        for i in range(s.nx):
            u, v = i / max(1, s.nx - 1), j / max(1, s.ny - 1)
            hill = amp * math.sin(fx * i + 1.3) * math.cos(fy * j + 0.4) + 0.3 * amp * u
            if s.kind in ("flat", "flat0"):
                h = base
            elif s.kind == "hills":
                h = base + hill
            elif s.kind == "cliff":
                side = (u - cpos) * math.cos(ang) + (v - cpos) * math.sin(ang) > 0
                h = base + 0.2 * hill + (drop if side else 0)
            elif s.kind == "terraces":
                h = base + step * math.floor((hill + amp) / step)
            else:
                side = (u - cpos) * math.cos(ang) + (v - cpos) * math.sin(ang) > 0
                h = base + (hill if u < 0.5 else 0.0) + (drop if side and v > 0.5 else 0)
            row.append(round(h, 3))
        z.append(row)
    s.voids = []
    if rng.random() < 0.3 and s.nx >= 16 and s.ny >= 16:
        for _ in range(rng.randint(1, 2)):
            w, h = rng.randint(1, 3), rng.randint(1, 3)
            i0, j0 = rng.randint(3, s.nx - 4 - w), rng.randint(3, s.ny - 4 - h)
            box = (i0, j0, i0 + w - 1, j0 + h - 1)
            if any(not (box[0] > b[2] + 3 or b[0] > box[2] + 3 or box[1] > b[3] + 3 or b[1] > box[3] + 3)
                   for b in s.voids):
                continue
            s.voids.append(box)
            for j in range(box[1], box[3] + 1):
                for i in range(box[0], box[2] + 1):
                    z[j][i] = NODATA
    s.z = z
    return s


def sample_xy(s, i, j):
    off = 0.5 * s.cell if s.corner else 0.0
    return s.x0 + off + i * s.cell, s.y0 + off + j * s.cell


def extent(s):
    """The area the samples cover (the terrain's extent)."""
    a, b = sample_xy(s, 0, 0), sample_xy(s, s.nx - 1, s.ny - 1)
    return a[0], a[1], b[0], b[1]


def write_asc(s, path):
    with open(path, "w") as f:
        reg = "corner" if s.corner else "center"
        f.write("ncols %d\nnrows %d\nxll%s %.17g\nyll%s %.17g\ncellsize %.17g\nNODATA_value %g\n" %
                (s.nx, s.ny, reg, s.x0, reg, s.y0, s.cell, NODATA))
        for row in reversed(s.z):
            f.write(" ".join("%.3f" % v for v in row) + "\n")
    with open(path[:-4] + ".prj", "w") as f:
        f.write("EPSG:32734\n")


def rect(x, y, w, h, a=0.0):
    c, sn = math.cos(a), math.sin(a)
    pts = [(0, 0), (w, 0), (w, h), (0, h)]
    return [(x + c * px - sn * py, y + sn * px + c * py) for px, py in pts]


def footprints(rng, s):
    """Footprint rings (outer first, then holes), heights and kinds, near each other so they interact."""
    x0, y0, x1, y1 = extent(s)
    W, H = x1 - x0, y1 - y0
    size = max(2.0, min(W, H) / 5)
    out = []

    def add(rings, kind, height=None):
        out.append({"rings": rings, "kind": kind, "h": height if height else round(rng.uniform(2, 40), 2)})

    def lattice(v, o):
        return o + round((v - o) / s.cell) * s.cell

    for _ in range(rng.randint(1, 10)):
        cx, cy = x0 + rng.uniform(0.1, 0.9) * W, y0 + rng.uniform(0.1, 0.9) * H
        w, h = rng.uniform(0.3, 1.0) * size, rng.uniform(0.3, 1.0) * size
        k = rng.choice(["rect", "rotated", "L", "court", "court_inside", "touch", "corner", "overlap", "contained",
                        "duplicate", "sliver", "tower", "cliff", "border", "lattice"])
        if k == "rect":
            add([rect(cx, cy, w, h)], k)
        elif k == "rotated":
            add([rect(cx, cy, w, h, rng.uniform(0, math.pi))], k)
        elif k == "L":
            a, b = w * rng.uniform(0.3, 0.7), h * rng.uniform(0.3, 0.7)
            add([[(cx, cy), (cx + w, cy), (cx + w, cy + b), (cx + a, cy + b), (cx + a, cy + h), (cx, cy + h)]], k)
        elif k in ("court", "court_inside"):
            m = min(w, h) * 0.25
            hole = list(reversed(rect(cx + m, cy + m, w - 2 * m, h - 2 * m)))
            add([rect(cx, cy, w, h), hole], k)
            if k == "court_inside":
                g = m * rng.choice([0.0, 0.3])  # touching the courtyard's wall, or standing free in it
                add([rect(cx + m + g, cy + m + g, (w - 2 * m - 2 * g) * 0.6, (h - 2 * m - 2 * g) * 0.6)], k)
        elif k == "touch":
            add([rect(cx, cy, w, h)], k)
            t = rng.uniform(0.1, 0.9) * h
            add([rect(cx + w, cy + t - 0.5 * h, w * 0.7, h)], k)  # along the east wall, between its corners
        elif k == "corner":
            add([rect(cx, cy, w, h)], k)
            add([rect(cx + w, cy + h, w * 0.6, h * 0.6)], k)
            if rng.random() < 0.5:  # a third over the shared corner
                add([rect(cx + 0.8 * w, cy + 0.8 * h, 0.5 * w, 0.5 * h)], k)
        elif k == "overlap":
            add([rect(cx, cy, w, h)], k)
            add([rect(cx + 0.5 * w, cy + 0.3 * h, w, h, rng.choice([0.0, rng.uniform(0, 1)]))], k)
        elif k == "contained":
            add([rect(cx, cy, w, h)], k)
            add([rect(cx + 0.2 * w, cy + 0.2 * h, 0.5 * w, 0.5 * h)], k)
        elif k == "duplicate":
            r = rect(cx, cy, w, h, rng.uniform(0, 1))
            add([r], k)
            add([list(r)], k)
        elif k == "sliver":
            t = 10 ** rng.uniform(-3, -1)  # 1 mm to 10 cm
            add([rect(cx, cy, w, t, rng.choice([0.0, rng.uniform(0, 1)]))], k)
        elif k == "tower":
            add([rect(cx, cy, w * 0.3, h * 0.3)], k, round(rng.uniform(100, 300), 1))
        elif k == "cliff":
            add([rect(x0 + W * 0.5 - 0.5 * w, cy, w, h, rng.uniform(0, math.pi))], k)
        elif k == "border":
            side = rng.randint(0, 3)
            bx = [x0 - 0.5 * w, x1 - 0.5 * w, cx, cx][side]
            by = [cy, cy, y0 - 0.5 * h, y1 - 0.5 * h][side]
            add([rect(bx, by, w, h)], k)
        else:
            ax, ay = sample_xy(s, 0, 0)
            px, py = lattice(cx, ax), lattice(cy, ay)
            n = max(1, round(w / s.cell))
            add([rect(px, py, n * s.cell, max(1, round(h / s.cell)) * s.cell)], k)
    return out


def void_near(s, rings):
    """Whether a footprint comes within two cells of a void (its ground would be undefined)."""
    xs = [p[0] for r in rings for p in r]
    ys = [p[1] for r in rings for p in r]
    for b in s.voids:
        a, c = sample_xy(s, b[0] - 2, b[1] - 2), sample_xy(s, b[2] + 2, b[3] + 2)
        if not (max(xs) < a[0] or min(xs) > c[0] or max(ys) < a[1] or min(ys) > c[1]):
            return True
    return False


def write_geojson(fps, path):
    feats = []
    for n, f in enumerate(fps):
        rings = [[list(p) for p in r] + [list(r[0])] for r in f["rings"]]
        feats.append({"type": "Feature", "properties": {"id": "b%d-%s" % (n, f["kind"]), "height": f["h"]},
                      "geometry": {"type": "Polygon", "coordinates": rings}})
    with open(path, "w") as fh:
        json.dump({"type": "FeatureCollection", "crs": {"type": "name", "properties": {
            "name": "urn:ogc:def:crs:EPSG::32734"}}, "features": feats}, fh)


def options(rng):
    o = []
    o += ["--ground", rng.choice(["min", "mean", "max", "median", "p10", "p90"])]
    if rng.random() < 0.6:
        o.append("--skip-outside")
    if rng.random() < 0.6:
        o.append("--skip-invalid")
    if rng.random() < 0.5:
        o += ["--max-error", rng.choice(["0.05", "0.2", "1", "3"])]
    if rng.random() < 0.35:
        o.append("--no-simplify")
    elif rng.random() < 0.2:
        o += ["--min-angle", "20"]
    return o


def make(seed, root):
    """Writes seed's inputs into root/seed; returns (directory, argument list, scene)."""
    rng = random.Random(seed)
    s = terrain(rng)
    fps = [f for f in footprints(rng, s) if not void_near(s, f["rings"])]
    d = os.path.join(root, "seed%d" % seed)
    os.makedirs(d, exist_ok=True)
    write_asc(s, os.path.join(d, "dem.asc"))
    write_geojson(fps, os.path.join(d, "fp.geojson"))
    args = ["--dem", os.path.join(d, "dem.asc"), "--footprints", os.path.join(d, "fp.geojson")] + options(rng)
    return d, args, s


def clean_error(msg):
    """An input error said cleanly: one line naming the input, no internal names, no 'please report'."""
    return msg and "tbld__" not in msg and "internal" not in msg and "(a bug)" not in msg


def simplify_counts(err):
    """The simplify summary's triangles out, slivers the input does not force and those it forces (None: not
    simplified)."""
    m = re.search(r"simplify +\d+ -> (\d+) triangles .*; (\d+) slivers below 1 degree, (\d+) more forced", err)
    return tuple(int(x) for x in m.groups()) if m else None


def slivers(err):
    """The simplify summary's count of slivers the input does not force (None: not simplified)."""
    c = simplify_counts(err)
    return c[1] if c else None


def check(binary, path):
    p = subprocess.run([os.path.join(binary, "tbld-check"), "-q", path], capture_output=True, text=True,
                       timeout=TIMEOUT)
    return p.returncode, json.loads(p.stdout) if p.stdout else None


def run_seed(seed, binary, root, keep):
    d, args, s = make(seed, root)
    out = os.path.join(d, "out.ply")
    cmd = [os.path.join(binary, "tbld-scene")] + args + ["-o", out]
    replay = "seed %d: %s" % (seed, " ".join(cmd))
    env = dict(os.environ)
    env.pop("TBLD_THREADS", None)
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT, env=env)
    except subprocess.TimeoutExpired:
        return seed, "fail", replay + " -- hung past %d s" % TIMEOUT
    err = p.stderr.strip()  # the stages' summaries, then any error
    if p.returncode == 2 and clean_error(err) and not os.path.exists(out):
        outcome, why = "input error", None
        if os.environ.get("TBLD_SCENES_VERBOSE"):
            print("input error, seed %d: %s" % (seed, err.splitlines()[-1]), flush=True)
    elif p.returncode != 0:
        outcome, why = "fail", "exit %d: %s" % (p.returncode, err[-400:])
    else:
        rc, rep = check(binary, out)
        x0, y0, x1, y1 = extent(s)
        want = 1 + len(s.voids)
        eps = 1e-6 * max(1.0, abs(x0), abs(y0))
        if rc != 0 or not rep or not rep["valid"]:
            outcome, why = "fail", "invalid: %s" % (rep["defects"] if rep else "unreadable")
        elif rep["boundary_loops"] != want:
            outcome, why = "fail", "%d border loops, want %d" % (rep["boundary_loops"], want)
        elif (rep["bbox"][0] < x0 - eps or rep["bbox"][1] < y0 - eps or rep["bbox"][3] > x1 + eps or
              rep["bbox"][4] > y1 + eps):
            outcome, why = "fail", "a vertex outside the terrain: bbox %s" % rep["bbox"]
        else:
            outcome, why = "valid", None
        if outcome == "valid" and seed % 4 == 0:  # the same bytes on one thread
            out1 = os.path.join(d, "out1.ply")
            env["TBLD_THREADS"] = "1"
            p1 = subprocess.run(cmd[:-1] + [out1], capture_output=True, text=True, timeout=TIMEOUT, env=env)
            with open(out, "rb") as a, open(out1, "rb") if os.path.exists(out1) else open(os.devnull, "rb") as b:
                if p1.returncode != 0 or a.read() != b.read():
                    outcome, why = "fail", "one thread gives other bytes (exit %d)" % p1.returncode
    if outcome != "fail" and not keep:
        shutil.rmtree(d, ignore_errors=True)
    return seed, outcome, None if why is None else replay + " -- " + why, slivers(err) if outcome == "valid" else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("first", type=int)
    ap.add_argument("count", type=int)
    ap.add_argument("--bin", default=os.environ.get("TBLD_BIN", "build/bin"))
    ap.add_argument("--tmp", default=os.environ.get("TBLD_TMPDIR") or tempfile.gettempdir())
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--keep", action="store_true", help="keep every seed's files, not only the failing ones")
    a = ap.parse_args()
    root = os.path.join(a.tmp, "tbld_scenes")
    os.makedirs(root, exist_ok=True)
    counts, failures = {"valid": 0, "input error": 0, "fail": 0}, []
    simplified, needles = 0, []  # valid simplified runs; (seed, count) of those with slivers the input does not force
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        for seed, outcome, why, nsl in ex.map(lambda k: run_seed(k, a.bin, root, a.keep),
                                              range(a.first, a.first + a.count)):
            counts[outcome] += 1
            simplified += nsl is not None
            if nsl:
                needles.append((seed, nsl))
            done = sum(counts.values())
            if done % 1000 == 0 and done < a.count:
                print("... %d seeds: %d valid, %d clean input errors, %d failures" %
                      (done, counts["valid"], counts["input error"], counts["fail"]), flush=True)
            if why:
                failures.append(why)
                print("FAIL " + why, flush=True)
    print("random scenes %d..%d: %d valid, %d clean input errors, %d failures (files of failing seeds in %s)" %
          (a.first, a.first + a.count - 1, counts["valid"], counts["input error"], counts["fail"], root))
    # a measure, not a failure: the refinement's leftovers (see docs/cli.md, tbld-simplify)
    print("slivers below 1 degree the input does not force: %d in %d of %d valid simplified runs%s" %
          (sum(n for _, n in needles), len(needles), simplified,
           " (seed: count %s)" % ", ".join("%d: %d" % x for x in needles[:20]) if needles else ""))
    print("%d passed, %d failed" % (counts["valid"] + counts["input error"], counts["fail"]))
    return min(100, counts["fail"])


if __name__ == "__main__":
    sys.exit(main())
