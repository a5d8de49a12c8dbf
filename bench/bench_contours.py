#!/usr/bin/python3
"""Contours -> TIN against the bare CGAL constrained Delaunay of the same points and segments (the same run),
and the Fuji round trip (RMSE and max error of the TIN and of kriging at every sample).
Usage: bench/bench_contours.py BUILD/bin ../shared/data/real [tmpdir [runs]]"""
import os
import subprocess
import sys
import tempfile


def median(xs):
    return sorted(xs)[len(xs) // 2]


def main():
    bindir, real = sys.argv[1], sys.argv[2]
    tmp = sys.argv[3] if len(sys.argv) > 3 else tempfile.mkdtemp(prefix="bench_contours_")
    runs = int(sys.argv[4]) if len(sys.argv) > 4 else 5
    here = os.path.dirname(os.path.abspath(__file__))
    bare = os.path.join(tmp, "cdt_bare")
    if not os.path.exists(bare):  # the anchor: built here, CGAL is header-only
        subprocess.run(["g++", "-O2", "-DNDEBUG", "-std=c++17", "-frounding-math", "-o", bare,
                        os.path.join(here, "cdt_bare.cpp"), "-lgmp"], check=True)
    cases, ours, keeps, theirs, rt = {}, {}, {}, {}, []
    for k in range(runs):  # ours, then the bare CDT of each case on the same input, alternating
        out = subprocess.run([os.path.join(bindir, "bench_contours"),
                              os.path.join(real, "os-terrain50-sk00-contours", "SK00_contours.dxf"),
                              os.path.join(real, "fuji", "fuji_512x512.asc"), tmp],
                             capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            if line.startswith("TIN "):
                name, pts, tris, secs, keep, found, left, ins, txt, b = line[4:].split("|")
                cases.setdefault(name, (pts, tris, found, left, ins))
                ours.setdefault(name, []).append(float(secs))
                keeps.setdefault(name, []).append(float(keep))
                p = subprocess.run([bare, txt] + b.split(","), capture_output=True, text=True, check=True).stdout.split()
                theirs.setdefault(name, []).append(float(p[3]))
            elif line.startswith("RT ") and k == 0:
                rt.append(line[3:].split("|"))
            elif line.startswith("READ") and k == 0:
                print(line, file=sys.stderr)
    print(f"Medians of {runs} runs, each of ours followed by the bare CDT on the same points and segments.\n")
    print("| contours | points | triangles | ours (s) | bare CDT (s) | ratio | ours, flat kept (s) | ratio | flat found "
          "| flat left | inserted |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, (pts, tris, found, left, ins) in cases.items():
        a, kp, b = median(ours[name]), median(keeps[name]), median(theirs[name])
        print(f"| {name} | {int(pts):,} | {int(tris):,} | {a:.3f} | {b:.3f} | {a / b:.2f} | {kp:.3f} | {kp / b:.2f} | "
              f"{int(found):,} | {int(left)} | {int(ins):,} |")
    print()
    print("| round trip | method | RMSE (m) | max (m) | RMSE / interval | uncovered | seconds |")
    print("|---|---|---|---|---|---|---|")
    for dz, method, rmse, mx, rel, unc, secs in rt:
        print(f"| Fuji, {dz} m | {method} | {rmse} | {mx} | {rel} | {unc} | {secs} |")


if __name__ == "__main__":
    main()
