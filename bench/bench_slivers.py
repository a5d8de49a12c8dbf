#!/usr/bin/python3
"""bench_slivers: the simplified output of two or more tbld-scene builds on the same seeded random scenes
(tests/scenes/random_scenes.py): per build, the triangles, the slivers below 1 degree the input does not force
and those it forces (from the simplify summary line), and how many runs have unforced ones; then the seeds where
the first and the last build differ in unforced slivers. Only scenes every build simplified count (the others
are named). No assertion: for comparing refinement variants, not for CI.

Usage: bench/bench_slivers.py FIRST COUNT BIN_DIR BIN_DIR... [--jobs N] [--tmp DIR]
BIN_DIR: a folder with a tbld-scene (a build's bin/, or a script that sets options and runs one).
"""
import argparse
import concurrent.futures
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "scenes"))
import random_scenes  # noqa: E402

def run_one(seed, bins, root):
    """Per build: (triangles, unforced, forced), or None when it did not simplify this scene."""
    d, args, _ = random_scenes.make(seed, root)
    env = dict(os.environ)
    env.pop("TBLD_THREADS", None)
    out = []
    for k, b in enumerate(bins):
        cmd = [os.path.join(b, "tbld-scene")] + args + ["-o", os.path.join(d, "out%d.ply" % k)]
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=random_scenes.TIMEOUT, env=env)
        except subprocess.TimeoutExpired:
            out.append(None)
            continue
        out.append(random_scenes.simplify_counts(p.stderr) if p.returncode == 0 else None)
    return seed, out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("first", type=int)
    ap.add_argument("count", type=int)
    ap.add_argument("bins", nargs="+")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--tmp", default=os.environ.get("TMPDIR", "/tmp"))
    a = ap.parse_args()
    root = os.path.join(a.tmp, "tbld_bench_slivers")
    os.makedirs(root, exist_ok=True)
    totals = [[0, 0, 0, 0] for _ in a.bins]
    differ, skipped = [], []
    seeds = range(a.first, a.first + a.count)
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        for seed, res in ex.map(lambda s: run_one(s, a.bins, root), seeds):
            if any(r is None for r in res):
                if any(r is not None for r in res):  # some builds simplified it, others not
                    skipped.append((seed, [r is not None for r in res]))
                continue
            for t, r in zip(totals, res):
                t[0] += r[0]
                t[1] += r[1]
                t[2] += r[2]
                t[3] += r[1] > 0
            if res[0][1] != res[-1][1]:
                differ.append((seed, res[0], res[-1]))
    print("| build | triangles | slivers not forced | forced | runs with unforced |")
    print("|---|---|---|---|---|")
    for b, t in zip(a.bins, totals):
        print("| %s | %d | %d | %d | %d |" % (b, t[0], t[1], t[2], t[3]))
    for seed, ok in skipped:
        print("seed %d: simplified by %s only" % (seed, ", ".join(b for b, o in zip(a.bins, ok) if o)))
    for seed, x, y in differ:
        print("seed %d: %s -> %s (triangles, not forced, forced)" % (seed, x, y))


if __name__ == "__main__":
    main()
