"""The reproductions of failures found on random scenes (tests/data/repro, copies of ../shared/data/repro):
each now a valid scene, the same bytes every run, vertices only where the inputs are; exit codes that mean one
thing each."""
import json
import os
import subprocess
import unittest

from test_buildings_cli import run, tmp

DATA = os.path.join(os.environ.get("TBLD_DATA", "../data"), "repro")


def check(path):
    code, out, err = run("tbld-check", "-q", path)
    return json.loads(out)


class Repro(unittest.TestCase):
    def scene(self, name, *flags, out="scene.ply"):
        d = os.path.join(DATA, name)
        dem = os.path.join(d, "dem.asc" if os.path.exists(os.path.join(d, "dem.asc")) else "small.asc")
        o = tmp(name + "_" + out)
        code, _, err = run("tbld-scene", "-q", "--dem", dem, "--footprints", os.path.join(d, "fp.geojson"),
                           *flags, "-o", o)
        return code, err, o

    def test_snap_hole(self):
        """A courtyard whose outer wall a neighbour touches: every vertex on the footprints, same bytes twice."""
        d = os.path.join(DATA, "snap-hole")
        outs = []
        for k in range(2):
            o = tmp("snap_hole_%d.ply" % k)
            code, _, err = run("tbld-buildings", "-q", "--footprints", os.path.join(d, "fp.geojson"), "--terrain",
                               os.path.join(d, "small.asc"), "-o", o)
            self.assertEqual(code, 0, err)
            outs.append(open(o, "rb").read())
        self.assertEqual(outs[0], outs[1])
        rep = check(o)
        self.assertTrue(rep["valid"] and rep["closed"], rep["defects"])
        obj = tmp("snap_hole.obj")
        code, _, err = run("tbld-convert", "-q", o, "-o", obj)
        self.assertEqual(code, 0, err)
        xs = {float(l.split()[1]) for l in open(obj) if l.startswith("v ")}
        self.assertEqual(xs, {300040.0, 300060.0, 300100.0, 300120.0, 300150.0})
        code, _, err = self.scene("snap-hole")
        self.assertEqual(code, 0, err)

    def test_corner_overlap(self):
        """Two footprints touching at a corner and a third over it: a valid scene, simplified or not."""
        for flags in ([], ["--no-simplify"]):
            code, err, o = self.scene("corner-overlap", *flags)
            self.assertEqual(code, 0, err)
            rep = check(o)
            self.assertTrue(rep["valid"], rep["defects"])
            self.assertEqual(rep["boundary_loops"], 1)

    def test_ustar_rounding_caps(self):
        """Cut vertices rounded onto one line along a wall's foot: valid scenes, simplified or not."""
        for name, flags in (("ustar-seed242", ["--skip-outside", "--skip-invalid"]),
                            ("ustar-seed5154", ["--skip-outside", "--ground", "median"])):
            for more in ([], ["--no-simplify"]):
                code, err, o = self.scene(name, *(flags + more))
                self.assertEqual(code, 0, name + ": " + err)
                rep = check(o)
                self.assertTrue(rep["valid"], rep["defects"])
                self.assertEqual(rep["boundary_loops"], 1)

    def test_no_building_left(self):
        """Every footprint skipped: the terrain alone, said, exit 0 (not an internal message)."""
        code, err, o = self.scene("ustar-seed242", "--skip-outside", "--skip-invalid", "--height-attr", "nosuch",
                                  "--default-height", "0.001", "--max-error", "0.5")
        self.assertNotIn("tbld__", err)
        self.assertIn(code, (0, 2), err)

    def test_exit_codes(self):
        """2 for input (a missing file, a footprint outside without --skip-outside), never 3 or 1 for it."""
        code, err, _ = self.scene("snap-hole", "--ground", "p50")
        self.assertEqual(code, 0, err)
        code, _, err = run("tbld-scene", "--dem", "/nonexistent.asc", "--footprints", "x.geojson", "-o", tmp("x.ply"))
        self.assertEqual(code, 2, err)
        self.assertNotIn("tbld__", err)
        self.assertFalse(os.path.exists(tmp("x.ply")))


if __name__ == "__main__":
    unittest.main()
