"""The grid drivers tbld-terrain and tbld-contour: Fuji, every real DEM, contours on the mesh, bad input."""
import json
import os
import re
import subprocess
import tempfile
import unittest

import plyfile

BIN = os.environ.get("TBLD_BIN", "build/bin")
SHARED = os.environ.get("TBLD_SHARED", "../shared")
TMP = os.environ.get("TBLD_TMPDIR") or tempfile.gettempdir()
REAL = os.path.join(SHARED, "data", "real")
FUJI = os.path.join(REAL, "fuji", "fuji_512x512.asc")
# bundled in the repository (examples/data, NOTICE): tested on a clone without ../shared too
CAPE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "data", "capetown",
                    "3318CD_clip_utm34s.tif")


def run(*args):
    p = subprocess.run([os.path.join(BIN, args[0])] + list(args[1:]), capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def tmp(name):
    path = os.path.join(TMP, "tt_" + name)
    if os.path.exists(path):
        os.remove(path)
    return path


def check(path):
    rc, out, err = run("tbld-check", "-q", path)
    return rc, json.loads(out)


def read_txt_contours(path):
    """The plain text contour format of docs/formats.md: (elevation, closed, [(x, y, z)])."""
    with open(path) as f:
        lines = f.read().splitlines()
    assert lines[0] == "# libterrabld contours 1", lines[0]
    count = int(lines[1].split()[2])
    out, i = [], 2
    for _ in range(count):
        kw, n, z, kind = lines[i].split()
        assert kw == "polyline" and kind in ("open", "closed")
        pts = [tuple(map(float, l.split())) for l in lines[i + 1:i + 1 + int(n)]]
        out.append((float(z), kind == "closed", pts))
        i += 1 + int(n)
    assert i == len(lines)
    return out


def read_asc(path):
    """Heights of an ASC grid as rows (north first) and its header."""
    head, rows = {}, []
    with open(path) as f:
        text = f.read()
    for line in text.splitlines():
        parts = line.split()
        if parts and parts[0][0].isalpha():
            head[parts[0].lower()] = float(parts[1])
        elif parts:
            rows.append([float(v) for v in parts])
    return head, rows


class CapeTownDem(unittest.TestCase):
    """The bundled 25 m NGI DEM clip of Cape Town (GeoTIFF, 110 x 129 samples)."""

    def test_full_resolution_and_adaptive(self):
        full, adaptive = tmp("cape_full.ply"), tmp("cape_1m.ply")
        rc, _, err = run("tbld-terrain", "--grid", CAPE, "-o", full)
        self.assertEqual(rc, 0, err)
        self.assertIn("110 x 129 samples (0 voids)", err)
        rc, r = check(full)
        self.assertEqual(rc, 0)
        self.assertEqual(r["triangles"], 2 * 109 * 128)
        self.assertTrue(r["valid"] and r["single_border"])
        rc, _, err = run("tbld-terrain", "--grid", CAPE, "--max-error", "1", "-o", adaptive)
        self.assertEqual(rc, 0, err)
        m = re.search(r"(\d+) triangles, 1 border loop\(s\), max error ([0-9.e+-]+)", err)
        self.assertIsNotNone(m, err)
        self.assertLessEqual(float(m.group(2)), 1.0)
        rc, r = check(adaptive)
        self.assertTrue(r["valid"] and r["single_border"])
        self.assertEqual(r["triangles"], int(m.group(1)))
        self.assertLess(r["triangles"], 2 * 109 * 128 / 3)

    def test_contours_closed_or_on_border(self):
        full, out = tmp("cape_border.ply"), tmp("cape_10.txt")
        self.assertEqual(run("tbld-terrain", "--grid", CAPE, "-q", "-o", full)[0], 0)
        xs = [v[0] for v in plyfile.read(full)[0]]
        ys = [v[1] for v in plyfile.read(full)[0]]
        rc, _, err = run("tbld-contour", "--grid", CAPE, "--interval", "10", "-o", out)
        self.assertEqual(rc, 0, err)
        lines = read_txt_contours(out)
        self.assertGreater(len(lines), 10)
        for z, closed, pts in lines:
            self.assertEqual(z % 10, 0)
            self.assertTrue(all(p[2] == z for p in pts))
            if not closed:  # an open contour ends on the outer sample lines
                for p in (pts[0], pts[-1]):
                    d = min(abs(p[0] - min(xs)), abs(p[0] - max(xs)), abs(p[1] - min(ys)), abs(p[1] - max(ys)))
                    self.assertLess(d, 1e-6, p)


@unittest.skipUnless(os.path.exists(FUJI), "shared data absent: " + FUJI)
class Fuji(unittest.TestCase):
    def test_full_resolution(self):
        out = tmp("fuji_full.ply")
        rc, _, err = run("tbld-terrain", "--grid", FUJI, "-o", out)
        self.assertEqual(rc, 0, err)
        rc, r = check(out)
        self.assertEqual(rc, 0)
        self.assertEqual(r["triangles"], 2 * 511 * 511)
        self.assertTrue(r["valid"] and r["single_border"])

    def test_adaptive_bound_and_count(self):
        out = tmp("fuji_5m.ply")
        rc, _, err = run("tbld-terrain", "--grid", FUJI, "--max-error", "5", "-o", out)
        self.assertEqual(rc, 0, err)
        m = re.search(r"(\d+) triangles, 1 border loop\(s\), max error ([0-9.e+-]+)", err)
        self.assertIsNotNone(m, err)
        self.assertLessEqual(float(m.group(2)), 5.0)
        self.assertLessEqual(int(m.group(1)), 123966 * 1.01)  # hmm at 5 m, 513 x 513
        rc, r = check(out)
        self.assertEqual(rc, 0)
        self.assertTrue(r["valid"] and r["single_border"])
        self.assertEqual(r["triangles"], int(m.group(1)))

    def test_contours_closed_or_on_border_and_on_the_mesh(self):
        out = tmp("fuji_100.txt")
        rc, _, err = run("tbld-contour", "--grid", FUJI, "--interval", "100", "-o", out)
        self.assertEqual(rc, 0, err)
        lines = read_txt_contours(out)
        head, rows = read_asc(FUJI)
        ny, nx = len(rows), len(rows[0])
        lo, hi = 0.5, nx - 0.5  # sample centres of an xllcorner 0, cellsize 1 grid
        levels = set()
        for z, closed, pts in lines:
            levels.add(z)
            self.assertEqual(z % 100, 0)
            self.assertTrue(all(p[2] == z for p in pts))
            if not closed:
                for p in (pts[0], pts[-1]):
                    self.assertTrue(min(abs(p[0] - lo), abs(p[0] - hi), abs(p[1] - lo), abs(p[1] - hi)) < 1e-9, p)
            # every point on a grid edge of the TIN: one coordinate on a sample line, the height between
            # the two samples it joins
            for x, y, _ in pts[:: max(1, len(pts) // 50)]:
                i, j = x - 0.5, (ny - 0.5) - y  # column, row from the north
                on_col, on_row = abs(i - round(i)) < 1e-9, abs(j - round(j)) < 1e-9
                self.assertTrue(on_col or on_row or abs((i - int(i)) - (j - int(j))) < 1e-9
                                or abs((i - int(i)) + (j - int(j)) - 1) < 1e-9, (x, y))
        zmin = min(min(r) for r in rows)
        zmax = max(max(r) for r in rows)
        self.assertEqual(levels, set(range(100 * (int(zmin) // 100 + 1), int(zmax) + 1, 100)))

    def test_contour_formats(self):
        for ext in ("dxf", "geojson"):
            out = tmp("fuji_500." + ext)
            rc, _, err = run("tbld-contour", "--grid", FUJI, "--interval", "500", "--base", "50", "-o", out)
            self.assertEqual(rc, 0, err)
            with open(out) as f:
                text = f.read()
            if ext == "dxf":
                self.assertEqual(text.count("LWPOLYLINE"), len(re.findall(r"\n38\n", text)))
                self.assertIn("\n38\n550\n", text)
                self.assertTrue(text.endswith("0\nEOF\n"))
            else:
                j = json.loads(text)
                self.assertEqual(j["type"], "FeatureCollection")
                elevs = {f["properties"]["elev"] for f in j["features"]}
                self.assertEqual(elevs, {50.0, 550.0, 1050.0, 1550.0, 2050.0, 2550.0, 3050.0, 3550.0})
                for f in j["features"]:
                    c = f["geometry"]["coordinates"]
                    self.assertEqual(f["properties"]["closed"] == 1, c[0] == c[-1])

    def test_terrain_rgb_png_matches_asc(self):
        png = os.path.join(REAL, "fuji", "fuji.png")
        a, b = tmp("fuji_png.ply"), tmp("fuji_asc.ply")
        self.assertEqual(run("tbld-terrain", "--grid", png, "--terrain-rgb", "-o", a)[0], 0)
        self.assertEqual(run("tbld-terrain", "--grid", FUJI, "-o", b)[0], 0)
        ra, rb = check(a)[1], check(b)[1]
        self.assertEqual(ra["triangles"], rb["triangles"])
        for u, v in zip(ra["bbox"], rb["bbox"]):  # same placement (pixel units) and the same decoded heights
            self.assertAlmostEqual(u, v, places=6)


DEMS = [
    ("fuji/fuji.png", ["--terrain-rgb"], False),
    ("capetown-university-estate/3318CD_clip_utm34s.tif", [], False),
    ("capetown-university-estate/LO19_050M_3318CD.tif", [], False),
    ("bilbao-pnoa/DEM.tif", [], False),
    ("bilbao-pnoa/BDSM.tif", [], False),
    ("goteborg-kronenhuset/DEM_KRbig.tif", [], False),
    ("goteborg-kronenhuset/DSM_KRbig.tif", [], False),
    ("goteborg-kronenhuset/CDSM_KRbig.asc", [], False),
    ("landlab-colorado-asc/SRTMGL3_40.09_-105.56_40.21_-105.44.asc", [], False),
    ("landlab-colorado-asc/west_bijou_gully.asc", [], True),
    ("srtm-mt-rainier-90m/mt_rainier_90m.tif", [], True),
]


@unittest.skipUnless(os.path.isdir(REAL), "shared data absent: " + REAL)
class RealDems(unittest.TestCase):
    def test_every_dem_gives_a_valid_shell(self):
        for name, flags, has_voids in DEMS:
            with self.subTest(dem=name):
                out = tmp(os.path.basename(name) + ".ply")
                rc, _, err = run("tbld-terrain", "--grid", os.path.join(REAL, name), *flags, "-o", out)
                self.assertEqual(rc, 0, err)  # the driver checks validity itself (exit 1 otherwise)
                m = re.search(r"\((\d+) voids\) .* (\d+) border loop\(s\)", err)
                self.assertIsNotNone(m, err)
                voids, loops = int(m.group(1)), int(m.group(2))
                self.assertEqual(voids > 0, has_voids)
                if not has_voids:
                    self.assertEqual(loops, 1)
                else:
                    self.assertGreaterEqual(loops, 1)

    def test_voids_filled_give_one_border(self):
        for name in ("landlab-colorado-asc/west_bijou_gully.asc", "srtm-mt-rainier-90m/mt_rainier_90m.tif"):
            with self.subTest(dem=name):
                out = tmp("filled_" + os.path.basename(name) + ".ply")
                rc, _, err = run("tbld-terrain", "--grid", os.path.join(REAL, name), "--voids", "fill",
                                 "--max-error", "2", "-o", out)
                self.assertEqual(rc, 0, err)
                self.assertIn(" 1 border loop(s)", err)

    def test_degrees_are_never_meshed(self):
        name = os.path.join(REAL, "landlab-colorado-asc/SRTMGL3_40.09_-105.56_40.21_-105.44.asc")
        out_path = tmp("colorado.ply")
        rc, _, err = run("tbld-terrain", "--grid", name, "-o", out_path)
        self.assertEqual(rc, 0, err)
        self.assertIn("look like degrees", err)
        self.assertIn("EPSG:32613", err)
        rc, out = check(out_path)
        self.assertGreater(out["bbox"][0], 400000)  # UTM eastings, not degrees
        rc, _, err = run("tbld-terrain", "--grid", name, "--crs", "EPSG:26913", "-o", tmp("colorado_nad.ply"))
        self.assertEqual(rc, 0, err)


BAD_ASC = {
    "truncated": "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 5 6\n7 8\n",
    "garbage": "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 x 6\n",
    "too_many": "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3 4\n5 6\n",
    "nan": "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 nan\n3 4\n",
    "inf": "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 inf\n3 4\n",
    "all_nodata": "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9\n-9 -9\n-9 -9\n",
    "one_by_one": "ncols 1\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n5\n",
    "negative_cell": "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize -1\n1 2\n3 4\n",
    "no_header": "1 2\n3 4\n",
    "empty": "",
}


class BadInput(unittest.TestCase):
    def test_bad_grids_exit_2_name_the_file_and_write_nothing(self):
        for name, text in BAD_ASC.items():
            with self.subTest(case=name):
                src = tmp("bad_%s.asc" % name)
                with open(src, "w") as f:
                    f.write(text)
                for prog, extra in (("tbld-terrain", []), ("tbld-contour", ["--interval", "1"])):
                    out = tmp("bad_%s_%s.%s" % (name, prog, "ply" if prog == "tbld-terrain" else "dxf"))
                    rc, _, err = run(prog, "--grid", src, *extra, "-o", out)
                    self.assertEqual(rc, 2, err)
                    self.assertEqual(len(err.strip().splitlines()), 1, err)
                    self.assertTrue(src in err or "nodata" in err, err)
                    self.assertFalse(os.path.exists(out))

    def test_unreadable_and_not_a_raster(self):
        rc, _, err = run("tbld-terrain", "--grid", "/nonexistent/dem.tif", "-o", tmp("x.ply"))
        self.assertEqual(rc, 2)
        self.assertIn("/nonexistent/dem.tif: cannot open", err)
        rc, _, err = run("tbld-terrain", "--grid", TMP, "-o", tmp("x.ply"))
        self.assertEqual(rc, 2)
        notes = tmp("notes.tif")
        with open(notes, "w") as f:
            f.write("not a raster\n")
        rc, _, err = run("tbld-terrain", "--grid", notes, "-o", tmp("x.ply"))
        self.assertEqual(rc, 2)
        self.assertIn("not a raster", err)
        self.assertFalse(os.path.exists(tmp("x.ply")))

    def test_bad_flags(self):
        grid = tmp("small.asc")  # a valid grid of its own: only the flags are wrong (no shared data needed)
        with open(grid, "w") as f:
            f.write("ncols 4\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 10\n")
            f.write("1 2 3 4\n2 3 4 5\n3 4 5 6\n")
        rc, _, err = run("tbld-terrain", "--grid", grid, "-o", tmp("y.ply"))
        self.assertEqual(rc, 0, err)
        for args in (["--max-error", "-1"], ["--max-error", "abc"], ["--voids", "maybe"], ["--window", "1,2,3"],
                     ["--band", "0"], ["--max-triangles", "1"], ["-o", tmp("x.xyz")], ["--bogus", "1"]):
            with self.subTest(args=args):
                rc, _, err = run("tbld-terrain", "--grid", grid, "-o", tmp("y.ply"), *args)
                self.assertEqual(rc, 2, err)
        rc, _, _ = run("tbld-contour", "--grid", grid, "--interval", "0", "-o", tmp("y.dxf"))
        self.assertEqual(rc, 2)
        rc, _, err = run("tbld-contour", "--grid", grid, "--interval", "10", "-o", tmp("y.shp"))
        self.assertEqual(rc, 2)
        self.assertIn("unknown contour format", err)
        for prog in ("tbld-terrain", "tbld-contour"):
            rc, out, _ = run(prog, "--help")
            self.assertEqual(rc, 0)
            self.assertIn("--grid FILE", out)


if __name__ == "__main__":
    unittest.main()
