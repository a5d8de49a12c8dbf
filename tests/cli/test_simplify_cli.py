"""tbld-simplify on the Cape Town demo shell and on Fuji's full-resolution terrain: valid, the same border and
components, meshcheck agreeing, within the tolerance (Hausdorff, meshcheck); bad input."""
import json
import os
import re
import subprocess
import sys
import tempfile
import unittest

from test_buildings_cli import BIN, REAL, meshcheck, run

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes"))
import random_scenes  # noqa: E402

TMP = os.environ.get("TBLD_TMPDIR") or tempfile.gettempdir()


def report(path):
    _, js, _ = run("tbld-check", "-q", path)
    return json.loads(js)


class Simplify(unittest.TestCase):
    def simplify(self, src, tol, angle, min_angle, suffix=""):
        out = src.replace(".ply", "_simplified%s.ply" % suffix)
        rc, _, err = run("tbld-simplify", src, "--tol", str(tol), "--angle", str(angle), "--min-angle", str(min_angle),
                         "-o", out)
        self.assertEqual(rc, 0, err)
        m = re.search(r"(\d+) triangles -> (\d+) polygons \((\d+) terrain TINs\), (\d+) contours -> (\d+) triangles", err)
        self.assertIsNotNone(m, err)
        before, polygons, tins, contours, after = map(int, m.groups())
        self.assertGreaterEqual(tins, 1)
        self.assertLess(after, before)
        self.assertGreaterEqual(contours, polygons)
        a, b = report(src), report(out)
        self.assertTrue(b["valid"])
        for key in ("boundary_loops", "components", "closed"):
            self.assertEqual(a[key], b[key], key)
        mc = meshcheck()
        if mc:
            p = subprocess.run([mc, out], capture_output=True, text=True)
            theirs = json.loads(re.sub(r"\b(-?inf|nan)\b", "null", p.stdout))
            for key in ("valid", "boundary_loops", "components", "self_intersections"):
                self.assertEqual(b[key], theirs[key], key)
            p = subprocess.run([mc, "--hausdorff", src, out, "20000"], capture_output=True, text=True)
            self.assertLessEqual(json.loads(p.stdout)["hausdorff"], tol + 1e-9)
        return before, after

    def test_demo_shell(self):
        demo = os.path.join(TMP, "tsi_demo.ply")
        rc, _, err = run("tbld-scene", "--demo", "--no-simplify", "-q", "-o", demo)
        self.assertEqual(rc, 0, err)
        # the case: 20 degrees, valid, the same border, within 0.5 m (Hausdorff); without the quality
        # refinement fewer than the paper's 44.2 % of the triangles
        self.simplify(demo, 0.5, 2, 20, "_q")
        before, everywhere = self.simplify(demo, 0.5, 2, 0)
        self.assertLess(everywhere, 0.442 * before)
        # walls and roofs held to 0.1 m: at least as many triangles as at 0.5 m everywhere, and still valid
        out = os.path.join(TMP, "tsi_demo_labels.ply")
        rc, _, err = run("tbld-simplify", demo, "--tol", "0.5", "--tol-buildings", "0.1", "--min-angle", "0", "-o", out)
        self.assertEqual(rc, 0, err)
        self.assertTrue(report(out)["valid"])
        self.assertGreaterEqual(report(out)["triangles"], everywhere)

    @unittest.skipUnless(os.path.isdir(os.path.join(REAL, "fuji")), "shared data absent")
    def test_fuji_terrain(self):
        fuji = os.path.join(TMP, "tsi_fuji.ply")
        rc, _, err = run("tbld-terrain", "-q", "--grid", os.path.join(REAL, "fuji", "fuji_512x512.asc"), "-o", fuji)
        self.assertEqual(rc, 0, err)
        self.simplify(fuji, 5, 10, 0)

    def test_chains_that_cross_when_simplified(self):
        """Two buildings 2 cm apart on a sloped grid: dropping the 4 cm kink of A's wall foot (within the 0.1 m
        tolerance) makes its chain pass through the tip of B's spike, so the terrain's holes cross in plan. The
        points between go back on that chain and the terrain is still simplified (once, it kept all its 3,049
        faces, as did Boston's whole terrain)."""
        dem, fp, out = (os.path.join(TMP, "tsi_cross" + e) for e in (".asc", ".geojson", ".ply"))
        with open(dem, "w") as f:
            f.write("ncols 41\nnrows 41\nxllcorner -20\nyllcorner -20\ncellsize 1\nNODATA_value -9999\n")
            for j in range(41):
                f.write(" ".join("%.3f" % (0.01 * i + 0.02 * j) for i in range(41)) + "\n")
        a = [[0, -0.04], [2.5, -0.01], [5, 0], [7.5, -0.01], [10, -0.04], [10, 8], [0, 8], [0, -0.04]]
        b = [[0, -0.1], [4, -0.1], [5, -0.02], [6, -0.1], [10, -0.1], [10, -8], [0, -8], [0, -0.1]]
        feats = [{"type": "Feature", "properties": {"id": n, "height": h}, "geometry": {"type": "Polygon", "coordinates": [r]}}
                 for n, h, r in (("A", 10, a), ("B", 6, b))]
        with open(fp, "w") as f:
            json.dump({"type": "FeatureCollection", "features": feats}, f)
        rc, _, err = run("tbld-scene", "--dem", dem, "--footprints", fp, "--footprints-crs", "EPSG:32631", "--tol-buildings",
                         "0.1", "-o", out)
        self.assertEqual(rc, 0, err)
        m = re.search(r"simplify +(\d+) -> (\d+) triangles", err)
        self.assertIsNotNone(m, err)
        self.assertGreater(int(m.group(1)), 3000)
        self.assertLess(int(m.group(2)), 600)
        r = report(out)
        self.assertTrue(r["valid"] and r["boundary_loops"] == 1 and r["components"] == 1, r)

    def test_bad_input(self):
        out = os.path.join(TMP, "tsi_bad.ply")
        if os.path.exists(out):
            os.remove(out)
        self.assertEqual(run("tbld-simplify", "-o", out)[0], 2)
        rc, _, err = run("tbld-simplify", os.path.join(TMP, "tsi_none.ply"), "-o", out)
        self.assertEqual(rc, 2)
        self.assertIn("tsi_none.ply", err)
        fin = os.path.join(TMP, "tsi_fin.off")  # three faces on one edge
        with open(fin, "w") as f:
            f.write("OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n")
        rc, _, err = run("tbld-simplify", fin, "-o", out)
        self.assertEqual(rc, 2)
        self.assertIn("edge (0, 1) has 3 faces", err)
        rc, _, err = run("tbld-simplify", fin, "--tol", "-1", "-o", out)
        self.assertEqual(rc, 2)
        self.assertIn("dist_tol", err)
        rc, _, err = run("tbld-simplify", fin, "--angle", "abc", "-o", out)
        self.assertEqual(rc, 2)
        for bad in ("50", "nan", "-1"):
            rc, _, err = run("tbld-simplify", fin, "--min-angle", bad, "-o", out)
            self.assertEqual(rc, 2, bad)
            self.assertIn("min", err)
        rc, _, err = run("tbld-simplify", fin, "--max-edge", "-2", "-o", out)
        self.assertEqual(rc, 2)
        self.assertIn("max_edge", err)
        rc, _, err = run("tbld-simplify", fin, "--tol-terrain", "0", "-o", out)
        self.assertEqual(rc, 2)
        self.assertIn("positive", err)
        self.assertFalse(os.path.exists(out), "no partial output")


class TinSlivers(unittest.TestCase):
    """Random scenes (tests/scenes/random_scenes.py) whose terrain TINs kept needles below 1 degree that the
    input does not force, 28, 9 and 7 of them before the TIN's sliver passes (tin_slivers.cpp): none now, and the
    simplified scene within the terrain's tolerance of the one not simplified (meshcheck's Hausdorff distance)."""

    def test_no_unforced_slivers(self):
        root = os.path.join(TMP, "tsi_slivers")
        for seed in (324, 128, 115):
            d, args, _ = random_scenes.make(seed, root)
            out, raw = os.path.join(d, "out.ply"), os.path.join(d, "raw.ply")
            p = subprocess.run([os.path.join(BIN, "tbld-scene")] + args + ["-o", out], capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, p.stderr)
            counts = random_scenes.simplify_counts(p.stderr)
            self.assertIsNotNone(counts, p.stderr)
            self.assertEqual(counts[1], 0, "seed %d: %s" % (seed, p.stderr))
            self.assertTrue(report(out)["valid"])
            tol = float(re.search(r"terrain within ([0-9.]+) m", p.stderr).group(1))
            mc = meshcheck()
            if mc:
                p = subprocess.run([os.path.join(BIN, "tbld-scene")] + args + ["--no-simplify", "-q", "-o", raw],
                                   capture_output=True, text=True)
                self.assertEqual(p.returncode, 0, p.stderr)
                p = subprocess.run([mc, "--hausdorff", raw, out, "20000"], capture_output=True, text=True)
                self.assertLessEqual(json.loads(p.stdout)["hausdorff"], tol + 1e-9, "seed %d" % seed)


if __name__ == "__main__":
    unittest.main()
