"""Tests of the ctypes bindings: loading, arrays in and out, the report, files, errors, lifetimes."""
import gc
import os
import tempfile
import threading
import math
import json
import unittest

import terrabld

try:
    import numpy as np
except ImportError:  # the bindings work on plain lists too
    np = None

CUBE_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
CUBE_T = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4), (1, 2, 6), (1, 6, 5), (2, 3, 7),
          (2, 7, 6), (3, 0, 4), (3, 4, 7)]
TMP = os.environ.get("TBLD_TMPDIR") or tempfile.gettempdir()


class Bindings(unittest.TestCase):
    def cube(self):
        return terrabld.Mesh.from_arrays(CUBE_V, CUBE_T, labels=[4, 4, 3, 3] + [2] * 8, objects=[5] * 12)

    def test_version(self):
        self.assertEqual(terrabld.version(), terrabld.__version__)

    def test_arrays_and_report(self):
        m = self.cube()
        self.assertEqual((m.num_vertices, m.num_triangles), (8, 12))
        self.assertAlmostEqual(m.area, 6.0)
        self.assertEqual(m.bbox, (0, 0, 0, 1, 1, 1))
        r = m.check()
        self.assertTrue(r["valid"] and r["closed"])
        self.assertAlmostEqual(r["signed_volume"], 1.0)
        self.assertEqual(list(m.labels)[:3], [4, 4, 3])
        self.assertEqual(list(m.objects), [5] * 12)
        self.assertEqual(len(m.components()), 1)

    def test_bad_arguments_raise_invalid_argument(self):
        """Every bad argument raises InvalidArgument naming it, before the library reads past an array."""
        t = terrabld.Mesh.from_arrays
        cases = [
            (lambda: t(CUBE_V, CUBE_T, labels=[4, 4]), "labels: 2 values for 12 triangles"),
            (lambda: t(CUBE_V, CUBE_T, labels=[300] * 12), "labels: value 300 at 0 is not an integer in 0..255"),
            (lambda: t(CUBE_V, [[0, 1, 2.5]]), "triangles: value 2.5 at 2 is not an integer"),
            (lambda: t([(0, 0)] * 3, [(0, 1, 2)]), "vertices: "),
            (lambda: t(CUBE_V, CUBE_T, objects=[1] * 11), "objects: 11 values for 12 triangles"),
            (lambda: t([(0, 0, float("nan"))] * 3, [(0, 1, 2)]), "vertices: value nan at 2 is not finite"),
            (lambda: terrabld.extrude_buildings(None, terrain="dem.tif"), "terrain: 'dem.tif' is neither a Grid"),
        ]
        if np is not None:
            cases.append((lambda: t(np.zeros((3, 2)), [(0, 1, 2)]), "vertices: shape (3, 2), want (n, 3)"))
            cases.append((lambda: t(CUBE_V, np.array(CUBE_T, dtype=float) + 0.5), "triangles: value 0.5"))
        for fn, want in cases:
            with self.assertRaises(terrabld.InvalidArgument) as e:
                fn()
            self.assertIn(want, str(e.exception))
        g = terrabld.Grid.from_array([[0.0, 1.0], [2.0, 3.0]])
        with self.assertRaises(terrabld.InvalidArgument) as e:
            terrabld.terrain_from_grid(g, voids="bogus")
        self.assertIn("voids: 'bogus' is none of", str(e.exception))

    def test_materials(self):
        m = self.cube()
        self.assertEqual(list(m.materials), [0] * 12)
        self.assertEqual(m.material_names[:3], ["concrete", "concrete", "metal"])  # base, base, roof defaults
        g = m.with_materials(["brick"] * 6 + [9] * 6)
        self.assertEqual(list(g.materials), [2] * 6 + [9] * 6)
        self.assertEqual(g.material_names[-1], "marble")
        with self.assertRaises(terrabld.InvalidArgument) as e:
            m.with_materials(["brick"] * 11 + ["granite"])
        self.assertIn("materials[11]: 'granite'", str(e.exception))
        with self.assertRaises(terrabld.InvalidArgument):
            m.with_materials([1] * 11)
        path = os.path.join(TMP, "py_mat.ply")
        g.write(path)
        self.assertEqual(list(terrabld.read_mesh(path).materials), list(g.materials))
        h = terrabld.Mesh.from_arrays(CUBE_V, CUBE_T, materials=["glass"] * 12)
        self.assertEqual(set(h.material_names), {"glass"})

    def test_write_sionna(self):
        m = self.cube().translated(500000.25, 6000000.5, 0).with_materials(["marble"] * 12)
        d = os.path.join(TMP, "py_scene")
        terrabld.write_sionna(m, d, group="object", crs="EPSG:32633")
        with open(os.path.join(d, "scene.json")) as f:
            side = __import__("json").load(f)
        self.assertEqual(side["origin"], [500001, 6000001, 0])
        self.assertEqual(side["crs"], "EPSG:32633")
        self.assertEqual([(s["id"], s["faces"]) for s in side["shapes"]], [("mesh-5-marble", 12)])
        part = terrabld.read_mesh(os.path.join(d, "meshes", "mesh-5-marble.ply"))
        self.assertEqual(part.bbox, (-0.75, -0.5, 0, 0.25, 0.5, 1))
        with self.assertRaises(terrabld.InvalidArgument):
            terrabld.write_sionna(m, d, group="building")
        glb = os.path.join(TMP, "py_scene.glb")
        terrabld.write_gltf(m, glb, origin=(500000, 6000000, 0))
        with open(glb, "rb") as f:
            data = f.read()
        self.assertEqual(data[:4], b"glTF")
        self.assertIn(b'"tbld_origin":[500000,6000000,0]', data)

    def test_preview(self):
        png = os.path.join(TMP, "py_preview.png")
        terrabld.preview(self.cube(), png, size=(64, 48), by="label")
        with open(png, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        with self.assertRaises(terrabld.InvalidArgument) as e:
            terrabld.preview(self.cube(), png, size=(8, 8))
        self.assertIn("8 x 8 pixels", str(e.exception))

    def test_edges(self):
        e = terrabld.edges(self.cube(), path=os.path.join(TMP, "py_edges.csv"))
        self.assertEqual(len(e), 12)  # a closed cube: every edge convex, 270 degrees of air
        if np is not None:
            self.assertTrue(np.allclose(e["wedge_deg"], 270))
            self.assertEqual(e["p"].shape, (12, 2, 3))
            self.assertEqual(sorted(set(e["label"].ravel().tolist())), [2, 3, 4])
        with open(os.path.join(TMP, "py_edges.csv")) as f:
            self.assertEqual(len(f.read().splitlines()), 13)
        self.assertEqual(len(terrabld.edges(self.cube(), min_turn_deg=95)), 0)
        with self.assertRaises(terrabld.InvalidArgument):
            terrabld.edges(self.cube(), min_turn_deg=200)

    def test_open_mesh_loop(self):
        m = terrabld.Mesh.from_arrays(CUBE_V, CUBE_T[:2] + CUBE_T[4:])
        loops = m.boundary_loops()
        self.assertEqual(len(loops), 1)
        self.assertEqual(sorted(loops[0]), [4, 5, 6, 7])
        r = m.check()
        self.assertTrue(r["valid"])
        self.assertFalse(r["closed"])

    @unittest.skipIf(np is None, "numpy not installed")
    def test_numpy_in_and_readonly_views_out(self):
        v = np.array(CUBE_V, dtype=np.float32)  # converted to double
        t = np.array(CUBE_T, dtype=np.int64)
        m = terrabld.Mesh.from_arrays(v, t)
        verts = m.vertices
        self.assertEqual(verts.shape, (8, 3))
        self.assertEqual(verts.dtype, np.float64)
        with self.assertRaises(ValueError):
            verts[0, 0] = 5
        # the view outlives the Mesh object and its close()
        m.close()
        del m
        gc.collect()
        self.assertEqual(float(verts[6, 2]), 1.0)

    def test_files_and_errors(self):
        m = self.cube().translated(500000.25, 6000000.5, 0)
        path = os.path.join(TMP, "py_cube.ply")
        m.write(path, float32=True, origin=(500000, 6000000, 0))
        back = terrabld.read_mesh(path)
        self.assertEqual(list(back.labels), list(m.labels))
        self.assertAlmostEqual(back.bbox[0], 500000.25, places=5)
        bad = os.path.join(TMP, "py_bad.off")
        with open(bad, "w") as f:
            f.write("OFF\n3 1 0\n0 0 0\n")
        with self.assertRaises(terrabld.FormatError) as cm:
            terrabld.read_mesh(bad)
        self.assertIn("py_bad.off", str(cm.exception))
        self.assertEqual(cm.exception.code, -4)
        with self.assertRaises(terrabld.FileError):
            terrabld.read_mesh("/nonexistent/x.ply")
        with self.assertRaises(terrabld.InvalidArgument) as cm:
            terrabld.Mesh.from_arrays([(0, 0, 0)], [(0, 0, 3)])
        self.assertIn("triangle 0 uses vertex 3", str(cm.exception))
        with self.assertRaises(terrabld.Unsupported):
            m.write(os.path.join(TMP, "x.unknownext"))
        m.close()
        with self.assertRaises(ValueError):
            m.check()


class TestStructMirrors(unittest.TestCase):
    """Each ctypes mirror of a versioned C struct has the C struct's size, and its version."""

    NOT_MIRRORED = {"check_options"}  # the binding passes NULL: the defaults

    def test_sizes_match_c(self):
        import ctypes
        import re
        import subprocess
        from terrabld import _lib
        exe = os.environ.get("TBLD_STRUCT_SIZES")
        if not exe:
            self.skipTest("TBLD_STRUCT_SIZES (the tbld_struct_sizes program) is not set")
        c = {}
        for line in subprocess.run([exe], check=True, capture_output=True, text=True).stdout.split("\n"):
            if line:
                name, size, version = line.split()
                c[name] = (int(size), int(version))
        self.assertGreaterEqual(len(c), 24)
        mirrors = {re.sub(r"(?<!^)([A-Z])", r"_\1", n).lower(): t for n, t in vars(_lib).items()
                   if isinstance(t, type) and issubclass(t, ctypes.Structure)}
        for name, (size, version) in c.items():
            if name in self.NOT_MIRRORED:
                continue
            with self.subTest(struct=name):
                self.assertIn(name, mirrors, "tbld_%s has no ctypes mirror in terrabld/_lib.py" % name)
                self.assertEqual(ctypes.sizeof(mirrors[name]), size, "sizeof(tbld_%s)" % name)
                self.assertEqual(version, 1, "the binding fills version 1 of tbld_%s" % name)


    def test_binding_checks_sizes_at_load(self):
        import ctypes
        from terrabld import _lib
        _lib.check_struct_sizes(_lib.lib)  # the real mirrors: what import terrabld ran

        class TerrainOptions(ctypes.Structure):  # a mirror out of step: its window and keep_border missing
            _fields_ = _lib.TerrainOptions._fields_[:-2]
        with self.assertRaisesRegex(ImportError, "tbld_terrain_options has 32 bytes, the loaded libterrabld's 72"):
            _lib.check_struct_sizes(_lib.lib, [TerrainOptions])


class TestTerrain(unittest.TestCase):
    def grid(self):
        import numpy as np
        y, x = np.mgrid[0:33, 0:41]
        z = 20 * np.sin(0.2 * x) * np.cos(0.15 * y) + 0.1 * x
        return terrabld.Grid.from_array(z, x0=500000.0, y0=4000000.0, dx=5.0, dy=5.0, north_first=False,
                                        crs="EPSG:32633")

    def test_grid_terrain_and_bound(self):
        g = self.grid()
        self.assertEqual(g.geometry[:2], (41, 33))
        self.assertIn("UTM zone 33N", g.crs)
        self.assertFalse(g.values.flags.writeable)
        full = terrabld.terrain_from_grid(g)
        self.assertEqual(full.num_triangles, 2 * 40 * 32)
        ad = terrabld.terrain_from_grid(g, max_error=0.5)
        self.assertLess(ad.num_triangles, full.num_triangles)
        mx, rms, uncovered = g.deviation(ad)
        self.assertLessEqual(mx, 0.5)
        self.assertEqual(uncovered, 0)
        self.assertTrue(ad.check()["single_border"])

    def test_contours_and_errors(self):
        g = self.grid()
        c = terrabld.slice_mesh(terrabld.terrain_from_grid(g), 5.0)
        self.assertGreater(len(c), 0)
        z, closed, pts = c[0]
        self.assertEqual(pts.shape[1], 3)
        self.assertTrue((pts[:, 2] == z).all())
        path = os.path.join(TMP, "py_contours.txt")
        c.write(path)
        with open(path) as f:
            self.assertEqual(f.readline(), "# libterrabld contours 1\n")
        with self.assertRaises(terrabld.InvalidArgument):
            terrabld.terrain_from_grid(g, max_error=-1)
        with self.assertRaises(terrabld.InvalidArgument):
            terrabld.terrain_from_grid(terrabld.Grid.from_array([[1, 2], [3, 4]], crs="EPSG:4326"))
        with self.assertRaises(terrabld.FileError):
            terrabld.read_grid("/nonexistent/dem.tif")


class TestContours(unittest.TestCase):
    def test_terrain_and_grid_from_contours(self):
        # nested squares (a hill) with a spot height on top: a valid shell, no flat face, the summit the spot
        rings = [(100 + 10 * k, True, [(-h, -h), (h, -h), (h, h), (-h, h)]) for k, h in enumerate((50, 35, 20))]
        c = terrabld.Contours.from_lines(rings, spots=[(1.0, 2.0, 127.0)])
        self.assertEqual(len(c), 3)
        self.assertEqual(c.spots.shape, (1, 3))
        m, rep = terrabld.terrain_from_contours(c, bounds=(-60, -60, 60, 60))
        self.assertEqual(rep["flat_left"], 0)
        self.assertEqual(rep["interval"], 10.0)
        self.assertEqual(rep["spots"], 1)
        r = m.check()
        self.assertTrue(r["valid"] and r["boundary_loops"] == 1)
        self.assertEqual(m.vertices[:, 2].max(), 127.0)
        g, grep = terrabld.contours_to_grid(c, 5.0, method="kriging", bounds=(-60, -60, 60, 60))
        self.assertEqual(g.geometry[:2], (25, 25))
        self.assertEqual(g.num_voids, 0)
        self.assertIn(grep["model"], ("spherical", "exponential", "power"))
        path = os.path.join(TMP, "py_grid.asc")
        g.write(path)
        back = terrabld.read_grid(path)
        self.assertEqual(back.geometry[:2], (25, 25))
        path = os.path.join(TMP, "py_hill.txt")
        c.write(path)
        self.assertEqual(len(terrabld.read_contours(path)), 3)
        with self.assertRaises(terrabld.Error) as e:  # crossing contours
            terrabld.terrain_from_contours(terrabld.Contours.from_lines([(1, False, [(0, 0), (1, 1)]),
                                                                         (2, False, [(0, 1), (1, 0)])]))
        self.assertIn("cross", str(e.exception))
        bad = os.path.join(TMP, "py_bad.dxf")
        with open(bad, "w") as f:
            f.write("not a dxf\n")
        with self.assertRaises(terrabld.FormatError):
            terrabld.read_contours(bad)


class TestBuildings(unittest.TestCase):
    def test_footprints_and_blocks(self):
        fp = terrabld.Footprints.new("EPSG:32633")
        fp.add([[(0, 0), (0, 10), (10, 10), (10, 0)]], height=10, id="a")  # clockwise: repaired
        fp.add([[(10, 0), (20, 0), (20, 10), (10, 10)]], height=6, id="b")
        self.assertEqual(len(fp), 2)
        self.assertEqual(fp.info(0)[:2], ("a", 10.0))
        with self.assertRaises(terrabld.InvalidArgument) as cm:
            fp.add([[(0, 0), (5, 5), (5, 0), (0, 5)]], height=3, id="bow")
        self.assertIn("'bow'", str(cm.exception))
        m = terrabld.extrude_buildings(fp, flat_ground=20)
        r = m.check()
        self.assertTrue(r["valid"] and r["closed"])
        self.assertEqual(r["components"], 1)
        self.assertEqual(set(m.labels.tolist()), {2, 3, 4})

    def test_ustar_and_union(self):
        a = terrabld.Mesh.from_arrays([(x * 2, y * 2, z * 2) for x, y, z in CUBE_V], CUBE_T)
        b = terrabld.Mesh.from_arrays([(x * 2 + 1, y * 2 + 1, z * 2 + 1) for x, y, z in CUBE_V], CUBE_T)
        u, rep = terrabld.ustar(a, b)  # both outsides: the union of two 2 m cubes sharing a 1 m cube
        self.assertAlmostEqual(u.area, 42.0)
        self.assertTrue(u.check()["closed"])
        self.assertEqual(rep["kept_a"], 1)
        both = terrabld.Mesh.from_arrays([(x * 2, y * 2, z * 2) for x, y, z in CUBE_V] +
                                         [(x * 2 + 1, y * 2 + 1, z * 2 + 1) for x, y, z in CUBE_V],
                                         CUBE_T + [(i + 8, j + 8, k + 8) for i, j, k in CUBE_T])
        m, rep = terrabld.solids_union(both)
        self.assertAlmostEqual(m.check()["signed_volume"], 15.0)
        self.assertEqual((rep["solids"], rep["groups"], rep["pieces"]), (2, 1, 1))
        open_cube = terrabld.Mesh.from_arrays(CUBE_V, CUBE_T[:10])  # unfit: wrapped, or left out
        m, rep = terrabld.solids_union(open_cube)
        self.assertEqual((rep["repaired"], rep["left_out"]), (1, 0))
        self.assertTrue(m.check()["valid"] and m.check()["closed"])
        m, rep = terrabld.solids_union(open_cube, skip_invalid=True, repair_alpha=0)
        self.assertEqual((rep["repaired"], rep["left_out"], m.num_triangles), (0, 1, 0))
        # the messages call a solid by the name of its object
        named = terrabld.Mesh.from_arrays(CUBE_V, CUBE_T[:10], objects=[0] * 10)
        with self.assertRaises(terrabld.Error) as e:
            terrabld.solids_union(named, repair_alpha=0, names=["north block"])
        self.assertIn("building 'north block' (solid 0) is not closed", str(e.exception))
        with self.assertRaises(terrabld.InvalidArgument):
            terrabld.solids_union(named, names="north block")
        with self.assertRaises(terrabld.InvalidArgument):
            terrabld.ustar(a, b, keep_a="up")
        sheet = terrabld.Mesh.from_arrays(CUBE_V, CUBE_T[:10])  # a cube without one side
        solid, rep = terrabld.solid_from_mesh(sheet)
        self.assertTrue(solid.check()["closed"])
        self.assertEqual((rep["holes"], rep["closed_holes"]), (1, 1))


class TestHooks(unittest.TestCase):
    """Log, progress and thread count reach Python: by default warnings go to the logging module."""

    def tearDown(self):
        terrabld.set_log()  # back to the defaults
        terrabld.set_progress(None)
        terrabld.set_threads(0)

    def bowtie_file(self):
        path = os.path.join(TMP, "py_bowtie.geojson")
        with open(path, "w") as f:
            json.dump({"type": "FeatureCollection", "features": [
                {"type": "Feature", "properties": {"id": "bow", "height": 5},
                 "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [10, 10], [10, 0], [0, 10], [0, 0]]]}},
                {"type": "Feature", "properties": {"id": "ok", "height": 5},
                 "geometry": {"type": "Polygon", "coordinates": [[[20, 0], [30, 0], [30, 9], [20, 9], [20, 0]]]}}]},
                f)
        return path

    def test_warnings_reach_logging(self):
        # a footprint cut or dropped by skip_invalid is said, not silently lost
        with self.assertLogs("terrabld", "WARNING") as logs:
            fp = terrabld.read_footprints(self.bowtie_file(), crs="EPSG:32633", skip_invalid=True)
        self.assertTrue(any("'bow'" in line for line in logs.output), logs.output)
        self.assertGreaterEqual(len(fp), 1)

    def test_log_callback_and_silence(self):
        lines = []
        terrabld.set_log(lambda level, msg: lines.append((level, msg)), level="info")
        terrabld.read_footprints(self.bowtie_file(), crs="EPSG:32633", skip_invalid=True)
        self.assertTrue(any(level == 1 and "'bow'" in msg for level, msg in lines), lines)
        self.assertTrue(any(level == 2 for level, _ in lines), lines)  # info lines too
        terrabld.set_log(None)
        with self.assertRaises(AssertionError):  # nothing reaches logging any more
            with self.assertLogs("terrabld", "DEBUG"):
                terrabld.read_footprints(self.bowtie_file(), crs="EPSG:32633", skip_invalid=True)
        with self.assertRaises(terrabld.InvalidArgument):
            terrabld.set_log(print, level="loud")

    def grid(self):
        xs = [[math.sin(0.3 * i) * math.cos(0.2 * j) * 20 for i in range(60)] for j in range(60)]
        return terrabld.Grid.from_array(xs, x0=0, y0=0, dx=5, dy=5)

    def test_progress_and_cancel(self):
        seen = []
        terrabld.set_progress(lambda f, stage: seen.append((f, stage)))
        terrabld.terrain_from_grid(self.grid(), max_error=0.5)
        stages = {stage for _, stage in seen}
        self.assertIn("terrain", stages)
        fr = [f for f, stage in seen if stage == "terrain"]
        self.assertEqual(fr, sorted(fr))
        self.assertTrue(all(0 <= f <= 1 for f in fr))
        terrabld.set_progress(lambda f, stage: f > 0.3)  # a true value cancels
        with self.assertRaises(terrabld.Canceled):
            terrabld.terrain_from_grid(self.grid(), max_error=0.5)

        def boom(f, stage):
            raise KeyError("stop here")
        terrabld.set_progress(boom)  # an exception cancels and is raised by the call
        with self.assertRaises(KeyError):
            terrabld.terrain_from_grid(self.grid(), max_error=0.5)
        terrabld.set_progress(None)
        self.assertGreater(terrabld.terrain_from_grid(self.grid(), max_error=0.5).num_triangles, 0)

    def test_threads(self):
        terrabld.set_threads(1)
        self.assertEqual(terrabld.threads(), 1)
        from terrabld import _ctx
        from terrabld._lib import lib
        self.assertEqual(lib.tbld_context_threads(_ctx()), 1)
        done = []  # another thread's context gets the setting too
        t = threading.Thread(target=lambda: done.append(lib.tbld_context_threads(_ctx())))
        t.start()
        t.join()
        self.assertEqual(done, [1])
        for bad in (-1, 1.5, "2", True):
            with self.assertRaises(terrabld.InvalidArgument):
                terrabld.set_threads(bad)


class TestReadme(unittest.TestCase):
    def test_readme_example_runs(self):
        """The example of bindings/python/README.md, on the bundled data: a valid scene, written."""
        here = os.path.dirname(os.path.abspath(__file__))
        with open(os.path.join(here, "..", "README.md")) as f:
            code = f.read().split("```python\n")[1].split("```")[0]
        root = os.path.join(here, "..", "..", "..")
        code = code.replace('"examples/data', '"' + os.path.join(root, "examples", "data"))
        code = code.replace('"scene.ply"', repr(os.path.join(TMP, "py_readme.ply")))
        code = code.replace('"scene/"', repr(os.path.join(TMP, "py_readme_scene") + "/"))
        printed = []
        exec(compile(code, "README.md", "exec"), {"print": printed.append})
        self.assertEqual(printed, [True])
        self.assertTrue(os.path.exists(os.path.join(TMP, "py_readme_scene", "scene.xml")))


class TestSimplify(unittest.TestCase):
    def test_tall_box_and_terrain(self):
        box = terrabld.Mesh.from_arrays([(x, y, 12 * z) for x, y, z in CUBE_V], CUBE_T)
        s, rep = terrabld.simplify(box, min_angle=20)
        self.assertTrue(s.check()["closed"])
        self.assertEqual(rep["polygons"], 6)
        self.assertGreaterEqual(rep["min_angle"], 20)
        self.assertEqual(rep["below_min_angle"], 0)
        self.assertGreater(s.num_triangles, 12)
        # a tilted terrain sheet (10 x 10 cells): one TIN polygon, two triangles left
        v = [(x, y, 0.3 * x + 0.1 * y) for y in range(11) for x in range(11)]
        t = [c for y in range(10) for x in range(10) for c in (
            (y * 11 + x, y * 11 + x + 1, y * 11 + x + 12), (y * 11 + x, y * 11 + x + 12, y * 11 + x + 11))]
        sheet = terrabld.Mesh.from_arrays(v, t, labels=[1] * len(t))
        s, rep = terrabld.simplify(sheet, tol=0.01, terrain_tin=True)
        self.assertEqual(rep["heightfields"], 1)
        self.assertLess(rep["faces_out"], 80)  # the border (40 points) stays whole
        self.assertAlmostEqual(s.area, sheet.area)
        with self.assertRaises(terrabld.InvalidArgument):
            terrabld.simplify(sheet, min_angle=50)

    def test_slivers_counted(self):
        # a slab 30 x 10 x 0.3 m: its long sides are 0.57 degree needles, refined away by default (1 degree)
        slab = terrabld.Mesh.from_arrays([(30 * x, 10 * y, 0.3 * z) for x, y, z in CUBE_V], CUBE_T)
        s, rep = terrabld.simplify(slab)
        self.assertEqual((rep["slivers"], rep["slivers_forced"]), (0, 0))
        self.assertEqual(s.check()["slivers"], 0)
        s, rep = terrabld.simplify(slab, min_angle=0)
        self.assertEqual((rep["slivers"], rep["slivers_forced"]), (4, 0))
        self.assertEqual(s.check()["slivers"], 4)


if __name__ == "__main__":
    unittest.main()
