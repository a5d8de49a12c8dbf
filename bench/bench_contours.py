#!/usr/bin/python3
"""Contours -> TIN against the bare CGAL constrained Delaunay of the same points and segments (the same run),
and the Fuji round trip (RMSE and max error of the TIN and of kriging at every sample).
Usage: bench/bench_contours.py BUILD/bin ../shared/data/real [tmpdir]"""
import os
import subprocess
import sys
import tempfile


def main():
    bindir, real = sys.argv[1], sys.argv[2]
    tmp = sys.argv[3] if len(sys.argv) > 3 else tempfile.mkdtemp(prefix="bench_contours_")
    here = os.path.dirname(os.path.abspath(__file__))
    bare = os.path.join(tmp, "cdt_bare")
    if not os.path.exists(bare):  # the anchor: built here, CGAL is header-only
        subprocess.run(["g++", "-O2", "-DNDEBUG", "-std=c++17", "-frounding-math", "-o", bare,
                        os.path.join(here, "cdt_bare.cpp"), "-lgmp"], check=True)
    out = subprocess.run([os.path.join(bindir, "bench_contours"),
                          os.path.join(real, "os-terrain50-sk00-contours", "SK00_contours.dxf"),
                          os.path.join(real, "fuji", "fuji_512x512.asc"), tmp],
                         capture_output=True, text=True, check=True).stdout
    print("| contours | points | triangles | ours (s) | bare CDT (s) | ratio | ours, flat kept (s) | ratio | flat found "
          "| flat left | inserted |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    rt = []
    for line in out.splitlines():
        if line.startswith("TIN "):
            name, pts, tris, secs, keep, found, left, ins, txt, b = line[4:].split("|")
            b = b.split(",")
            p = subprocess.run([bare, txt] + b, capture_output=True, text=True, check=True).stdout.split()
            tb = float(p[3])
            print(f"| {name} | {int(pts):,} | {int(tris):,} | {float(secs):.3f} | {tb:.3f} | "
                  f"{float(secs) / tb:.2f} | {float(keep):.3f} | {float(keep) / tb:.2f} | {int(found):,} | {int(left)} | "
                  f"{int(ins):,} |")
        elif line.startswith("RT "):
            rt.append(line[3:].split("|"))
        elif line.startswith("READ"):
            print(line, file=sys.stderr)
    print()
    print("| round trip | method | RMSE (m) | max (m) | RMSE / interval | uncovered | seconds |")
    print("|---|---|---|---|---|---|---|")
    for dz, method, rmse, mx, rel, unc, secs in rt:
        print(f"| Fuji, {dz} m | {method} | {rmse} | {mx} | {rel} | {unc} | {secs} |")


if __name__ == "__main__":
    main()
