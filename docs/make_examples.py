#!/usr/bin/env python3
"""Runs the examples of docs/cli.md on the bundled data and writes what they print into it, between the
markers <!-- example NAME --> and <!-- /example -->, so that the numbers there are measured, not typed.
--check runs them and fails when a number other than a time differs from the file (a ctest, label docs).
Usage: docs/make_examples.py [--check] [--bin build/bin]"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import textwrap

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
DOC = os.path.join(ROOT, "docs", "cli.md")
OUT = "build/doc-examples"  # relative to the repository, as the commands show it (not a CMake folder: it is emptied)
CT = "examples/data/capetown/"

# name -> the commands, one shell line each, run from the repository's root (BIN stands for the tools)
EXAMPLES = {
    "check": ["BIN/tbld-check tests/data/defect_tjunction.off; echo $?"],
    "terrain-grid": ["BIN/tbld-terrain --grid %s3318CD_clip_utm34s.tif --max-error 1 -o %s/t.ply" % (CT, OUT)],
    "terrain-contours": ["BIN/tbld-terrain --contours examples/data/sk00/sk00_clip.dxf -o %s/c.ply" % OUT],
    "contour": ["BIN/tbld-contour --grid %s3318CD_clip_utm34s.tif --interval 10 -o %s/c10.dxf" % (CT, OUT)],
    "buildings": ["BIN/tbld-buildings --footprints %sfp_proj_z-ue.geojson --footprints-crs EPSG:32734 "
                  "--terrain %s3318CD_clip_utm34s.tif -o %s/b.ply" % (CT, CT, OUT)],
    "ustar": ["BIN/tbld-terrain -q --grid %s3318CD_clip_utm34s.tif -o %s/ct_terrain.ply" % (CT, OUT),
              "BIN/tbld-ustar %s/ct_terrain.ply %s/b.ply -o %s/scene.ply" % (OUT, OUT, OUT)],
    "solids": ["BIN/tbld-solids examples/data/munich --parts-sep -itu_ --bottom -1 -o %s/munich.ply" % OUT],
    "simplify": ["BIN/tbld-scene --demo --no-simplify -q -o %s/shell.ply" % OUT,
                 "BIN/tbld-simplify %s/shell.ply --tol 0.5 -o %s/simple.ply" % (OUT, OUT)],
    "grid": ["BIN/tbld-grid --contours examples/data/sk00/sk00_clip.dxf --cell 50 --method kriging "
             "-o %s/sk00.tif" % OUT],
    "scene": ["BIN/tbld-scene --demo -o %s/scene_demo.ply" % OUT],
}
TIME = re.compile(r"\d+(\.\d+)?( \+ \d+(\.\d+)?)* s\b")


def numbers(text):
    """The transcript without its times and its line breaks: what --check compares."""
    return re.sub(r"\s+", " ", TIME.sub("T s", text))


def wrap(line, width=110):
    """A long line cut at its spaces, or a JSON object (no spaces) after its commas."""
    if not line.startswith("{"):
        return textwrap.wrap(line, width, subsequent_indent="  ", break_on_hyphens=False,
                             break_long_words=False) or [""]
    rows, cur = [], ""
    for part in re.split(r"(?<=,)", line):
        if cur and len(cur) + len(part) > width:
            rows.append(cur)
            cur = " "
        cur += part
    return rows + [cur]


def run(lines, bindir):
    """The transcript: each command after '$ ', then what it printed (stdout and stderr), wrapped."""
    text = []
    for line in lines:
        shown = line.replace("BIN/", "build/bin/")
        p = subprocess.run(line.replace("BIN/", bindir + "/"), shell=True, cwd=ROOT, capture_output=True, text=True)
        if p.returncode not in (0, 1):
            sys.exit("make_examples: '%s' failed (%d): %s" % (shown, p.returncode, p.stderr[-500:]))
        text.append(" \\\n".join(textwrap.wrap("$ " + shown, 106, subsequent_indent="    ",
                                                 break_on_hyphens=False, break_long_words=False)))
        for out in (p.stdout + p.stderr).replace(ROOT + "/", "").splitlines():  # paths as from the root
            text.extend(wrap(out))
    return "\n".join(text)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"))
    a = ap.parse_args()
    bindir = os.path.abspath(a.bin)
    shutil.rmtree(os.path.join(ROOT, OUT), ignore_errors=True)
    os.makedirs(os.path.join(ROOT, OUT))
    with open(DOC) as f:
        doc = f.read()
    stale = []
    for name, lines in EXAMPLES.items():
        pat = re.compile(r"(<!-- example %s -->\n```sh\n)(.*?)(\n```\n<!-- /example -->)" % re.escape(name), re.S)
        m = pat.search(doc)
        if not m:
            sys.exit("make_examples: docs/cli.md has no block for example '%s'" % name)
        now = run(lines, bindir)
        if numbers(now) != numbers(m.group(2)):
            stale.append(name)
        doc = doc[:m.start(2)] + now + doc[m.end(2):]
    shutil.rmtree(os.path.join(ROOT, OUT), ignore_errors=True)
    if a.check:
        if stale:
            sys.exit("make_examples: docs/cli.md is out of date for %s: run docs/make_examples.py" % ", ".join(stale))
        print("make_examples: docs/cli.md is current (%d examples)" % len(EXAMPLES))
        return
    with open(DOC, "w") as f:
        f.write(doc)
    print("make_examples: %d examples written into docs/cli.md (%s changed)" % (len(EXAMPLES), ", ".join(stale) or "none"))


if __name__ == "__main__":
    main()
