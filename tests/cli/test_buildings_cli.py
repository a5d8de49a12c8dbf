"""tbld-buildings on Cape Town (bundled), Delft and Göteborg (valid closed solids, labels, meshcheck), and bad input."""
import json
import re
import os
import struct
import subprocess
import tempfile
import unittest

import plyfile

BIN = os.environ.get("TBLD_BIN", "build/bin")
SHARED = os.environ.get("TBLD_SHARED", "../shared")
TMP = os.environ.get("TBLD_TMPDIR") or tempfile.gettempdir()
REAL = os.path.join(SHARED, "data", "real")
# the data bundled in the repository (examples/data, NOTICE): tested on a clone without ../shared too
EXAMPLES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "data")
CT = os.path.join(EXAMPLES, "capetown")
DELFT = os.path.join(REAL, "delft-3dfier-testarea", "bgt_pand.geojson")
MESHCHECK = "/tmp/meshcheck-build/meshcheck"


def run(*args):
    p = subprocess.run([os.path.join(BIN, args[0])] + list(args[1:]), capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def tmp(name):
    path = os.path.join(TMP, "tb_" + name)
    if os.path.exists(path):
        os.remove(path)
    return path


def ply_labels(path):
    """Face labels and objects of a binary PLY written by libterrabld."""
    return [(f["label"], f["object"]) for f in plyfile.read(path)[1]]


def meshcheck():
    if not os.path.exists(MESHCHECK):
        subprocess.run(["sh", os.path.join(SHARED, "tools", "meshcheck", "build.sh")], capture_output=True)
    return MESHCHECK if os.path.exists(MESHCHECK) else None


class Solids:
    def solids(self, out, *args):
        rc, _, err = run("tbld-buildings", *args, "-o", out)
        self.assertEqual(rc, 0, err)
        rc, rep, _ = run("tbld-check", "-q", out)
        r = json.loads(rep)
        self.assertEqual(rc, 0, rep)
        self.assertTrue(r["valid"] and r["closed"], r["defects"])
        labels = ply_labels(out)
        self.assertEqual({lab for lab, _ in labels}, {2, 3, 4})  # WALL, ROOF, BASE on every face
        self.assertTrue(all(obj >= 0 for _, obj in labels))
        mc = meshcheck()
        if mc:
            m = json.loads(subprocess.run([mc, out], capture_output=True, text=True).stdout.replace("inf", "null"))
            self.assertTrue(m["valid"] and m["closed"], m)
            self.assertEqual(m["components"], r["components"])
        return r, err


class CapeTown(Solids, unittest.TestCase):
    """The bundled Cape Town DEM and footprints (examples/data/capetown)."""

    def test_capetown(self):
        r, err = self.solids(tmp("capetown.ply"), "--footprints", os.path.join(CT, "fp_proj_z-ue.geojson"),
                             "--footprints-crs", "EPSG:32734", "--terrain", os.path.join(CT, "3318CD_clip_utm34s.tif"))
        self.assertIn("305 footprints", err)
        self.assertLessEqual(r["components"], 305)

    def test_capetown_joined_with_ustar(self):
        terrain, solids, scene = tmp("ct_terrain.ply"), tmp("ct_solids.ply"), tmp("ct_scene.ply")
        dem = os.path.join(CT, "3318CD_clip_utm34s.tif")
        self.assertEqual(run("tbld-terrain", "--grid", dem, "-q", "-o", terrain)[0], 0)
        self.assertEqual(run("tbld-buildings", "--footprints", os.path.join(CT, "fp_proj_z-ue.geojson"),
                             "--footprints-crs", "EPSG:32734", "--terrain", dem, "-q", "-o", solids)[0], 0)
        rc, _, err = run("tbld-ustar", terrain, solids, "-o", scene)
        self.assertEqual(rc, 0, err)
        rc, rep, _ = run("tbld-check", "-q", scene)
        r = json.loads(rep)
        self.assertTrue(r["valid"], r["defects"])
        self.assertEqual((r["boundary_loops"], r["components"]), (1, 1))
        self.assertEqual({lab for lab, _ in ply_labels(scene)}, {1, 2, 3})  # terrain, walls, roofs: no base
        mc = meshcheck()
        if mc:
            m = json.loads(subprocess.run([mc, scene], capture_output=True, text=True).stdout.replace("inf", "null"))
            self.assertTrue(m["valid"], m)
            self.assertEqual((m["boundary_loops"], m["components"]), (1, 1))
        for args in (["--keep-a", "up"], [terrain], ["-o", tmp("x.xyz")]):
            with self.subTest(args=args):
                self.assertEqual(run("tbld-ustar", terrain, solids, "-o", tmp("y.ply"), *args)[0], 2)

    def test_scene_demo(self):
        out = tmp("demo.ply")
        rc, _, err = run("tbld-scene", "--demo", "-o", out)
        self.assertEqual(rc, 0, err)
        self.assertIn("valid", err)
        # simplified by default: fewer than half the joined shell's triangles; --no-simplify keeps them all
        m = re.search(r"simplify  (\d+) -> (\d+) triangles", err)
        self.assertIsNotNone(m, err)
        self.assertLess(int(m.group(2)), int(m.group(1)) / 2)
        # refined to 1 degree by default: no needle (it had 20, a 0.5 degree TIN face among them), as tbld-check counts
        self.assertIn("0 slivers below 1 degree, 0 more forced by the input", err)
        rc, rep, _ = run("tbld-check", "-q", out)
        self.assertEqual(json.loads(rep)["slivers"], 0, rep)
        rc, _, raw = run("tbld-scene", "--demo", "--no-simplify", "-o", tmp("demo_raw.ply"))
        self.assertEqual(rc, 0, raw)
        self.assertNotIn("simplify  ", raw)
        self.assertIn("check     %s triangles" % m.group(1), raw)
        rc, rep, _ = run("tbld-check", "-q", out)
        r = json.loads(rep)
        self.assertTrue(r["valid"] and r["boundary_loops"] == 1 and r["components"] == 1, r["defects"])
        mc = meshcheck()
        if mc:
            m = json.loads(subprocess.run([mc, out], capture_output=True, text=True).stdout.replace("inf", "null"))
            self.assertTrue(m["valid"] and m["boundary_loops"] == 1 and m["components"] == 1, m)
        self.assertEqual(run("tbld-scene", "--demo", "--dem", "x.tif", "-o", out)[0], 2)
        self.assertEqual(run("tbld-scene", "-o", out)[0], 2)

    def test_scene_takes_the_terrain_and_building_flags(self):
        """tbld-scene takes tbld-terrain's grid and terrain flags and tbld-buildings' building flags: the DEM's CRS
        and band, an adaptive capped terrain in a window with voids filled, the object table, and an STL that keeps
        its precision with --origin auto (UTM 34S coordinates, written less the rounded minimum corner)."""
        out, table = tmp("flags.stl"), tmp("flags.csv")
        x0, y0 = 263500, 6241500
        rc, _, err = run("tbld-scene", "--dem", os.path.join(CT, "3318CD_clip_utm34s.tif"), "--grid-crs", "EPSG:32734",
                         "--band", "1", "--max-error", "2", "--max-triangles", "2000", "--voids", "fill", "--window",
                         "%d,%d,%d,%d" % (x0, y0, x0 + 1200, y0 + 1200), "--footprints",
                         os.path.join(CT, "fp_proj_z-ue.geojson"), "--footprints-crs", "EPSG:32734", "--skip-outside",
                         "--min-height-attr", "min_height", "--objects", table, "--origin", "auto", "--no-simplify",
                         "-o", out)
        self.assertEqual(rc, 0, err)
        with open(out, "rb") as f:
            data = f.read()
        header = data[:80].decode().split()
        self.assertEqual(header[0], "tbld_origin")
        origin = [float(v) for v in header[1:4]]
        self.assertEqual(origin[:2], [263000.0, 6241000.0])
        n = struct.unpack_from("<I", data, 80)[0]
        xs = [struct.unpack_from("<3f", data, 84 + 50 * i + 12)[0] for i in range(n)]
        self.assertLess(max(abs(x) for x in xs), 2000)  # small numbers: float32 keeps centimetres
        rc, rep, _ = run("tbld-check", "-q", out)
        r = json.loads(rep)
        self.assertTrue(r["valid"], r["defects"])
        self.assertEqual(r["boundary_loops"], 1)
        m = re.search(r"terrain   \S+: (\d+) triangles", err)
        self.assertLessEqual(int(m.group(1)), 2000)
        with open(table) as f:
            rows = f.read().splitlines()
        self.assertEqual((rows[0], len(rows)), ("object,id,height,rule", 306))
        self.assertIn("footprints skipped: not wholly over the terrain", err)  # the window leaves most outside
        for args in (["--dsm", "x.tif"], ["--origin", "1,2"], ["--voids", "some"], ["--window", "1,2,3"]):
            rc, _, err = run("tbld-scene", "--contours", "x.dxf", "--footprints", "y.geojson", "-o", tmp("n.ply"), *args)
            self.assertEqual(rc, 2, (args, err))

    def test_scene_on_flat_ground(self):
        """--flat-ground Z instead of a DEM: the buildings on a flat terrain laid under them."""
        out = tmp("flat.ply")
        rc, _, err = run("tbld-scene", "--flat-ground", "12", "--footprints", os.path.join(CT, "fp_proj_z-ue.geojson"),
                         "--footprints-crs", "EPSG:32734", "-o", out)
        self.assertEqual(rc, 0, err)
        self.assertIn("terrain   flat ground", err)
        self.assertIn("305 footprints", err)
        rc, rep, _ = run("tbld-check", "-q", out)
        r = json.loads(rep)
        self.assertTrue(r["valid"] and r["boundary_loops"] == 1, r["defects"])
        terrain_z = {round(v[2], 6) for v in plyfile.read(out)[0]}
        self.assertIn(12.0, terrain_z)

    def test_capetown_without_crs_is_refused(self):
        rc, _, err = run("tbld-buildings", "--footprints", os.path.join(CT, "fp_proj_z-ue.geojson"), "--terrain",
                         os.path.join(CT, "3318CD_clip_utm34s.tif"), "-o", tmp("ct_nocrs.ply"))
        self.assertEqual(rc, 2)
        self.assertIn("--footprints-crs", err)
        self.assertFalse(os.path.exists(tmp("ct_nocrs.ply")))


@unittest.skipUnless(os.path.isdir(REAL), "shared data absent: " + REAL)
class RealFootprints(Solids, unittest.TestCase):
    def test_delft_blocks(self):
        table = tmp("delft.csv")
        r, err = self.solids(tmp("delft.ply"), "--footprints", DELFT, "--default-height", "9", "--flat-ground", "0",
                             "--objects", table)
        self.assertIn("160 footprints", err)
        with open(table) as f:
            rows = f.read().splitlines()
        self.assertEqual(rows[0], "object,id,height,rule")
        self.assertEqual(len(rows), 161)
        self.assertTrue(rows[1].startswith('0,"b') and rows[1].endswith(",9.000,default"), rows[1])
        self.assertLess(r["components"], 60)  # terraced houses merged into blocks

    def test_goteborg_heights_from_dsm(self):
        g = os.path.join(REAL, "goteborg-kronenhuset")
        r, err = self.solids(tmp("goteborg.ply"), "--footprints", os.path.join(g, "buildings.shp"), "--terrain",
                             os.path.join(g, "DEM_KRbig.tif"), "--dsm", os.path.join(g, "DSM_KRbig.tif"),
                             "--default-height", "10", "--skip-outside")
        self.assertIn("137 footprints", err)  # two rings with a zero-width cut to a hole are repaired
        self.assertIn("heights from DSM - DEM: 24 footprints, 1 without a usable value, 112 not wholly over the grids", err)
        self.assertIn("112 of 137 footprints skipped: not wholly over the terrain ('0', '1',", err)


BAD = {
    "bowtie": ('{"type":"Polygon","coordinates":[[[0,0],[10,10],[10,0],[0,10],[0,0]]]}', "crosses"),
    "two_points": ('{"type":"Polygon","coordinates":[[[0,0],[1,1],[0,0]]]}', "fewer than 3"),
    "hole_outside": ('{"type":"Polygon","coordinates":[[[0,0],[4,0],[4,4],[0,4],[0,0]],'
                     '[[10,10],[11,10],[11,11],[10,10]]]}', "outside the outer ring"),
}


class BadInput(unittest.TestCase):
    def write(self, name, geometry, props='{"height": 10}'):
        path = tmp(name + ".geojson")
        with open(path, "w") as f:
            f.write('{"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"EPSG:32633"}},'
                    '"features":[{"type":"Feature","properties":%s,"geometry":%s}]}' % (props, geometry))
        return path

    def test_skip_outside_before_the_heights(self):
        """Footprints outside the grids are left to the terrain step, which skips them by id with --skip-outside;
        the DSM step neither warns about them nor counts them as without a height."""
        dem, dsm, fp = tmp("so_dem.asc"), tmp("so_dsm.asc"), tmp("so_fp.geojson")
        for path, high in ((dem, 10), (dsm, 22)):
            with open(path, "w") as f:
                f.write("ncols 20\nnrows 20\nxllcorner 0\nyllcorner 0\ncellsize 5\n")
                f.write("".join(" ".join(str(high if 3 <= i <= 8 and 11 <= j <= 16 else 10) for i in range(20)) + "\n"
                                for j in range(20)))
        sq = lambda x, y, d: [[x, y], [x + d, y], [x + d, y + d], [x, y + d], [x, y]]
        feats = [{"type": "Feature", "properties": {"id": k}, "geometry": {"type": "Polygon", "coordinates": [r]}}
                 for k, r in (("in", sq(22, 22, 15)), ("24", sq(150, 150, 10)), ("edge", sq(90, 40, 20)))]
        with open(fp, "w") as f:
            json.dump({"type": "FeatureCollection", "features": feats}, f)
        rc, _, err = run("tbld-buildings", "--footprints", fp, "--footprints-crs", "EPSG:32633", "--terrain", dem,
                         "--dsm", dsm, "--skip-outside", "-o", tmp("so.ply"))
        self.assertEqual(rc, 0, err)
        self.assertNotIn("no height", err)
        self.assertIn("1 footprints, 0 without a usable value, 2 not wholly over the grids", err)
        self.assertIn("2 of 3 footprints skipped: not wholly over the terrain ('24', 'edge')", err)
        rc, _, err = run("tbld-scene", "--dem", dem, "--grid-crs", "EPSG:32633", "--footprints", fp, "--footprints-crs",
                         "EPSG:32633", "--dsm", dsm, "--skip-outside", "-o", tmp("so_scene.ply"))  # the same in a scene
        self.assertEqual(rc, 0, err)
        self.assertNotIn("no height", err)
        self.assertIn("default 0, surface 1)", err)

    def test_invalid_footprints_named(self):
        for name, (geom, why) in BAD.items():
            with self.subTest(case=name):
                src = self.write(name, geom)
                out = tmp(name + ".ply")
                rc, _, err = run("tbld-buildings", "--footprints", src, "--flat-ground", "0", "-o", out)
                self.assertEqual(rc, 2, err)
                self.assertIn(why, err)
                self.assertIn("footprint '0'", err)
                self.assertFalse(os.path.exists(out))
                if name == "bowtie":
                    continue  # cut into its lobes with --skip-invalid: test_repaired_with_skip_invalid
                rc, _, err = run("tbld-buildings", "--footprints", src, "--flat-ground", "0", "--skip-invalid",
                                 "-o", out)
                self.assertEqual(rc, 2)  # nothing left
                self.assertIn("no polygon footprint", err)

    def test_repaired_with_skip_invalid(self):
        """--skip-invalid drops only what cannot be made valid: a ring crossing itself (a bow tie) or touching
        itself (two squares joined at a corner) is cut into its simple loops; in a lon/lat file, a hole in
        other coordinates is dropped and its footprint kept."""
        two = ('{"type":"Feature","properties":{"height":10,"id":"eight"},"geometry":{"type":"Polygon",'
               '"coordinates":[[[20,0],[30,0],[30,10],[25,10],[25,0],[25,-10],[20,-10],[20,0]]]}}')
        src = self.write("tangled", BAD["bowtie"][0])
        with open(src) as f:
            text = f.read()
        with open(src, "w") as f:
            f.write(text[:-2] + "," + two + "]}")
        out = tmp("tangled.ply")
        rc, _, err = run("tbld-buildings", "--footprints", src, "--flat-ground", "0", "-o", out)
        self.assertEqual(rc, 2, err)
        rc, _, err = run("tbld-buildings", "--footprints", src, "--flat-ground", "0", "--skip-invalid", "-o", out)
        self.assertEqual(rc, 0, err)
        self.assertIn("footprint '0': ring 0 crosses or touches itself near (5.000, 5.000)", err)
        self.assertIn("cut into 2 simple footprints ('eight' to 'eight#2')", err)
        self.assertIn("4 footprints;", err)
        _, js, _ = run("tbld-check", "-q", out)
        r = json.loads(js)
        self.assertTrue(r["valid"] and r["closed"])
        self.assertEqual(r["components"], 4)
        # two triangles of 25 m2 and two squares of 50 m2, 10 m tall on a base 1 m below the ground; the
        # corner the squares share is split (1 mm copies)
        self.assertAlmostEqual(r["signed_volume"], (2 * 25 + 2 * 50) * 11, delta=1.0)
        ll = tmp("lonlat_hole.geojson")
        with open(ll, "w") as f:
            f.write('{"type":"FeatureCollection","features":[{"type":"Feature","properties":{"height":10},'
                    '"geometry":{"type":"Polygon","coordinates":[[[-71.06,42.36],[-71.0598,42.36],[-71.0598,42.3602],'
                    '[-71.06,42.3602],[-71.06,42.36]],[[330000,4690000],[330001,4690000],[330001,4690001],'
                    '[330000,4690000]]]}}]}')
        rc, _, err = run("tbld-buildings", "--footprints", ll, "--flat-ground", "0", "-o", tmp("ll.ply"))
        self.assertEqual(rc, 2, err)
        self.assertIn("is not in degrees", err)
        rc, _, err = run("tbld-buildings", "--footprints", ll, "--flat-ground", "0", "--skip-invalid", "-o",
                         tmp("ll.ply"))
        self.assertEqual(rc, 0, err)
        self.assertIn("footprint '0': hole 1 dropped", err)
        self.assertIn("1 footprints;", err)

    def test_heights_and_terrain(self):
        square = '{"type":"Polygon","coordinates":[[[0,0],[4,0],[4,4],[0,4],[0,0]]]}'
        for props, why in (('{}', "has no height"), ('{"height": -4}', "not positive"),
                           ('{"height": "5000"}', "absurd")):
            with self.subTest(props=props):
                rc, _, err = run("tbld-buildings", "--footprints", self.write("h", square, props), "--flat-ground", "0",
                                 "-o", tmp("h.ply"))
                self.assertEqual(rc, 2, err)
                self.assertIn(why, err)
        far = '{"type":"Polygon","coordinates":[[[900,900],[904,900],[904,904],[900,900]]]}'
        grid = tmp("flat.asc")
        with open(grid, "w") as f:
            f.write("ncols 3\nnrows 3\nxllcorner -5\nyllcorner -5\ncellsize 5\n" + "1 1 1\n" * 3)
        src = self.write("far", far)
        rc, _, err = run("tbld-buildings", "--footprints", src, "--terrain", grid, "-o", tmp("far.ply"))
        self.assertEqual(rc, 2)
        self.assertIn("not wholly over the terrain", err)
        rc, _, err = run("tbld-buildings", "--footprints", "/nonexistent/f.geojson", "--flat-ground", "0", "-o",
                         tmp("x.ply"))
        self.assertEqual(rc, 2)
        self.assertIn("cannot open", err)
        for args in (["--ground", "p150"], ["--base-margin", "0"], ["--floor-height", "x"], ["--bogus", "1"]):
            with self.subTest(args=args):
                rc, _, _ = run("tbld-buildings", "--footprints", src, "--flat-ground", "0", "-o", tmp("y.ply"), *args)
                self.assertEqual(rc, 2)
        rc, out, _ = run("tbld-buildings", "--help")
        self.assertEqual(rc, 0)
        self.assertIn("--footprints FILE", out)


if __name__ == "__main__":
    unittest.main()
