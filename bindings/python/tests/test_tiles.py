"""Tests of a region in tiles: the seams bit for bit the same on both sides, the stitched shell valid with one
border, a building on a tile corner, a tile all void, a tile without buildings, a failing tile reported, the
runner on a LocalCluster (python3 -m terrabld.run_tiles), a rerun building only the missing tiles."""
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile
import unittest

import terrabld
from terrabld import tiles

TMP = os.environ.get("TBLD_TMPDIR") or tempfile.gettempdir()
HERE = os.path.dirname(os.path.abspath(__file__))
DEMO = os.path.normpath(os.path.join(HERE, "..", "..", "..", "examples", "data", "capetown"))
DEMO_DEM, DEMO_FP = os.path.join(DEMO, "3318CD_clip_utm34s.tif"), os.path.join(DEMO, "fp_proj_z-ue.geojson")
UTM32N = ('PROJCS["WGS 84 / UTM zone 32N",GEOGCS["WGS 84",DATUM["WGS_1984",SPHEROID["WGS 84",6378137,298.257223563]],'
          'PRIMEM["Greenwich",0],UNIT["degree",0.0174532925199433]],PROJECTION["Transverse_Mercator"],'
          'PARAMETER["latitude_of_origin",0],PARAMETER["central_meridian",9],PARAMETER["scale_factor",0.9996],'
          'PARAMETER["false_easting",500000],PARAMETER["false_northing",0],UNIT["metre",1]]')


def rect(x0, y0, x1, y1, hole=False):
    r = [[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]
    return r[::-1] if hole else r


def synthetic(folder, void=None, seed=None):
    """A 200 x 150 m hill on 1 m cells at (1000, 2000) (void: (x, y) south-west corner of a void north-east of
    it), and footprints: one over the point (1100, 2075), courtyards, overlaps and touches, some across x = 1100;
    with seed, 40 more random rectangles."""
    os.makedirs(folder, exist_ok=True)
    nx, ny = 201, 151
    rows = []
    for j in range(ny - 1, -1, -1):
        r = []
        for i in range(nx):
            z = 100 + 8 * math.sin(i / 23.0) * math.cos(j / 17.0) + 0.05 * i
            if void and i > void[0] and j > void[1]:
                z = -9999
            r.append("%.3f" % z)
        rows.append(" ".join(r))
    dem = os.path.join(folder, "dem.asc")
    with open(dem, "w") as f:
        f.write("ncols %d\nnrows %d\nxllcenter 1000\nyllcenter 2000\ncellsize 1\nNODATA_value -9999\n" % (nx, ny))
        f.write("\n".join(rows) + "\n")
    with open(os.path.join(folder, "dem.prj"), "w") as f:
        f.write(UTM32N)
    feats = []

    def add(rings, h, fid):
        feats.append({"type": "Feature", "properties": {"id": fid, "height": h}, "geometry": {
            "type": "Polygon", "coordinates": [[[1000 + x, 2000 + y] for x, y in r] for r in rings]}})
    add([rect(85.3, 60.2, 115.7, 90.6)], 12, "corner")
    add([rect(40.2, 65.3, 70.4, 85.1), rect(50.1, 70.2, 60.3, 80.4, True)], 9, "court")
    add([rect(92.2, 20.4, 108.3, 40.7)], 15, "crossx")
    add([rect(104.1, 25.3, 120.6, 35.2)], 7, "overlap")
    add([rect(95.3, 100.2, 130.1, 125.9), rect(98.2, 105.3, 103.4, 120.1, True)], 10, "courtyard-on-seam")
    add([rect(20.3, 20.1, 35.2, 33.3)], 6, "alone")
    add([rect(20.3, 33.3, 35.2, 45.8)], 6.05, "touch")
    rnd = random.Random(seed)
    for k in range(40 if seed is not None else 0):
        x, y = rnd.uniform(5, 185), rnd.uniform(5, 135)
        w, d = rnd.uniform(3, 14), rnd.uniform(3, 14)
        if void and x + w > void[0] and y + d > void[1]:
            continue
        add([rect(round(x, 3), round(y, 3), round(x + w, 3), round(y + d, 3))], round(rnd.uniform(3, 30), 2),
            "r%d" % k)
    fp = os.path.join(folder, "fp.geojson")
    with open(fp, "w") as f:
        json.dump({"type": "FeatureCollection", "features": feats,
                   "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32632"}}}, f)
    return dem, fp


def build(dem, fp, size, origin, out, scene=(), fp_crs=None, region=None):
    """Plans and builds every tile in this process; returns (tasks, records)."""
    g = terrabld.read_grid(dem)
    f = terrabld.read_footprints(fp, crs=fp_crs, target_crs=g.crs or None, default_height=3.0)
    ni, nj, plan = tiles.plan(g, size, f, origin=origin, region=region)
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    args = (["--footprints-crs", fp_crs] if fp_crs else []) + list(scene)
    tasks = [tiles.TileTask(t, dem, fp, out, args) for t in plan]
    return tasks, [t.run() for t in tasks]


class Seams(unittest.TestCase):
    def assert_seams_match(self, tasks):
        """Every side two tiles share: the same vertices, bit for bit, in the same order along it."""
        by = {(t.tile.i, t.tile.j): t for t in tasks}
        meshes = {k: terrabld.read_mesh(t.mesh_path) for k, t in by.items()}
        shared = 0
        for (i, j), t in by.items():
            for (di, dj, axis, side) in ((1, 0, 0, 2), (0, 1, 1, 3)):
                n = by.get((i + di, j + dj))
                if not n:
                    continue
                c = t.tile.rect[side]
                self.assertEqual(c, n.tile.rect[side - 2], "the neighbours' side is one double")
                lo, hi = t.tile.rect[1 - axis], t.tile.rect[3 - axis]
                sides = []
                for m in (meshes[(i, j)], meshes[(i + di, j + dj)]):
                    sides.append(sorted((p[1 - axis], p[2], p[axis]) for p in m.vertices
                                        if p[axis] == c and lo <= p[1 - axis] <= hi))
                with self.subTest(tile=(i, j), neighbour=(i + di, j + dj)):
                    self.assertEqual(sides[0], sides[1])
                shared += len(sides[0]) > 2
        return shared

    def stitched(self, tasks):
        mesh, rep = tiles.stitch([t.mesh_path for t in tasks])
        self.assertTrue(rep["valid"], {k: rep[k] for k in ("boundary_loops", "nonmanifold_edges", "tjunctions",
                                                              "self_intersections", "duplicate_faces")})
        return mesh, rep

    def test_building_on_a_tile_corner_and_across_seams(self):
        dem, fp = synthetic(os.path.join(TMP, "tbld_tiles_syn"))
        tasks, recs = build(dem, fp, 100, (1000, 1975), os.path.join(TMP, "tbld_tiles_syn", "out"))
        self.assertEqual([r["status"] for r in recs], ["done"] * 4, [r.get("error") for r in recs])
        for r in recs:
            self.assertTrue(r["check"]["valid"])
            self.assertEqual(r["check"]["border_loops"], 1)
        self.assertEqual(self.assert_seams_match(tasks), 4)
        self.assertTrue(all(t.tile.footprints >= 1 for t in tasks), "the corner building is needed by all four")
        self.assertEqual(sorted(r["footprints"] for r in recs), sorted(t.tile.footprints for t in tasks))
        mesh, rep = self.stitched(tasks)
        self.assertEqual(rep["boundary_loops"], 1)
        # the corner building (footprint 0) is in all four tiles; its roof is one height in all of them
        for t in tasks:
            m = terrabld.read_mesh(t.mesh_path)
            roofs = {round(m.vertices[v][2], 9) for f, tri in enumerate(m.triangles)
                     if m.objects[f] == 0 and m.labels[f] == 3 for v in tri}
            self.assertEqual(len(roofs), 1, t.tile)
        # no wall stands on a seam in the stitched shell: every face there has a neighbour across it
        self.assertEqual(rep["boundary_edges"], len(mesh.boundary_loops()[0]))

    def test_random_footprints_in_3x3_tiles(self):
        for seed in (1, 2):
            with self.subTest(seed=seed):
                dem, fp = synthetic(os.path.join(TMP, "tbld_tiles_rnd%d" % seed), seed=seed)
                tasks, recs = build(dem, fp, 67, (1000, 2000), os.path.join(TMP, "tbld_tiles_rnd%d" % seed, "o"),
                                    ["--skip-outside"])
                bad = [(r["tile"], r.get("error")) for r in recs if r["status"] != "done" or not r["check"]["valid"]]
                self.assertEqual(bad, [], "seed %d (replay: synthetic(..., seed=%d))" % (seed, seed))
                self.assertEqual(self.assert_seams_match(tasks), 12)
                mesh, rep = self.stitched(tasks)
                self.assertEqual(rep["boundary_loops"], 1, "seed %d" % seed)

    def test_adaptive_terrain_seams(self):
        dem, fp = synthetic(os.path.join(TMP, "tbld_tiles_adapt"))
        tasks, recs = build(dem, fp, 100, (1000, 1975), os.path.join(TMP, "tbld_tiles_adapt", "out"),
                            ["--max-error", "0.5"])
        self.assertEqual([r["status"] for r in recs], ["done"] * 4, [r.get("error") for r in recs])
        self.assert_seams_match(tasks)
        mesh, rep = self.stitched(tasks)
        self.assertEqual(rep["boundary_loops"], 1)

    def test_tile_all_void_and_tile_without_buildings(self):
        dem, fp = synthetic(os.path.join(TMP, "tbld_tiles_void"), void=(100.5, 75.5))
        tasks, recs = build(dem, fp, 100, (1000, 1975), os.path.join(TMP, "tbld_tiles_void", "out"), ["--skip-outside"])
        by = {tuple(r["tile"]): r for r in recs}
        self.assertEqual([r["status"] for r in recs], ["done"] * 4, [r.get("error") for r in recs])
        self.assertEqual(by[(1, 1)]["triangles"], 0, "the tile all void is empty")
        self.assertTrue(by[(1, 1)]["check"]["valid"])
        mesh, rep = self.stitched(tasks)
        self.assertEqual(rep["boundary_loops"], 1)
        # 3 x 3: some tile has no building; still valid, its seams match
        tasks, recs = build(dem, fp, 67, (1000, 2000), os.path.join(TMP, "tbld_tiles_void", "o3"), ["--skip-outside"])
        plain = [r for r in recs if r["status"] == "done" and r["triangles"] and
                 not any(o >= 0 for o in terrabld.read_mesh(os.path.join(TMP, "tbld_tiles_void", "o3", r["file"])).objects)]
        self.assertTrue(plain, "a tile without a building")
        self.assert_seams_match(tasks)
        self.stitched(tasks)

    def test_demo_2x2_and_3x3(self):
        g = terrabld.read_grid(DEMO_DEM)
        nx, ny, x0, y0, dx, dy = g.geometry
        region = (x0 + 1150, y0 + 300, x0 + 2150, y0 + 1100)  # around the University Estate's buildings
        for size, n in ((500, 2), (360, 3)):
            with self.subTest(tiles=n):
                tasks, recs = build(DEMO_DEM, DEMO_FP, size, region[:2], os.path.join(TMP, "tbld_tiles_demo%d" % n),
                                    fp_crs="EPSG:32734", region=region)
                self.assertEqual(len(tasks), n * n)
                self.assertEqual([r["status"] for r in recs], ["done"] * n * n, [r.get("error") for r in recs])
                self.assertEqual(self.assert_seams_match(tasks), 2 * n * (n - 1))
                mesh, rep = self.stitched(tasks)
                self.assertEqual(rep["boundary_loops"], 1)
                xs = {t.tile.rect[2] for t in tasks if t.tile.i < n - 1}
                ys = {t.tile.rect[3] for t in tasks if t.tile.j < n - 1}
                for seams, axis in ((xs, 0), (ys, 1)):
                    on_seam = sum(1 for f, tri in enumerate(mesh.triangles) if mesh.labels[f] != 1 and any(
                        mesh.vertices[v][axis] in seams for v in tri))
                    self.assertGreater(on_seam, 0, "buildings cross the seams of axis %d" % axis)

    def test_whole_demo_3x3(self):
        g = terrabld.read_grid(DEMO_DEM)
        nx, ny, x0, y0, dx, dy = g.geometry
        tasks, recs = build(DEMO_DEM, DEMO_FP, 1100, (x0, y0), os.path.join(TMP, "tbld_tiles_demo_whole"),
                            fp_crs="EPSG:32734")
        self.assertEqual(len(tasks), 9)
        self.assertEqual([r["status"] for r in recs], ["done"] * 9, [r.get("error") for r in recs])
        self.assertEqual(self.assert_seams_match(tasks), 12)
        mesh, rep = self.stitched(tasks)
        self.assertEqual(rep["boundary_loops"], 1)

    def test_failed_tile_is_reported(self):
        t = tiles.TileTask(tiles.Tile(0, 0, (0, 0, 10, 10)), os.path.join(TMP, "no-such-dem.tif"), DEMO_FP,
                           os.path.join(TMP, "tbld_tiles_fail"))
        os.makedirs(t.out_dir, exist_ok=True)
        r = t.run()
        self.assertEqual(r["status"], "failed")
        self.assertEqual(r["exit"], 2)
        self.assertIn("no-such-dem.tif", r["error"])
        self.assertIn("--tile", r["command"])
        self.assertFalse(t.done())


class Runner(unittest.TestCase):
    def setUp(self):
        try:
            import distributed  # noqa: F401
        except ImportError:
            self.skipTest("python3-distributed is not installed (scripts/setup-deps installs it)")

    def run_tiles(self, *args):
        env = dict(os.environ)
        return subprocess.run([sys.executable, "-m", "terrabld.run_tiles", *args], capture_output=True, text=True,
                              env=env, timeout=600)

    def test_local_cluster_two_workers_rerun_and_worker_count(self):
        out = os.path.join(TMP, "tbld_run_tiles")
        shutil.rmtree(out, ignore_errors=True)
        p = self.run_tiles("--demo", "--tile-size", "1600", "--workers", "2", "--stitch", "-o", out)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("on a LocalCluster of 2 workers", p.stderr)
        self.assertIn("4/4 tile", p.stderr)
        with open(os.path.join(out, "index.json")) as f:
            index = json.load(f)
        self.assertEqual(len(index["tiles"]), 4)
        for r in index["tiles"]:
            self.assertEqual(r["status"], "done")
            self.assertTrue(r["check"]["valid"])
            self.assertEqual(len(r["bbox"]), 4)
            self.assertGreater(r["peak_rss_mb"], 0)
        self.assertTrue(index["stitched"]["check"]["valid"])
        self.assertEqual(index["stitched"]["check"]["border_loops"], 1)
        with open(os.path.join(out, "stitched.ply"), "rb") as f:
            two = f.read()
        # a rerun builds nothing; without one tile's mesh, that tile only
        p = self.run_tiles("--demo", "--tile-size", "1600", "--workers", "2", "-o", out)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("0 to build", p.stderr)
        os.remove(os.path.join(out, "tile_1_0.ply"))
        p = self.run_tiles("--demo", "--tile-size", "1600", "--workers", "1", "--stitch", "-o", out)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("1 to build", p.stderr)
        with open(os.path.join(out, "stitched.ply"), "rb") as f:
            self.assertEqual(f.read(), two, "the same shell with 1 worker as with 2")

    def test_submitted_to_a_running_scheduler(self):
        from distributed import LocalCluster
        out = os.path.join(TMP, "tbld_run_tiles_scheduler")
        shutil.rmtree(out, ignore_errors=True)
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
            p = self.run_tiles("--demo", "--tile-size", "1600", "--scheduler", cluster.scheduler_address, "--stitch",
                               "-o", out)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("on " + cluster.scheduler_address, p.stderr)
        with open(os.path.join(out, "index.json")) as f:
            self.assertTrue(json.load(f)["stitched"]["check"]["valid"])

    def test_contours_made_into_a_grid_then_tiled(self):
        out = os.path.join(TMP, "tbld_run_tiles_contours")
        shutil.rmtree(out, ignore_errors=True)
        sk00 = os.path.join(DEMO, "..", "sk00", "sk00_clip.dxf")
        p = self.run_tiles("--contours", sk00, "--cell", "25", "--footprints", DEMO_FP, "--footprints-crs",
                           "EPSG:32734", "--skip-outside", "--tile-size", "1000", "--workers", "2", "--stitch", "-o", out)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(os.path.exists(os.path.join(out, "contours_grid.tif")))
        with open(os.path.join(out, "index.json")) as f:
            index = json.load(f)
        self.assertEqual(len(index["tiles"]), 4)
        self.assertEqual(index["stitched"]["check"]["border_loops"], 1)
        self.assertTrue(index["stitched"]["check"]["valid"])

    def test_bad_usage(self):
        p = self.run_tiles("--tile-size", "100", "-o", os.path.join(TMP, "x"))
        self.assertEqual(p.returncode, 2)
        self.assertIn("--dem", p.stderr)


if __name__ == "__main__":
    unittest.main()
