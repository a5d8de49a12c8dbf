"""tbld-solids on a block of the Sionna Munich buildings (made solids, overlapping ones joined: one valid closed
union), then tbld-ustar with a seeded bumpy terrain under them (valid, one border), meshcheck agreeing; bad
input. The whole city is measured by bench/bench_ustar.py."""
import json
import math
import os
import re
import shutil
import struct
import subprocess
import tempfile
import unittest

import plyfile
from test_buildings_cli import REAL, meshcheck, run

TMP = os.environ.get("TBLD_TMPDIR") or tempfile.gettempdir()
MUNICH = os.path.join(REAL, "sionna-munich", "meshes")


def write_bumps(path):
    """300 x 245 samples 5 m apart over the scene, between -0.9 and -0.1 m: under every wall's foot (z = 0),
    above the bottoms (extended to -1 m)."""
    nx, ny, x0, y0 = 300, 245, -810.0, -692.0
    with open(path, "w") as f:
        f.write("ncols %d\nnrows %d\nxllcenter %g\nyllcenter %g\ncellsize 5\n" % (nx, ny, x0, y0))
        for j in reversed(range(ny)):
            y = y0 + 5 * j
            f.write(" ".join("%.4f" % (-0.5 + 0.3 * math.sin(0.013 * (x0 + 5 * i) + 0.4) * math.cos(0.017 * y) +
                                       0.1 * math.sin(0.05 * (x0 + 5 * i + y))) for i in range(nx)) + "\n")


def first_xy(path):
    """x, y of the first vertex of a binary little-endian PLY whose vertices start with float x, y."""
    with open(path, "rb") as f:
        data = f.read(4096)
    end = data.index(b"end_header\n") + len(b"end_header\n")
    return struct.unpack_from("<ff", data, end)


def block(dst, x0, y0, x1, y1):
    """The buildings whose first file starts inside the rectangle, linked into dst (a debug build under
    the sanitizers is too slow for the whole city)."""
    os.makedirs(dst, exist_ok=True)
    for name in os.listdir(dst):
        os.remove(os.path.join(dst, name))
    inside, n = set(), 0
    for name in sorted(os.listdir(MUNICH)):
        if not name.endswith(".ply") or name == "ground.ply":
            continue
        key = name.split("-itu_")[0]
        if key not in inside:
            x, y = first_xy(os.path.join(MUNICH, name))
            if not (x0 <= x < x1 and y0 <= y < y1):
                continue
            inside.add(key)
        os.symlink(os.path.join(os.path.abspath(MUNICH), name), os.path.join(dst, name))
        n += 1
    return len(inside), n


def agree(test, path):
    """tbld-check's verdict, and meshcheck's where it is built."""
    _, js, _ = run("tbld-check", "-q", path)
    ours = json.loads(js)
    mc = meshcheck()
    if mc:
        p = subprocess.run([mc, path], capture_output=True, text=True)
        theirs = json.loads(re.sub(r"\b(-?inf|nan)\b", "null", p.stdout))
        for key in ("valid", "closed", "components", "boundary_loops", "self_intersections", "nonmanifold_vertices"):
            test.assertEqual(ours[key], theirs[key], key)
    return ours


def on_terrain(test, asc, solids, name):
    """The solids joined by tbld-ustar with the TIN of grid asc: exit 0 and valid; tbld-check's report."""
    terrain, scene = os.path.join(TMP, name + "_terrain.ply"), os.path.join(TMP, name + "_scene.ply")
    rc, _, err = run("tbld-terrain", "-q", "--grid", asc, "-o", terrain)
    test.assertEqual(rc, 0, err)
    rc, _, err = run("tbld-ustar", terrain, solids, "-o", scene)
    test.assertEqual(rc, 0, err)
    ours = agree(test, scene)
    test.assertTrue(ours["valid"])
    return ours


BUNDLED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "data", "munich")


class BundledMunich(unittest.TestCase):
    """Two of the Munich buildings bundled in examples/data (on a clone without ../shared too)."""

    def test_two_buildings_on_a_terrain(self):
        src, solids, objects = (os.path.join(TMP, "ts_bundled" + x) for x in ("", ".ply", ".csv"))
        shutil.rmtree(src, ignore_errors=True)
        os.makedirs(src)
        for name in ("Alter_Hof.ply", "St__Peter-itu_metal.ply"):
            shutil.copy(os.path.join(BUNDLED, name), src)
        rc, _, err = run("tbld-solids", src, "--parts-sep", "-itu_", "--bottom", "-1", "--objects", objects,
                         "-o", solids)
        self.assertEqual(rc, 0, err)
        self.assertIn("2 files, 2 buildings (0 left out)", err)
        with open(objects) as f:
            self.assertEqual(f.read().splitlines(), ["object,building", '0,"Alter_Hof"', '1,"St__Peter"'])
        ours = agree(self, solids)
        self.assertTrue(ours["valid"] and ours["closed"])
        mats = {}
        for face in plyfile.read(solids)[1]:
            mats.setdefault(face["object"], set()).add(face["material"])
        self.assertEqual(mats[1], {11})  # St Peter: metal, from its file name
        self.assertIn(1, mats[0])        # Alter Hof: none given, its walls concrete by default
        asc = os.path.join(TMP, "ts_bundled_bumps.asc")
        with open(asc, "w") as f:        # between -0.9 and -0.1 m: under every foot, above the bottoms
            f.write("ncols 60\nnrows 70\nxllcenter -70\nyllcenter -230\ncellsize 5\n")
            for j in reversed(range(70)):
                f.write(" ".join("%.3f" % (-0.5 + 0.35 * math.sin(0.1 * i + 0.07 * j)) for i in range(60)) + "\n")
        ours = on_terrain(self, asc, solids, "ts_bundled")
        self.assertEqual(ours["boundary_loops"], 1)  # (St Peter's parts above its roof stay pieces of their own)


@unittest.skipUnless(os.path.isdir(MUNICH), "shared data absent: " + MUNICH)
class Munich(unittest.TestCase):
    def test_union_and_terrain(self):
        solids, objects = os.path.join(TMP, "ts_munich.ply"), os.path.join(TMP, "ts_munich.csv")
        src = os.path.join(TMP, "ts_munich_block")
        nb, nfiles = block(src, 200, -200, 400, 0)   # about 70 buildings south-east of the Frauenkirche
        rc, _, err = run("tbld-solids", src, "--parts-sep", "-itu_", "--bottom", "-1",
                         "--skip-invalid", "--objects", objects, "-o", solids)
        self.assertEqual(rc, 0, err)
        m = re.search(r"(\d+) buildings \((\d+) left out\) -> (\d+) solids \((\d+) unfit repaired, (\d+) left out, "
                      r"(\d+) in (\d+) overlapping groups, (\d+) of them grown 1 touch gap to overlap clearly, (\d+) left "
                      r"out\)", err)
        self.assertIsNotNone(m, err)
        buildings, _, nsolids, repaired, unfit, joined, groups, grown, not_joined = map(int, m.groups())
        self.assertEqual(buildings, nb)
        self.assertIn("%d files" % nfiles, err)
        self.assertGreater(joined, nsolids / 2)     # most stand in blocks of shared walls
        self.assertEqual(unfit, 0)                  # those that intersect themselves or are open are wrapped
        wrapped = re.findall(r"building '[^']+' \(solid \d+\), \d+ faces, [a-z -]+: replaced by its alpha wrap", err)
        self.assertEqual(len(wrapped), repaired, "each one named")
        self.assertEqual(not_joined, 0)             # nearly coinciding walls are joined once grown 1 mm
        named = re.findall(r"building '[^']+' \(solid \d+\)(?:, \d+ faces,)? left out", err)
        self.assertEqual(len(named), unfit + not_joined, "each one named")
        with open(objects) as f:
            self.assertEqual(len(f.read().splitlines()), 1 + buildings)
        ours = agree(self, solids)
        self.assertTrue(ours["valid"] and ours["closed"])
        asc = os.path.join(TMP, "ts_bumps.asc")
        write_bumps(asc)
        ours = on_terrain(self, asc, solids, "ts_munich")
        self.assertEqual(ours["boundary_loops"], 1)

    def test_flat_ground_at_the_feet(self):
        """A block with buildings whose walls cross just above their feet (element_723 and element_729, among
        others), on a flat ground exactly at z = 0: the walls go on below the feet, so the join is valid (with
        vertical skirts, gaps between such neighbours closed exactly on the ground: non-manifold vertices)."""
        solids, src = os.path.join(TMP, "ts_flat_solids.ply"), os.path.join(TMP, "ts_flat_block")
        block(src, -620, -80, -500, 20)
        rc, _, err = run("tbld-solids", "-q", src, "--parts-sep", "-itu_", "--bottom", "-1", "-o", solids)
        self.assertEqual(rc, 0, err)
        asc = os.path.join(TMP, "ts_flat.asc")
        with open(asc, "w") as f:
            f.write("ncols 60\nnrows 60\nxllcorner -680\nyllcorner -150\ncellsize 4\n")
            f.write(("0 " * 60 + "\n") * 60)
        ours = on_terrain(self, asc, solids, "ts_flat")
        self.assertEqual((ours["boundary_loops"], ours["nonmanifold_vertices"]), (1, 0))

    def test_one_bar_per_stage(self):
        """On a terminal: one bar for reading the files and making the solids (not one per file), then one per
        stage of the library."""
        from test_cli import on_terminal
        out, src = os.path.join(TMP, "ts_bars.ply"), os.path.join(TMP, "ts_bars_block")
        _, nfiles = block(src, -620, -80, -500, 20)
        self.assertGreater(nfiles, 4)
        rc, text = on_terminal("tbld-solids", src, "--parts-sep", "-itu_", "--bottom", "-1", "-o", out)
        self.assertEqual(rc, 0, text[-2000:])
        done = re.findall(r"\r(\S[^\r\n\[]*?)\s*\[#+\] 100% [\d.]+ s\r?\n", text)
        self.assertEqual(done, ["reading solids", "union", "check", "writing mesh"])
        os.remove(out)


class BadInput(unittest.TestCase):
    def test_refusals(self):
        out = os.path.join(TMP, "ts_bad.ply")
        if os.path.exists(out):
            os.remove(out)
        rc, _, err = run("tbld-solids", "-o", out)
        self.assertEqual(rc, 2)
        rc, _, err = run("tbld-solids", "--frobnicate", "x.ply", "-o", out)
        self.assertEqual((rc, "unknown option" in err), (2, True))
        rc, _, err = run("tbld-solids", os.path.join(TMP, "no_such_building.ply"), "-o", out)
        self.assertEqual(rc, 2)
        self.assertIn("no_such_building.ply", err)
        empty = os.path.join(TMP, "ts_empty_dir")
        os.makedirs(empty, exist_ok=True)
        rc, _, err = run("tbld-solids", empty, "-o", out)
        self.assertEqual(rc, 2)
        self.assertIn("no building mesh", err)
        # an open, non-planar sheet cannot be made a solid: refused, or left out with --skip-invalid
        sheet = os.path.join(TMP, "ts_sheet.off")
        with open(sheet, "w") as f:
            f.write("OFF\n4 2 0\n0 0 0\n1 0 1\n1 1 0\n0 1 1\n3 0 1 2\n3 0 2 3\n")
        box = os.path.join(TMP, "ts_box.off")
        with open(box, "w") as f:
            f.write("OFF\n8 12 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
                    "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n"
                    "3 3 0 4\n3 3 4 7\n")
        rc, _, err = run("tbld-solids", sheet, box, "--repair-alpha", "0", "-o", out)
        self.assertEqual(rc, 2, err)
        self.assertIn("not a closed oriented 2-manifold", err)
        self.assertFalse(os.path.exists(out), "no partial output")
        rc, _, err = run("tbld-solids", sheet, box, "--repair-alpha", "0", "--skip-invalid", "-o", out)
        self.assertEqual(rc, 0, err)
        self.assertIn("0 unfit repaired, 1 left out", err)
        # by default it is wrapped: a thin closed slab around the sheet
        rc, _, err = run("tbld-solids", sheet, box, "-o", out)
        self.assertEqual(rc, 0, err)
        self.assertRegex(err, r"building '[^']*' \(solid 0\), 2 faces, not closed: replaced by its alpha wrap")
        self.assertIn("1 unfit repaired, 0 left out", err)
        rc, _, err = run("tbld-solids", sheet, "--repair-alpha", "-1", "-o", out)
        self.assertEqual((rc, "--repair-alpha wants" in err), (2, True))


if __name__ == "__main__":
    unittest.main()
