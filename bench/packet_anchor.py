#!/usr/bin/env python3
"""IsoKD against the strongest CPU anchor: Embree 3 from C++ with 16-wide packets.

For engine (iso 120), neghip (40) and headsq (1150) at 1024x1024: extracts the flying-edges mesh
and the camera with ../shared/bench/anchors_vtk.py ("fe" only), traces that mesh with
build/bin/isokd-embree-anchor (rtcIntersect16, coherent, 4x4 tiles) on 1 and 2 threads, and
renders the same view with `isokd render` (exact + midpoint kD-tree, shading) on 1 and 2
threads, the four runs interleaved so machine noise hits all alike. Prints medians and ratios
and writes them to bench/results/packet_anchor.json.
"""
import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(ROOT), "shared")
CASES = [("engine", 120), ("neghip", 40), ("headsq", 1150)]


def run(command):
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit("packet_anchor: %s failed (%d): %s" % (command[0], result.returncode, result.stderr.strip()[-500:]))
    return result.stdout


def anchor_arguments(doc, frames, rounds):
    """The options every anchor script takes, and the paths of isokd and isokd-embree-anchor
    (exits when either is not built)."""
    parser = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--frames", type=int, default=frames, help="frames per run (median reported)")
    parser.add_argument("--rounds", type=int, default=rounds, help="interleaved rounds (median of the runs' medians)")
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    args = parser.parse_args()
    isokd = os.path.join(args.build, "bin", "isokd")
    embree = os.path.join(args.build, "bin", "isokd-embree-anchor")
    for tool in (isokd, embree):
        if not os.path.exists(tool):
            sys.exit("%s: %s not found: build first (scripts/test.sh; libembree-dev)" % (
                os.path.basename(sys.argv[0]), tool))
    return args, isokd, embree


def write_results(name, results):
    """Writes `results` to bench/results/<name>.json (what readme_table.py reads) and says so."""
    path = os.path.join(ROOT, "bench", "results", name + ".json")
    with open(path, "w") as f:
        json.dump(results, f, indent=1)
    print("wrote " + path)


def extract_mesh(name, iso, size):
    """The flying-edges mesh and camera of ../shared/data/<name>.vti at `iso` for size^2 pixels
    (../shared/bench/anchors_vtk.py), as bench/out/<name>_*; returns the volume's path and the prefix."""
    data = os.path.join(SHARED, "data", name + ".vti")
    prefix = os.path.join(ROOT, "bench", "out", name)
    os.makedirs(os.path.dirname(prefix), exist_ok=True)
    run(["xvfb-run", "-a", "-s", "-screen 0 1280x1280x24 -noreset", "pvpython",
         os.path.join(SHARED, "bench", "anchors_vtk.py"), data, str(iso), str(size), prefix, "fe"])
    return data, prefix


def main():
    args, isokd, embree = anchor_arguments(__doc__, frames=7, rounds=3)
    results = []
    for name, iso in CASES:
        data, prefix = extract_mesh(name, iso, args.size)
        times = {key: [] for key in ("embree1", "embree2", "isokd1", "isokd2")}
        build = hit = isokd_hit = None
        for _ in range(args.rounds):
            for threads in (1, 2):
                e = json.loads(run([embree, prefix, str(threads), str(args.frames)]))
                times["embree%d" % threads].append(e["median"])
                build, hit = e["build"], e["hit"]
                stats = json.loads(run([isokd, "stats", data, "--iso", str(iso), "--camera", prefix + "_camera.json",
                                        "--threads", str(threads), "--repeat", str(args.frames), "--json"]))
                times["isokd%d" % threads].append(stats["render_seconds"])
                isokd_hit = stats["hits"] / stats["rays"]
        median = {key: sorted(v)[len(v) // 2] for key, v in times.items()}
        results.append({"volume": name, "iso": iso, "size": args.size, "embree_build": build, "embree_hit": hit,
                        "isokd_hit": isokd_hit, **median})
    print("%-8s %6s %10s %10s %10s %10s %12s %12s" % ("volume", "iso", "IsoKD 1t", "IsoKD 2t", "Embree 1t",
                                                      "Embree 2t", "2t/2t ratio", "1t/1t ratio"))
    for r in results:
        print("%-8s %6g %8.1f ms %8.1f ms %8.1f ms %8.1f ms %11.2fx %11.2fx" % (
            r["volume"], r["iso"], 1e3 * r["isokd1"], 1e3 * r["isokd2"], 1e3 * r["embree1"], 1e3 * r["embree2"],
            r["isokd2"] / r["embree2"], r["isokd1"] / r["embree1"]))
    print("(ratio = IsoKD frame / Embree frame: how many times slower IsoKD is; pixels hit IsoKD vs Embree: %s)" % (
        ", ".join("%s %.1f%%/%.1f%%" % (r["volume"], 100 * r["isokd_hit"], 100 * r["embree_hit"]) for r in results)))
    write_results("packet_anchor", results)


if __name__ == "__main__":
    main()
