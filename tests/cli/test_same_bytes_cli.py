"""The same bytes on every run and thread count where the corefinement constructs points: the union of the
bundled Frauenkirche's two intersecting parts, four runs on 1 and 2 threads. Built for a release build (ctest
label "scenes"): under the sanitizers the alpha wraps take minutes."""
import os
import shutil
import subprocess
import tempfile
import unittest

from test_buildings_cli import BIN

TMP = os.environ.get("TBLD_TMPDIR") or tempfile.gettempdir()
BUNDLED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "data", "munich")


class SameBytes(unittest.TestCase):
    def test_same_bytes_every_run_and_thread_count(self):
        """The Frauenkirche's two parts intersect: their union's new points used to be rounded from whatever
        interval CGAL had left them, which follows memory order: runs and thread counts wrote other bytes (with
        --repair-alpha 5, a wrap three times cheaper than the default one, 1 and 2 threads differed in most runs)."""
        src = os.path.join(TMP, "ts_threads")
        shutil.rmtree(src, ignore_errors=True)
        os.makedirs(src)
        for name in os.listdir(BUNDLED):
            if name.startswith("Frauenkirche"):
                shutil.copy(os.path.join(BUNDLED, name), src)
        outs = []
        for threads in ("1", "2", "1", "2"):
            out = os.path.join(TMP, "ts_threads_%s.ply" % threads)
            p = subprocess.run([os.path.join(BIN, "tbld-solids"), src, "--parts-sep", "-itu_", "--bottom", "-1",
                                "--repair-alpha", "5", "-q", "-o", out], capture_output=True, text=True,
                               env=dict(os.environ, TBLD_THREADS=threads))
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(out, "rb") as f:
                outs.append(f.read())
        self.assertEqual(outs[1:], outs[:1] * 3)


if __name__ == "__main__":
    unittest.main()
