#!/usr/bin/env python3
"""The source talk's evaluation, reproduced on ../shared/data.

One command regenerates everything under bench/results/:
  /usr/bin/python3 bench/evaluate.py   (after scripts/test.sh built build/bin/isokd; Debian's
                                        python3 has numpy and matplotlib, scripts/setup.sh)

For engine (iso 60, 120, 200), neghip (40, 150) and headsq (500, 1150) and every
{brute force, uniform grid, midpoint kD, SAH kD, hybrid kD} x leaf threshold {4, 8} (macro-cell
size for the grid) x intersection method {exact, neubauer, linear, midpoint}, `isokd stats`
measures nodes, max depth, tree memory, build time, render time at 1024x1024 and the counters
(ray by ray, `--single-rays`: the traversal the talk counts);
`isokd verify` counts missed and wrong hits against the reference. The anchors of
../shared/bench run in the same session. Writes REPORT.md, results.json and PNG plots.
"""
import argparse
import datetime
import json
import os
import platform
import subprocess
import sys

try:
    import numpy as np  # noqa: F401
    import matplotlib  # noqa: F401
except ImportError:
    sys.exit("evaluate: numpy and matplotlib are missing from %s: run it with Debian's /usr/bin/python3 "
             "(python3-numpy, python3-matplotlib)" % sys.executable)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SHARED = os.path.join(os.path.dirname(ROOT), "shared")
sys.path.insert(0, HERE)
import report  # noqa: E402  (bench/report.py: tables and plots)
import engine_benchmark  # noqa: E402  (anchors)

CASES = [("engine", [60, 120, 200]), ("neghip", [40, 150]), ("headsq", [500, 1150])]
METHODS = ["exact", "neubauer", "linear", "midpoint"]
KINDS = ["none", "grid", "midpoint", "sah", "hybrid"]  # accelerator kinds; the last three are kD-trees
THRESHOLDS = [4, 8]


def isokd_json(isokd, args):
    result = subprocess.run([isokd] + args + ["--json"], capture_output=True, text=True)
    if result.returncode not in (0, 2):
        sys.exit("evaluate: isokd %s failed: %s" % (" ".join(args), result.stderr.strip()))
    return json.loads(result.stdout)


def accel_args(kind, threshold):
    if kind == "none":
        return ["--accel", "none"]
    if kind == "grid":
        return ["--accel", "grid", "--grid-cell", str(threshold)]
    return ["--accel", "kdtree", "--split", kind, "--leaf", str(threshold)]


def measure(isokd, data, iso, camera, size, threads, repeat):
    rows = []
    for kind in KINDS:
        for threshold in ([None] if kind == "none" else THRESHOLDS):
            for method in METHODS:
                frames = repeat if method == "exact" else 1
                args = ["stats", "--single-rays", data, "--iso", str(iso), "--size", str(size), "--threads", str(threads),
                        "--method", method, "--camera", camera, "--repeat", str(frames)] + \
                       accel_args(kind, threshold or 4)
                s = isokd_json(isokd, args)
                s.update(kind=kind, threshold=threshold, method=method)
                rows.append(s)
                print("  %-8s thr %-4s %-9s render %7.3f s  accesses %12d" % (
                    kind, threshold, method, s["render_seconds"], s["volume_accesses"]), file=sys.stderr)
    return rows


def verify(isokd, data, iso, rays, threads):
    """Missed / wrong hits per method (kD-tree and grid give identical hits; brute force too)."""
    j = isokd_json(isokd, ["verify", data, "--iso", str(iso), "--rays", str(rays), "--threads", str(threads)])
    return {m: {"rays": j[m]["rays"], "misses": j[m]["kdtree"]["misses"],
                "false_hits": j[m]["kdtree"]["false_hits"], "wrong_distance": j[m]["kdtree"]["wrong_distance"],
                "mismatches": j[m]["mismatches"], "grazing": j[m]["grazing"]} for m in METHODS}


def hybrid_sweep(isokd, camera_of, threads, size):
    rows = []
    for name, iso in [("engine", 120), ("neghip", 40), ("headsq", 1150)]:
        data = os.path.join(SHARED, "data", name + ".vti")
        for ratio in [0.05, 0.1, 0.25, 0.5, 0.75, 1.0]:
            s = isokd_json(isokd, ["stats", "--single-rays", data, "--iso", str(iso), "--size", str(size), "--threads", str(threads),
                                   "--camera", camera_of(name, iso), "--split", "hybrid", "--hybrid-ratio",
                                   str(ratio), "--repeat", "3"])
            s.update(dataset=name, ratio=ratio)
            rows.append(s)
            print("  hybrid %s %g ratio %.2f: render %.3f s, nodes %d" % (name, iso, ratio, s["render_seconds"],
                                                                            s["nodes"]), file=sys.stderr)
    return rows


def cost_sweep(isokd, camera_of, threads, size):
    """The talk's three SAH cost formulas side by side (exact, threshold 4)."""
    rows = []
    for name, iso in [("engine", 120), ("neghip", 40), ("headsq", 1150)]:
        data = os.path.join(SHARED, "data", name + ".vti")
        for cost in ["a", "b", "c"]:
            s = isokd_json(isokd, ["stats", "--single-rays", data, "--iso", str(iso), "--size", str(size), "--threads", str(threads),
                                   "--camera", camera_of(name, iso), "--split", "sah", "--sah-cost", cost,
                                   "--repeat", "3"])
            s.update(dataset=name, cost=cost)
            rows.append(s)
            print("  sah cost %s %s %g: render %.3f s, depth %d" % (cost, name, iso, s["render_seconds"],
                                                                     s["max_depth"]), file=sys.stderr)
    return rows


def method_images(isokd, data, iso, camera, size, out_dir):
    """Renders the four methods; returns the image paths."""
    paths = {}
    for method in METHODS:
        path = os.path.join(out_dir, "methods_%s.png" % method)
        subprocess.run([isokd, "render", data, "--iso", str(iso), "--size", str(size), "--camera", camera,
                        "--method", method, "-o", path], check=True, capture_output=True)
        paths[method] = path
    return paths


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--isokd", default=os.path.join(ROOT, "build", "bin", "isokd"))
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--repeat", type=int, default=3, help="frames per exact-method configuration (median)")
    parser.add_argument("--rays", type=int, default=200000, help="verification rays per dataset and iso-value")
    parser.add_argument("--out", default=os.path.join(HERE, "results"))
    parser.add_argument("--no-anchors", action="store_true")
    parser.add_argument("--no-embree", action="store_true")
    parser.add_argument("--report-only", action="store_true",
                        help="rewrite REPORT.md and the plots from results.json and bench/out/methods_*.png")
    args = parser.parse_args()
    if args.report_only:
        with open(os.path.join(args.out, "results.json")) as f:
            results = json.load(f)
        for case in results["cases"]:
            case["anchors"] = case["anchors"] or None
        images = {m: os.path.join(HERE, "out", "methods_%s.png" % m) for m in METHODS}
        report.write(results, images, args.out)
        return
    for path in [args.isokd, os.path.join(SHARED, "data")]:
        if not os.path.exists(path):
            sys.exit("evaluate: %s not found (build with scripts/test.sh; ../shared beside the project)" % path)
    os.makedirs(args.out, exist_ok=True)
    scratch = os.path.join(HERE, "out")
    os.makedirs(scratch, exist_ok=True)

    # The anchors first: they write the camera files (the view of the extracted mesh, as the
    # anchors' default) that every IsoKD measurement of that dataset and iso-value uses.
    anchors = {}
    for name, isos in CASES:
        for iso in isos:
            prefix = os.path.join(scratch, "%s_%g" % (name, iso))
            data = os.path.join(SHARED, "data", name + ".vti")
            if args.no_anchors:
                anchors[(name, iso)] = None
                continue
            a = engine_benchmark.vtk_anchors(data, iso, args.size, prefix)
            if not args.no_embree and (name, iso) in [("engine", 120), ("neghip", 40)]:
                a["embree"] = engine_benchmark.embree_anchor(prefix)
            anchors[(name, iso)] = a
            print("anchors %s %g: %s" % (name, iso, a), file=sys.stderr)

    def camera_of(name, iso):
        path = os.path.join(scratch, "%s_%g_camera.json" % (name, iso))
        return path if os.path.exists(path) else "30,30"

    results = {"machine": "%s, %d cores, %s" % (platform.processor() or platform.machine(), os.cpu_count(),
                                                 platform.platform()),
               "date": datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M UTC"),
               "size": args.size, "threads": args.threads, "cases": []}
    for name, isos in CASES:
        data = os.path.join(SHARED, "data", name + ".vti")
        for iso in isos:
            print("measuring %s iso %g" % (name, iso), file=sys.stderr)
            case = {"dataset": name, "iso": iso, "camera": camera_of(name, iso),
                    "rows": measure(args.isokd, data, iso, camera_of(name, iso), args.size, args.threads,
                                    args.repeat),
                    "verify": verify(args.isokd, data, iso, args.rays, args.threads),
                    "anchors": anchors[(name, iso)]}
            results["cases"].append(case)
    results["hybrid_sweep"] = hybrid_sweep(args.isokd, camera_of, args.threads, args.size)
    results["cost_sweep"] = cost_sweep(args.isokd, camera_of, args.threads, args.size)
    images = method_images(args.isokd, os.path.join(SHARED, "data", "engine.vti"), 120, camera_of("engine", 120),
                           args.size, scratch)
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(results, f, indent=1, default=str)
    report.write(results, images, args.out)
    print("wrote %s" % os.path.join(args.out, "REPORT.md"), file=sys.stderr)


if __name__ == "__main__":
    main()
