"""tbld-ustar on seeded random scenes (bumpy terrain with a plateau, boxes touching, straddling, beyond the
border, floating, buried, on terrain edges, standing on the plateau): every output valid, and tbld-check and
../shared/tools/meshcheck agree on all of them."""
import json
import math
import os
import random
import re
import subprocess
import tempfile
import unittest

from test_buildings_cli import meshcheck, run

TMP = os.environ.get("TBLD_TMPDIR") or tempfile.gettempdir()
N = 41          # samples per side, 1 m apart
PLATEAU = 1.0   # the terrain is flat at this height wherever the bumps are lower


def height(x, y):
    return max(PLATEAU, 3 * math.sin(0.3 * x) * math.cos(0.25 * y) + 0.1 * x)


def write_asc(path):
    with open(path, "w") as f:
        f.write("ncols %d\nnrows %d\nxllcorner -0.5\nyllcorner -0.5\ncellsize 1\n" % (N, N))
        for j in reversed(range(N)):
            f.write(" ".join("%.17g" % height(i, j) for i in range(N)) + "\n")


def flat_under(x0, y0, x1, y1):
    """Whether every grid cell the rectangle touches is flat at the plateau (so a base there lies on it)."""
    return all(height(i, j) == PLATEAU for i in range(int(math.floor(x0)), int(math.ceil(x1)) + 1)
               for j in range(int(math.floor(y0)), int(math.ceil(y1)) + 1))


def boxes(rng, full):
    """Disjoint boxes, one per 5 m cell of a 10 x 10 layout (the outer ring reaching past the 40 m border)."""
    out, kinds = [], set()
    for cj in range(10):
        for ci in range(10):
            if rng.random() < 0.35:
                continue
            cx0, cy0 = ci * 5 - 3.0, cj * 5 - 3.0   # cells from -3 to 47: past the border on every side
            w, h = 1 + 3 * rng.random(), 1 + 3 * rng.random()
            x0, y0 = cx0 + 0.4 + rng.random() * (4.5 - w), cy0 + 0.4 + rng.random() * (4.5 - h)
            if full and rng.random() < 0.3:        # walls along terrain edges, corners on terrain vertices
                x0, y0, w, h = math.floor(x0) + 1, math.floor(y0) + 1, max(1, round(w) - 1), max(1, round(h) - 1)
            x1, y1 = x0 + w, y0 + h
            r = rng.random()
            inside = 0 <= x0 and x1 <= 40 and 0 <= y0 and y1 <= 40
            if not inside:                          # cut open at the border, so always joined to the terrain
                r = 1.0
            if full and inside and flat_under(x0, y0, x1, y1):
                z0, z1, kind = PLATEAU, PLATEAU + 2 + 8 * rng.random(), "on the plateau"
            elif r < 0.08:
                z0, z1, kind = 20.0, 24.0, "floating"
            elif r < 0.16:
                z0, z1, kind = -30.0, -25.0, "buried"
            else:
                z0, z1, kind = -6.0, 3 + 10 * rng.random(), "straddling"
            if not inside:
                kind = "beyond the border"
            kinds.add(kind)
            out.append((x0, y0, z0, x1, y1, z1))
    return out, kinds


def write_boxes(path, bs):
    faces = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4),
             (1, 2, 6), (1, 6, 5), (2, 3, 7), (2, 7, 6), (3, 0, 4), (3, 4, 7)]
    with open(path, "w") as f:
        f.write("OFF\n%d %d 0\n" % (8 * len(bs), 12 * len(bs)))
        for x0, y0, z0, x1, y1, z1 in bs:
            for x, y, z in ((x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
                            (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)):
                f.write("%.17g %.17g %.17g\n" % (x, y, z))
        for k in range(len(bs)):
            for a, b, c in faces:
                f.write("3 %d %d %d\n" % (8 * k + a, 8 * k + b, 8 * k + c))


class RandomScenes(unittest.TestCase):
    def test_valid_and_meshcheck_agrees(self):
        mc = meshcheck()
        asc = os.path.join(TMP, "tu_bumps.asc")
        write_asc(asc)
        seen = set()
        for seed in range(1, 7):
            rng = random.Random(seed)
            full = seed % 2 == 1
            terrain = os.path.join(TMP, "tu_terrain_%d.ply" % seed)
            args = ["tbld-terrain", "-q", "--grid", asc, "-o", terrain] + ([] if full else ["--max-error", "0.2"])
            rc, _, err = run(*args)
            self.assertEqual(rc, 0, err)
            bs, kinds = boxes(rng, full)
            seen |= kinds
            solids = os.path.join(TMP, "tu_boxes_%d.off" % seed)
            write_boxes(solids, bs)
            for ka in ("pos", "neg"):
                for kb in ("pos", "neg"):
                    with self.subTest(seed=seed, keep_a=ka, keep_b=kb):
                        out = os.path.join(TMP, "tu_joined_%d_%s_%s.ply" % (seed, ka, kb))
                        rc, _, err = run("tbld-ustar", "-q", terrain, solids, "--keep-a", ka, "--keep-b", kb, "-o", out)
                        self.assertEqual(rc, 0, err)
                        _, js, _ = run("tbld-check", "-q", out)
                        ours = json.loads(js)
                        self.assertTrue(ours["valid"])
                        if ka == "pos" and kb == "pos":     # terrain + buildings: the terrain's one border
                            self.assertEqual(ours["boundary_loops"], 1)
                        if not mc:
                            continue
                        p = subprocess.run([mc, out], capture_output=True, text=True)
                        theirs = json.loads(re.sub(r"\b(-?inf|nan)\b", "null", p.stdout))
                        for key in ("valid", "closed", "vertices", "components", "boundary_loops",
                                    "self_intersections", "nonmanifold_vertices"):
                            self.assertEqual(ours[key], theirs[key], key)
                        self.assertAlmostEqual(ours["area"], theirs["area"], places=5)
        self.assertEqual(seen, {"on the plateau", "floating", "buried", "straddling", "beyond the border"})


if __name__ == "__main__":
    unittest.main()
