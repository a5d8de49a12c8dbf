"""Seeded random scenes (random_scenes.py) through two builds' tbld-scene: the same exit codes and the same
output bytes, for a change that must not change any mesh (a refactor, a speed-up).

Usage: same_bytes.py FIRST COUNT BIN_A BIN_B [--lib-b DIR] [--tmp DIR] [--jobs N]
--lib-b puts DIR first on LD_LIBRARY_PATH for B (a copy of an older build's bin/ and lib/, whose RUNPATH still
names the build tree). Prints each seed that differs; the exit status is their number (capped at 100).
"""
import argparse
import concurrent.futures
import filecmp
import os
import subprocess
import sys
import tempfile

import random_scenes


def run(binary, args, out, env):
    if os.path.exists(out):
        os.remove(out)
    p = subprocess.run([os.path.join(binary, "tbld-scene")] + args + ["-o", out], capture_output=True, text=True,
                       env=env, timeout=random_scenes.TIMEOUT)
    return p.returncode, os.path.exists(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("first", type=int)
    ap.add_argument("count", type=int)
    ap.add_argument("bin_a")
    ap.add_argument("bin_b")
    ap.add_argument("--lib-b")
    ap.add_argument("--tmp", default=tempfile.gettempdir())
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    a = ap.parse_args()
    root = os.path.join(a.tmp, "tbld_same_bytes")
    os.makedirs(root, exist_ok=True)
    env_a = {k: v for k, v in os.environ.items() if k != "TBLD_THREADS"}
    env_b = dict(env_a)
    if a.lib_b:
        env_b["LD_LIBRARY_PATH"] = a.lib_b + os.pathsep + env_b.get("LD_LIBRARY_PATH", "")

    def one(seed):
        d, args, _ = random_scenes.make(seed, root)
        oa, ob = os.path.join(d, "a.ply"), os.path.join(d, "b.ply")
        ra, wa = run(a.bin_a, args, oa, env_a)
        rb, wb = run(a.bin_b, args, ob, env_b)
        same = ra == rb and wa == wb and (not wa or filecmp.cmp(oa, ob, shallow=False))
        return seed, same, "seed %d: exit %d and %d, %s" % (seed, ra, rb, " ".join(args))

    differ = 0
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        for seed, same, why in ex.map(one, range(a.first, a.first + a.count)):
            if not same:
                differ += 1
                print("DIFFERS " + why, flush=True)
    print("same bytes: %d of %d seeds (%d..%d); files in %s" % (a.count - differ, a.count, a.first,
                                                                 a.first + a.count - 1, root))
    return min(100, differ)


if __name__ == "__main__":
    sys.exit(main())
