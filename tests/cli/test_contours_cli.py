"""tbld-terrain --contours: OS Terrain 50 SK00 as DXF, Shapefile and GML (valid, one border, no flat
triangle, DXF and Shapefile the same mesh), a 2 km clip of it bundled in examples/data/sk00 (terrain, grids
and a scene, run on a clone without ../shared too); the plain text format; bad contour files."""
import json
import os
import re
import subprocess
import unittest

import plyfile

from test_buildings_cli import REAL, TMP, meshcheck, run

SK00 = os.path.join(REAL, "os-terrain50-sk00-contours")
CLIP = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "data", "sk00",
                    "sk00_clip.dxf")


def tmp(name):
    path = os.path.join(TMP, "tc_" + name)
    if os.path.exists(path):
        os.remove(path)
    return path


def flat_faces(ply_path):
    """Faces with three corners at one height, counted from the binary PLY independently of the library."""
    verts, faces = plyfile.read(ply_path)
    z = [v[2] for v in verts]
    flat = sum(z[a] == z[b] == z[c] for a, b, c in (f["vertex_indices"] for f in faces))
    return flat, z


@unittest.skipUnless(os.path.isdir(SK00), "shared data absent: " + SK00)
class OSTerrain50(unittest.TestCase):
    def terrain(self, src, name, *args, top=185.0):
        out = tmp(name)
        rc, _, err = run("tbld-terrain", "--contours", os.path.join(SK00, src), "-o", out, *args)
        self.assertEqual(rc, 0, err)
        rc, rep, _ = run("tbld-check", "-q", out)
        r = json.loads(rep)
        self.assertTrue(r["valid"], r)
        self.assertEqual(r["boundary_loops"], 1)
        self.assertEqual(r["components"], 1)
        self.assertIn("0 left", err)
        flat, z = flat_faces(out)
        self.assertEqual(flat, 0)
        # contour levels 90..180 m: every height within half an interval beyond them (or a spot height)
        self.assertGreaterEqual(min(z), 85.0)
        self.assertLessEqual(max(z), top)
        mc = meshcheck()
        if mc:
            p = subprocess.run([mc, out], capture_output=True, text=True)
            theirs = json.loads(re.sub(r"\b(-?inf|nan)\b", "null", p.stdout))
            for key in ("valid", "boundary_loops", "components", "self_intersections"):
                self.assertEqual(r[key], theirs[key], key)
        return out, err

    def test_dxf_and_shapefile_same_mesh(self):
        a, err = self.terrain("SK00_contours.dxf", "sk00_dxf.ply")
        self.assertIn("322 contours", err)
        b, _ = self.terrain("SK00_contours.shp", "sk00_shp.ply")
        with open(a, "rb") as f, open(b, "rb") as g:
            self.assertEqual(f.read(), g.read())

    def test_gml_with_spot_heights(self):
        out, err = self.terrain("SK00.gml", "sk00_gml.ply", top=187.0)  # the highest spot height is 187 m
        self.assertIn("56 spot heights", err)

    def test_boundary_polygon(self):
        # a hexagon around the tile: the contours' ends are inside it (dangling), the TIN fills the hexagon
        hexagon = "399000,299000,411000,299000,412000,305000,411000,311000,399000,311000,398000,305000"
        out = tmp("sk00_hex.ply")
        rc, _, err = run("tbld-terrain", "--contours", os.path.join(SK00, "SK00_contours.shp"), "--boundary", hexagon,
                         "-o", out)
        self.assertEqual(rc, 0, err)
        self.assertIn("108 dangling", err)
        r = json.loads(run("tbld-check", "-q", out)[1])
        self.assertTrue(r["valid"] and r["boundary_loops"] == 1, r)
        flat, _ = flat_faces(out)
        self.assertEqual(flat, 0)
        # cutting through contours is refused, naming one
        rc, _, err = run("tbld-terrain", "--contours", os.path.join(SK00, "SK00_contours.shp"), "--boundary",
                         "400000,300000,410000,300000,405000,306000", "-o", tmp("cut.ply"))
        self.assertEqual(rc, 2)
        self.assertIn("lies outside the boundary", err)

    def test_layer_filter(self):
        self.terrain("SK00_contours.dxf", "sk00_a.ply", "--layer", "0")  # GDAL writes every entity on layer 0
        rc, _, err = run("tbld-terrain", "--contours", os.path.join(SK00, "SK00_contours.dxf"), "--layer", "none",
                         "-o", tmp("none.ply"))
        self.assertEqual(rc, 2)
        self.assertIn("no contour on layer 'none'", err)
        self.assertFalse(os.path.exists(tmp("none.ply")))


@unittest.skipUnless(os.path.isdir(SK00), "shared data absent: " + SK00)
class GridFromContours(unittest.TestCase):
    def test_tin_and_kriging_grids(self):
        # SK00 on a 100 m grid by both methods: the tile's 101 x 101 samples, no void, heights within the levels
        # (the TIN's summits at most half an interval beyond); the two methods agree to within an interval (RMS)
        grids = {}
        for method, ext in (("tin", "asc"), ("kriging", "tif")):
            out = tmp("sk00_%s.%s" % (method, ext))
            rc, _, err = run("tbld-grid", "--contours", os.path.join(SK00, "SK00_contours.shp"), "--cell", "100",
                             "--method", method, "-o", out)
            self.assertEqual(rc, 0, err)
            self.assertIn("101 x 101 samples", err)
            self.assertIn("0 voids", err)
            # the grid read back (GDAL for the GeoTIFF) and triangulated: 2 x 100 x 100 triangles, heights kept
            ply = tmp("sk00_%s.ply" % method)
            rc, _, err = run("tbld-terrain", "--grid", out, "-o", ply)
            self.assertEqual(rc, 0, err)
            self.assertIn("101 x 101 samples (0 voids)", err)
            _, z = flat_faces(ply)
            grids[method] = z
            self.assertEqual(len(grids[method]), 101 * 101)
            self.assertGreaterEqual(min(grids[method]), 80.0)
            self.assertLessEqual(max(grids[method]), 190.0)
        d = [a - b for a, b in zip(grids["tin"], grids["kriging"])]
        self.assertLess((sum(x * x for x in d) / len(d)) ** 0.5, 10.0)

    def test_boundary_polygon_voids(self):
        # a triangle around the tile: kriged samples outside it are voids, the others are not
        tri = "390000,290000,430000,290000,405000,330000"
        for method in ("tin", "kriging"):
            out = tmp("sk00_tri_%s.asc" % method)
            rc, _, err = run("tbld-grid", "--contours", os.path.join(SK00, "SK00_contours.shp"), "--cell", "500",
                             "--method", method, "--boundary", tri, "--bounds", "390000,290000,430000,330000",
                             "-o", out)
            self.assertEqual(rc, 0, err)
            with open(out) as f:
                vals = [float(v) for r in f.read().split("\n")[6:] for v in r.split()]
            self.assertEqual(len(vals), 81 * 81)
            voids = sum(v == -9999 for v in vals)
            self.assertGreater(voids, 81 * 81 // 3)  # the triangle covers half the square
            self.assertLess(voids, 81 * 81 * 2 // 3)

    def test_bad_usage(self):
        rc, _, err = run("tbld-grid", "--contours", os.path.join(SK00, "SK00_contours.shp"), "--cell", "0",
                         "-o", tmp("x.asc"))
        self.assertEqual(rc, 2)
        rc, _, err = run("tbld-grid", "--contours", os.path.join(SK00, "SK00_contours.shp"), "--cell", "100",
                         "-o", tmp("x.png"))
        self.assertEqual(rc, 2)
        self.assertIn("unknown grid format", err)
        self.assertFalse(os.path.exists(tmp("x.png")))


@unittest.skipUnless(os.path.isdir(SK00), "shared data absent: " + SK00)
class SceneOnContours(unittest.TestCase):
    def test_scene_on_contour_terrain(self):
        # the whole pipeline on contour terrain: 30 houses (EPSG:27700) on SK00 -> one valid shell, one border
        feats = []
        for i in range(6):
            for j in range(5):
                x0, y0 = 404000 + 30 * i + (i * j) % 3, 305000 + 25 * j
                ring = [[x0, y0], [x0 + 10, y0], [x0 + 10, y0 + 8], [x0, y0 + 8], [x0, y0]]
                feats.append({"type": "Feature", "properties": {"id": 5 * i + j, "height": 6 + 3 * ((i + j) % 3)},
                              "geometry": {"type": "Polygon", "coordinates": [ring]}})
        fp, out = tmp("estate.geojson"), tmp("scene.ply")
        with open(fp, "w") as f:
            json.dump({"type": "FeatureCollection", "features": feats}, f)
        rc, _, err = run("tbld-scene", "--contours", os.path.join(SK00, "SK00_contours.shp"), "--footprints", fp,
                         "--footprints-crs", "EPSG:27700", "-o", out)
        self.assertEqual(rc, 0, err)
        self.assertIn("30 footprints", err)
        rc, rep, _ = run("tbld-check", "-q", out)
        r = json.loads(rep)
        self.assertTrue(r["valid"], r)
        self.assertEqual((r["boundary_loops"], r["components"]), (1, 1))
        labels = {f["label"] for f in plyfile.read(out)[1]}
        self.assertEqual(labels, {1, 2, 3})  # terrain, walls, roofs
        rc, _, err = run("tbld-scene", "--contours", os.path.join(SK00, "SK00_contours.shp"), "--dem", "x.tif",
                         "--footprints", fp, "-o", tmp("both.ply"))
        self.assertEqual(rc, 2)


class BundledClip(unittest.TestCase):
    """SK00 clipped to 403000-405000 E, 303000-305000 N (20 contours at 120-170 m), bundled in the repository."""
    BOUNDS = "403000,303000,405000,305000"

    def shell(self, out):
        rc, rep, _ = run("tbld-check", "-q", out)
        r = json.loads(rep)
        self.assertTrue(r["valid"], r)
        self.assertEqual((r["boundary_loops"], r["components"]), (1, 1))
        return r

    def test_terrain(self):
        out = tmp("clip.ply")
        rc, _, err = run("tbld-terrain", "--contours", CLIP, "--bounds", self.BOUNDS, "-o", out)
        self.assertEqual(rc, 0, err)
        self.assertIn("20 contours", err)
        self.assertIn("0 left", err)
        self.shell(out)
        flat, z = flat_faces(out)
        self.assertEqual(flat, 0)
        self.assertGreaterEqual(min(z), 110.0)  # levels 120..170: within an interval beyond them
        self.assertLessEqual(max(z), 180.0)

    def test_grids(self):
        # a 50 m grid by both methods: 41 x 41 samples, no void, the two within an interval of each other (RMS)
        grids = {}
        for method in ("tin", "kriging"):
            out = tmp("clip_%s.asc" % method)
            rc, _, err = run("tbld-grid", "--contours", CLIP, "--bounds", self.BOUNDS, "--cell", "50", "--method",
                             method, "-o", out)
            self.assertEqual(rc, 0, err)
            self.assertIn("41 x 41 samples", err)
            self.assertIn("0 voids", err)
            with open(out) as f:
                grids[method] = [float(v) for r in f.read().split("\n")[6:] for v in r.split()]
            self.assertEqual(len(grids[method]), 41 * 41)
        d = [a - b for a, b in zip(grids["tin"], grids["kriging"])]
        self.assertLess((sum(x * x for x in d) / len(d)) ** 0.5, 10.0)

    def test_scene(self):
        feats = []
        for i in range(4):
            x0, y0 = 403500 + 200 * i, 303600 + 150 * i
            ring = [[x0, y0], [x0 + 12, y0], [x0 + 12, y0 + 9], [x0, y0 + 9], [x0, y0]]
            feats.append({"type": "Feature", "properties": {"id": i, "height": 7 + i},
                          "geometry": {"type": "Polygon", "coordinates": [ring]}})
        fp, out = tmp("clip_houses.geojson"), tmp("clip_scene.ply")
        with open(fp, "w") as f:
            json.dump({"type": "FeatureCollection", "features": feats}, f)
        rc, _, err = run("tbld-scene", "--contours", CLIP, "--bounds", self.BOUNDS, "--footprints", fp,
                         "--footprints-crs", "EPSG:27700", "-o", out)
        self.assertEqual(rc, 0, err)
        self.assertIn("4 footprints", err)
        self.shell(out)
        self.assertEqual({f["label"] for f in plyfile.read(out)[1]}, {1, 2, 3})


class BadContours(unittest.TestCase):
    def fails(self, name, content, expect, *args):
        src, out = tmp(name), tmp(name + ".ply")
        with open(src, "wb") as f:
            f.write(content)
        rc, _, err = run("tbld-terrain", "--contours", src, "-o", out, *args)
        self.assertEqual(rc, 2, err)
        self.assertIn(os.path.basename(src), err)
        self.assertRegex(err, expect)
        self.assertFalse(os.path.exists(out))
        self.assertEqual([f for f in os.listdir(TMP) if f.startswith("tc_" + name + ".ply")], [])

    def test_bad_files(self):
        square = b"polyline 4 %d closed\n0 0 0\n10 0 0\n10 10 0\n0 10 0\n"
        self.fails("empty.dxf", b"", "empty or not a DXF")
        self.fails("trunc.dxf", b"  0\nSECTION\n  2\nENTITIES\n  0\nLWPOLYLINE\n 90\n2\n 10\n0\n 20\n", "truncated")
        self.fails("binary.dxf", b"AutoCAD Binary DXF\r\n\x1a\x00", "binary DXF is not supported")
        self.fails("text.dxf", b"  0\nSECTION\n  2\nENTITIES\n  0\nTEXT\n  1\nx\n  0\nENDSEC\n  0\nEOF\n",
                   "no contour entity .* entities seen: TEXT")
        self.fails("nan.txt", b"0 0 10\nnan 1 10\n", "line 2: a coordinate is not a finite number")
        self.fails("cross.txt", b"0 0 10\n10 10 10\n\n0 10 20\n10 0 20\n", r"contours 0 \(elevation 10\) and 1 "
                   r"\(elevation 20\) cross at \(5, 5\)")
        self.fails("single.txt", square % 100, "two levels")
        self.fails("level.txt", square % 100 + b"polyline 3 100 closed\n2 2 0\n4 2 0\n3 4 0\n", "two levels")
        self.fails("outside.txt", square % 100 + b"polyline 3 110 closed\n2 2 0\n4 2 0\n3 4 0\n",
                   "outside the boundary", "--bounds", "1,1,20,20")
        rc, _, err = run("tbld-terrain", "--contours", tmp("absent.dxf"), "-o", tmp("absent.ply"))
        self.assertEqual(rc, 2)
        self.assertIn("cannot open", err)
        rc, _, err = run("tbld-terrain", "--contours", "x.dxf", "--grid", "y.asc", "-o", tmp("both.ply"))
        self.assertEqual(rc, 2)


if __name__ == "__main__":
    unittest.main()
