"""The command-line drivers tbld-check and tbld-convert, and agreement with ../shared/tools/meshcheck."""
import glob
import json
import itertools
import os
import pty
import random
import re
import subprocess
import tempfile
import unittest

BIN = os.environ.get("TBLD_BIN", "build/bin")
DATA = os.environ.get("TBLD_DATA", "tests/data")
SHARED = os.environ.get("TBLD_SHARED", "../shared")
TMP = os.environ.get("TBLD_TMPDIR") or tempfile.gettempdir()


def run(*args):
    p = subprocess.run([os.path.join(BIN, args[0])] + list(args[1:]), capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def data(name):
    return os.path.join(DATA, name)


EXPECTED_DEFECT = {
    "defect_flipped.off": "inconsistent_orientation",
    "defect_duplicate.off": "duplicate_face",
    "defect_tjunction.off": "tjunction",
    "defect_fold.off": "self_intersection",
    "defect_bowtie.off": "nonmanifold_vertex",
    "defect_crossing.off": "self_intersection",
    "defect_nonmanifold_edge.off": "nonmanifold_edge",
    "defect_degenerate.off": "degenerate_face",
}


TOOLS = ["tbld-check", "tbld-convert", "tbld-terrain", "tbld-contour", "tbld-grid", "tbld-buildings", "tbld-ustar",
         "tbld-scene", "tbld-solids", "tbld-simplify", "tbld-preview", "tbld-minimal"]


class EveryTool(unittest.TestCase):
    def test_version_and_help(self):
        """Every driver answers --version ("NAME (libterrabld) X.Y.Z") and --help with exit 0 on stdout."""
        for tool in TOOLS:
            rc, out, err = run(tool, "--version")
            self.assertEqual((rc, err), (0, ""), tool)
            self.assertRegex(out, r"^%s \(libterrabld\) \d+\.\d+\.\d+\n$" % tool)
            rc, out, _ = run(tool, "--help")
            self.assertEqual(rc, 0, tool)
            self.assertIn("usage: %s" % tool, out)
            self.assertIn("-h, --help", out, tool)
            rc, out, _ = run(tool, "-h")
            self.assertEqual((rc, "usage: %s" % tool in out), (0, True), tool)
            for args in (["--bogus"], ["--bogus", "x"], ["--bogus=1"]):
                rc, _, err = run(tool, *args)
                self.assertEqual(rc, 2, (tool, args, err))
                self.assertIn("unknown option '--bogus'", err, (tool, args))

    def test_double_dash_ends_options(self):
        """After "--" every argument is an operand, even one that starts with '-' (a file named -cube.off)."""
        with open(data("cube_closed.off")) as f, open(os.path.join(TMP, "-cube.off"), "w") as g:
            g.write(f.read())
        for args, rc in ((["tbld-check", "-q", "--", "-cube.off"], 0), (["tbld-check", "-q", "-cube.off"], 2),
                         (["tbld-convert", "-q", "-o", "cube2.ply", "--", "-cube.off"], 0),
                         (["tbld-minimal", "--", "-tet.ply"], 0)):
            p = subprocess.run([os.path.abspath(os.path.join(BIN, args[0]))] + args[1:], cwd=TMP, capture_output=True,
                               text=True)
            self.assertEqual(p.returncode, rc, (args, p.stderr))
        self.assertTrue(os.path.exists(os.path.join(TMP, "-tet.ply")))

    def test_objects_and_output_apart(self):
        """-o and --objects naming one file is bad usage (it used to exit 0 with the mesh replaced by the CSV)."""
        out = os.path.join(TMP, "cli_same.ply")
        for tool, args in (("tbld-buildings", ["--footprints", "x.geojson", "--flat-ground", "0"]),
                           ("tbld-solids", [data("cube_closed.off")])):
            rc, _, err = run(tool, *args, "-o", out, "--objects", out)
            self.assertEqual(rc, 2, err)
            self.assertIn("-o and --objects name the same file", err)

    def test_option_equals_value(self):
        """--opt=value is --opt value (GNU style)."""
        a, b = os.path.join(TMP, "cli_eq_a.ply"), os.path.join(TMP, "cli_eq_b.ply")
        self.assertEqual(run("tbld-convert", "-q", data("cube_closed.off"), "-o", a, "--origin", "1,2,3")[0], 0)
        self.assertEqual(run("tbld-convert", "-q", data("cube_closed.off"), "-o", b, "--origin=1,2,3")[0], 0)
        with open(a, "rb") as f, open(b, "rb") as g:
            self.assertEqual(f.read(), g.read())


class TbldCheck(unittest.TestCase):
    def report(self, path, *flags, want_rc=None):
        rc, out, err = run("tbld-check", "-q", *flags, path)
        if want_rc is not None:
            self.assertEqual(rc, want_rc, err)
        return rc, json.loads(out)

    def test_closed_cube_valid_and_closed(self):
        _, r = self.report(data("cube_closed.off"), want_rc=0)
        self.assertTrue(r["valid"])
        self.assertTrue(r["closed"])
        self.assertEqual(r["file"], data("cube_closed.off"))

    def test_open_cube_valid_not_closed(self):
        _, r = self.report(data("cube_open.off"), want_rc=0)
        self.assertTrue(r["valid"])
        self.assertFalse(r["closed"])
        self.assertEqual(r["boundary_loops"], 1)
        rc, _ = self.report(data("cube_open.off"), "--closed")
        self.assertEqual(rc, 1)

    def test_each_defect_exits_1_and_is_named(self):
        for name, kind in EXPECTED_DEFECT.items():
            with self.subTest(name=name):
                _, r = self.report(data(name), want_rc=1)
                self.assertFalse(r["valid"])
                self.assertIn(kind, [d["kind"] for d in r["defects"]])

    def test_usage_and_bad_input(self):
        rc, out, _ = run("tbld-check", "--help")
        self.assertEqual(rc, 0)
        self.assertIn("usage", out)
        rc, _, err = run("tbld-check", "--bogus")
        self.assertEqual(rc, 2)
        self.assertIn("--bogus", err)
        rc, _, err = run("tbld-check", "/nonexistent.ply")
        self.assertEqual(rc, 2)
        self.assertIn("/nonexistent.ply", err)
        self.assertEqual(len(err.strip().splitlines()), 1)
        bad = os.path.join(TMP, "cli_bad.off")
        with open(bad, "w") as f:
            f.write("OFF\n3 1 0\n0 0 0\n1 0 0\n")
        rc, out, err = run("tbld-check", bad)
        self.assertEqual(rc, 2)
        self.assertEqual(out, "")
        self.assertRegex(err, r"cli_bad\.off: the file ends after 2 of 3 vertices")

    def test_weld_default_and_no_weld(self):
        # an STL is welded on read; an OBJ with duplicated corners is welded by tbld-check by default
        path = os.path.join(TMP, "cli_crack.obj")
        with open(path, "w") as f:
            f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 4 5 6\n")
        _, r = self.report(path, want_rc=0)
        self.assertEqual(r["merged_vertices"], 2)
        self.assertTrue(r["single_border"])
        _, r = self.report(path, "--no-weld", want_rc=1)
        self.assertEqual(r["merged_vertices"], 0)


class TbldConvert(unittest.TestCase):
    def test_formats_round_trip(self):
        src = data("cube_closed.off")
        outs = {}
        for ext in ("ply", "obj", "stl", "off", "wrl"):
            out = os.path.join(TMP, "cli_cube." + ext)
            rc, _, err = run("tbld-convert", "-q", src, "-o", out)
            self.assertEqual(rc, 0, err)
            self.assertTrue(os.path.getsize(out) > 0)
            outs[ext] = out
        for ext in ("ply", "obj", "stl", "off"):
            rc, out, _ = run("tbld-check", "-q", outs[ext])
            self.assertEqual(rc, 0)
            r = json.loads(out)
            self.assertTrue(r["closed"], ext)
            self.assertEqual(r["triangles"], 12)
            self.assertAlmostEqual(r["signed_volume"], 1.0, places=12)
        with open(outs["wrl"]) as f:
            self.assertTrue(f.read().startswith("#VRML V2.0 utf8"))
        # stable through a second round: ply -> obj -> ply -> obj is byte-identical at the end
        o1, p2, o2 = (os.path.join(TMP, n) for n in ("cli_r1.obj", "cli_r2.ply", "cli_r2.obj"))
        for a, b in ((outs["ply"], o1), (o1, p2), (p2, o2)):
            self.assertEqual(run("tbld-convert", "-q", a, "-o", b)[0], 0)
        with open(o1) as f1, open(o2) as f2:  # the same but for the name of the MTL beside each
            self.assertEqual(f1.read().replace("cli_r1.mtl", "cli_r2.mtl"), f2.read())
        with open(o1[:-4] + ".mtl") as f1, open(o2[:-4] + ".mtl") as f2:
            self.assertEqual(f1.read(), f2.read())

    def test_origin_is_recorded(self):
        out = os.path.join(TMP, "cli_origin.obj")
        rc, _, err = run("tbld-convert", "-q", data("cube_closed.off"), "-o", out, "--origin", "100,200,0")
        self.assertEqual(rc, 0, err)
        with open(out) as f:
            text = f.read()
        self.assertIn("# tbld_origin 100 200 0", text)
        self.assertIn("v -100 -200 0", text)

    def test_bad_input_leaves_no_output(self):
        out = os.path.join(TMP, "cli_never.ply")
        if os.path.exists(out):
            os.remove(out)
        bad = os.path.join(TMP, "cli_bad2.obj")
        with open(bad, "w") as f:
            f.write("v 0 0 0\nf 1 2 3\n")
        rc, _, err = run("tbld-convert", bad, "-o", out)
        self.assertEqual(rc, 2)
        self.assertIn("cli_bad2.obj: line 2", err)
        self.assertFalse(os.path.exists(out))
        rc, _, err = run("tbld-convert", data("cube_closed.off"), "-o", os.path.join(TMP, "x.unknown"))
        self.assertEqual(rc, 2)
        self.assertIn("unknown output format", err)
        # Only this test's own temporaries: other tests running beside it (ctest -j)
        # write their outputs through temporaries in the same folder.
        mine = ("cli_never.ply.tmp.", "x.unknown.tmp.")
        self.assertFalse(any(n.startswith(mine) for n in os.listdir(TMP)))


def random_soup(seed, path):
    """A seeded triangle soup that stresses the self-intersection test: a grid whose heights are flat, small or
    steep (shared edges, coplanar neighbours), extra faces over nearby grid points (shared vertices, folds,
    crossings), free triangles of their own (some exactly touching), on a quarter-metre lattice, and for odd
    seeds far from the origin (UTM-sized coordinates)."""
    rng = random.Random(seed)
    n, off = rng.randint(4, 12), (350000.0, 5800000.0, 400.0) if seed % 2 else (0.0, 0.0, 0.0)
    mode = rng.choice(["flat", "small", "steep"])
    pts = []
    for j in range(n):
        for i in range(n):
            z = 0 if mode == "flat" else rng.randint(-1, 1) * 0.25 if mode == "small" else rng.randint(-8, 8) * 0.25
            pts.append((i, j, z))
    faces = []
    for j in range(n - 1):
        for i in range(n - 1):
            a, b, c, d = j * n + i, j * n + i + 1, (j + 1) * n + i, (j + 1) * n + i + 1
            faces += [(a, b, d), (a, d, c)] if rng.random() < 0.5 else [(a, b, c), (b, d, c)]
    for _ in range(rng.randint(0, 3 * n)):  # over nearby grid points
        i, j = rng.randrange(n - 2), rng.randrange(n - 2)
        cand = [(j + dj) * n + i + di for dj in range(3) for di in range(3)]
        t = rng.sample(cand, 3)
        faces.append(tuple(t))
    for _ in range(rng.randint(0, n)):  # free triangles, on the lattice
        base = len(pts)
        for _ in range(3):
            pts.append((rng.randint(0, 4 * n) * 0.25, rng.randint(0, 4 * n) * 0.25, rng.randint(-8, 8) * 0.25))
        faces.append((base, base + 1, base + 2))
    with open(path, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(pts), len(faces)))
        for p in pts:
            f.write("%.17g %.17g %.17g\n" % (p[0] + off[0], p[1] + off[1], p[2] + off[2]))
        for t in faces:
            f.write("3 %d %d %d\n" % t)


def meshcheck_path():
    script = os.path.join(SHARED, "tools", "meshcheck", "build.sh")
    if not os.path.exists(script):
        return None
    p = subprocess.run(["sh", script], capture_output=True, text=True)
    return p.stdout.strip() if p.returncode == 0 else None


class AgreesWithMeshcheck(unittest.TestCase):
    """tbld-check and the independent CGAL-based checker give the same verdicts on every test mesh."""

    @classmethod
    def setUpClass(cls):
        cls.meshcheck = meshcheck_path()

    def test_verdicts_agree(self):
        if not self.meshcheck:
            self.skipTest("../shared/tools/meshcheck not available")
        files = sorted(glob.glob(os.path.join(DATA, "*.off")))
        self.assertGreaterEqual(len(files), 10)
        # and real third-party building meshes, broken in many ways (bundled sample of Sionna's Munich)
        files += sorted(glob.glob(os.path.join(DATA, "..", "..", "examples", "data", "munich", "*.ply")))
        for path in files:
            with self.subTest(path=os.path.basename(path)):
                p = subprocess.run([self.meshcheck, path], capture_output=True, text=True)
                theirs = json.loads(re.sub(r"\b(-?inf|nan)\b", "null", p.stdout))
                _, out, _ = run("tbld-check", "-q", path)
                ours = json.loads(out)
                for key in ("valid", "closed", "vertices", "components", "boundary_loops", "boundary_edges",
                            "self_intersections", "nonmanifold_vertices"):
                    self.assertEqual(ours[key], theirs[key], key)
                self.assertAlmostEqual(ours["area"], theirs["area"], places=5)
                for key in ("degenerate_faces", "duplicate_faces", "inconsistent_edges", "nonmanifold_edges"):
                    self.assertEqual(ours[key] > 0, theirs[key] > 0, key)

    def test_random_soups_agree(self):
        """The same count of self-intersecting pairs as meshcheck on seeded random soups (the seed is printed)."""
        if not self.meshcheck:
            self.skipTest("../shared/tools/meshcheck not available")
        hits = 0
        for seed in range(60):
            path = os.path.join(TMP, "soup_%d.off" % seed)
            random_soup(seed, path)
            p = subprocess.run([self.meshcheck, path], capture_output=True, text=True)
            theirs = json.loads(re.sub(r"\b(-?inf|nan)\b", "null", p.stdout))
            _, out, _ = run("tbld-check", "-q", path)
            ours = json.loads(out)
            self.assertEqual(ours["self_intersections"], theirs["self_intersections"], "seed %d (%s)" % (seed, path))
            hits += ours["self_intersections"] > 0
            os.remove(path)
        self.assertGreater(hits, 20)  # the soups do intersect: the test can fail


def on_terminal(*args):
    """Runs a driver with its output streams on a pseudo-terminal; returns its exit code and what it wrote."""
    master, slave = pty.openpty()
    p = subprocess.Popen([os.path.join(BIN, args[0])] + list(args[1:]), stdin=subprocess.DEVNULL, stdout=slave,
                         stderr=slave)
    os.close(slave)
    out = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:  # the child closed the terminal
            break
        if not chunk:
            break
        out += chunk
    os.close(master)
    return p.wait(), out.decode(errors="replace")


BAR = r"\r(\S[^\r\n\[]*?)\s*\[[#.]+\]\s+(\d+)%"


class ProgressBars(unittest.TestCase):
    """tbld-scene draws one bar per stage on a terminal (none for the stages inside another), and none when
    quiet or not on a terminal; its summary ends with the time per stage."""

    def test_one_bar_per_stage(self):
        out = os.path.join(TMP, "bars.ply")
        rc, text = on_terminal("tbld-scene", "--demo", "-o", out)
        self.assertEqual(rc, 0, text[-2000:])
        done = re.findall(r"\r(\S[^\r\n\[]*?)\s*\[#+\] 100% [\d.]+ s\r?\n", text)
        self.assertEqual(done, ["grid", "terrain", "footprints", "buildings", "U*", "simplification", "check",
                                "writing mesh"])
        for stage, marks in itertools.groupby(re.findall(BAR, text), key=lambda m: m[0]):
            pcts = [int(m[1]) for m in marks]
            self.assertEqual(pcts, sorted(pcts), stage)
            self.assertEqual((pcts[0], pcts[-1]), (0, 100), stage)
        self.assertRegex(text, r"time +terrain [\d.]+ s, buildings [\d.]+ s, U\* [\d.]+ s, simplification [\d.]+ s, "
                               r"check [\d.]+ s, writing [\d.]+ s: [\d.]+ s in all")
        rc, text = on_terminal("tbld-scene", "--demo", "-q", "-o", out)
        self.assertEqual((rc, text), (0, ""))
        rc, _, err = run("tbld-scene", "--demo", "-o", out)
        self.assertEqual(rc, 0)
        self.assertNotRegex(err, BAR)
        self.assertIn("s in all", err)
        os.remove(out)


if __name__ == "__main__":
    unittest.main()
