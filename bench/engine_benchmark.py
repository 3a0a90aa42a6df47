#!/usr/bin/env python3
"""Engine benchmark: IsoKD beside the anchors, measured in one run.

Runs, on ../shared/data/engine.vti at iso 120, 1024x1024, the same camera everywhere:
  - the VTK anchors of ../shared/bench/anchors_vtk.py (GPU mapper on llvmpipe; flying edges +
    polygon rendering), which also write the camera file used by the others,
  - the Embree anchor (../shared/bench/anchors_embree.py, one thread, primary rays only) in a
    virtual environment bench/venv created on first use,
  - isokd stats --json (exact + midpoint kD-tree + shading, 2 threads, N frames after the build:
    frame times, tree build time, nodes, memory, counters),
  - the VTK path (bench/vtk_path.py under pvpython: vtkIsoKdTreeFilter -> vtkIsoRayCastMapper ->
    offscreen window), whose frames are also compared with the mapper's own trace time,
and prints one table with IsoKD's figures, the anchors' and the ratios.
"""
import argparse
import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(ROOT), "shared")


def run(command, **kwargs):
    print("$ " + " ".join(command), file=sys.stderr)
    result = subprocess.run(command, capture_output=True, text=True, **kwargs)
    if result.returncode != 0:
        sys.exit("benchmark: %s failed (%d): %s" % (command[0], result.returncode, result.stderr.strip()[-500:]))
    return result.stdout


def vtk_anchors(data, iso, width, prefix):
    out = run(["xvfb-run", "-a", "-s", "-screen 0 1280x1280x24 -noreset", "pvpython",
               os.path.join(SHARED, "bench", "anchors_vtk.py"), data, str(iso), str(width), prefix, "gpu,fe"])
    anchors = {}
    for kind, extract, first, frame in re.findall(
            r"^(\w+)\s+extract ([\d.]+)s first ([\d.]+)s median-frame ([\d.]+)s", out, re.M):
        anchors[kind] = {"frame": float(frame), "extract": float(extract), "first": float(first)}
    return anchors


def embree_anchor(prefix):
    venv = os.path.join(ROOT, "bench", "venv")
    python = os.path.join(venv, "bin", "python")
    if not os.path.exists(python):
        run([sys.executable, "-m", "venv", venv])
        run([python, "-m", "pip", "install", "-q", "embreex", "numpy"])
    out = run([python, os.path.join(SHARED, "bench", "anchors_embree.py"), prefix])
    match = re.search(r"build ([\d.]+)s median-frame ([\d.]+)s.*hit ([\d.]+)", out)
    return {"build": float(match.group(1)), "frame": float(match.group(2)), "hit": float(match.group(3))}


def isokd(isokd_bin, data, iso, camera, frames, threads):
    common = [data, "--iso", str(iso), "--camera", camera, "--threads", str(threads)]
    stats = json.loads(run([isokd_bin, "stats"] + common + ["--json", "--repeat", str(frames)]))
    builds, firsts = [], []
    for _ in range(frames):  # the build is short: take the median of several
        builds.append(json.loads(run([isokd_bin, "stats"] + common + ["--json", "--size", "8"]))["build_seconds"])
        # A new iso-value's first frame: the tree serves any iso-value, the frame computes the
        # iso-value's cell masks as it goes.
        firsts.append(json.loads(run([isokd_bin, "stats"] + common + ["--json", "--repeat", "1"]))["render_seconds"])
    builds.sort()
    firsts.sort()
    return {"frame_min": stats["render_seconds_min"], "frame": stats["render_seconds"],
            "hit": stats["hits"] / stats["rays"], "build": builds[len(builds) // 2],
            "first": firsts[len(firsts) // 2], "stats": stats}


def vtk_path(python_dir, data, iso, camera, threads, frames):
    out = run(["xvfb-run", "-a", "-s", "-screen 0 1280x1280x24 -noreset", "pvpython",
               os.path.join(ROOT, "bench", "vtk_path.py"), python_dir, data, str(iso), camera, str(threads), str(frames)])
    return json.loads(out.strip().splitlines()[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", default=os.path.join(SHARED, "data", "engine.vti"))
    parser.add_argument("--iso", type=float, default=120)
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--frames", type=int, default=9, help="IsoKD frames after the build (median reported)")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--isokd", default=os.path.join(ROOT, "build", "bin", "isokd"))
    parser.add_argument("--python", default=os.path.join(ROOT, "build", "lib", "python3", "dist-packages"),
                        help="the folder holding the isokd Python package (build tree)")
    parser.add_argument("--no-embree", action="store_true", help="skip the Embree anchor (needs pip)")
    args = parser.parse_args()
    if not os.path.exists(args.isokd):
        sys.exit("benchmark: %s not found: build first (scripts/test.sh or scripts/demo.sh)" % args.isokd)
    if not os.path.exists(args.data):
        sys.exit("benchmark: %s not found: the shared data folder must be beside the project" % args.data)
    os.makedirs(os.path.join(ROOT, "bench", "out"), exist_ok=True)
    prefix = os.path.join(ROOT, "bench", "out", "engine")

    anchors = vtk_anchors(args.data, args.iso, args.size, prefix)
    embree = None if args.no_embree else embree_anchor(prefix)
    ours = isokd(args.isokd, args.data, args.iso, prefix + "_camera.json", args.frames, args.threads)
    vtk = vtk_path(args.python, args.data, args.iso, prefix + "_camera.json", args.threads, args.frames)

    s = ours["stats"]
    print("\nEngine, iso %g, %dx%d, camera %s_camera.json, %d threads for IsoKD" % (
        args.iso, args.size, args.size, prefix, args.threads))
    print("%-44s %12s %14s" % ("", "per frame", "IsoKD speed-up"))
    print("%-44s %10.1f ms %14s" % ("IsoKD exact + midpoint kD-tree (median)", 1e3 * ours["frame"], "1.00x"))
    print("%-44s %10.1f ms" % ("IsoKD (min)", 1e3 * ours["frame_min"]))
    for key, label in (("no_msaa", "IsoKD VTK path, window without multisampling"),
                       ("default", "IsoKD VTK path, VTK's default window (MSAA)")):
        print("%-44s %10.1f ms %13.2fx" % (label, 1e3 * vtk[key]["frame"], vtk[key]["frame"] / ours["frame"]))
    rows = [("GPU mapper on llvmpipe", anchors.get("gpu", {}).get("frame")),
            ("FlyingEdges + polygon rendering", anchors.get("fe", {}).get("frame"))]
    if embree:
        rows.append(("Embree on the mesh, 1 thread, no shading", embree["frame"]))
        rows.append(("Embree per thread-pair (frame / 2)", embree["frame"] / 2))
    for name, frame in rows:
        if frame:
            print("%-44s %10.1f ms %13.2fx" % (name, 1e3 * frame, frame / ours["frame"]))
    print("\nmidpoint kD-tree build (median of %d): %.1f ms; nodes %d, max depth %d, %.2f MB (%.0f%% of the volume)" % (
        args.frames, 1e3 * ours["build"], s["nodes"], s["max_depth"], s["tree_bytes"] / 2**20,
        100.0 * s["tree_bytes"] / s["volume_bytes"]))
    if "fe" in anchors:
        fe = anchors["fe"]
        print("flying edges extraction (once per iso-value): %.1f ms" % (1e3 * fe["extract"]))
        print("new iso-value -> first frame (tree already built; median of %d): IsoKD %.1f ms, flying edges extraction "
              "+ first frame %.1f + %.1f ms: %.2f of it" % (args.frames, 1e3 * ours["first"], 1e3 * fe["extract"],
                                                             1e3 * fe["first"], ours["first"] / (fe["extract"] + fe["first"])))
    if embree:
        print("Embree BVH build (once per iso-value, after extraction): %.1f ms" % (1e3 * embree["build"]))
    print("pixels hit: IsoKD %.1f%%%s" % (100 * ours["hit"], ", Embree %.1f%%" % (100 * embree["hit"]) if embree else ""))
    print("counters per frame: intersect calls %d, ray-box tests %d, volume accesses %d" % (
        s["intersect_calls"], s["ray_box_tests"], s["volume_accesses"]))
    for key in ("no_msaa", "default"):
        v = vtk[key]
        print("VTK path (%d samples): window frame %.1f ms = mapper trace %.1f ms + %.1f ms, of which %.1f ms the same "
              "window's empty frame; pixels hit %.1f%%" % (v["multisamples"], 1e3 * v["frame"], 1e3 * v["trace"],
                                                           1e3 * (v["frame"] - v["trace"]), 1e3 * v["empty_window"],
                                                           100 * v["hit"]))
    print("filter build (VTK path): %.1f ms" % (1e3 * vtk["build"]))
    if embree:
        print("IsoKD (%d threads) frame / Embree's 1-thread frame: %.2f" % (args.threads, ours["frame"] / embree["frame"]))
    for key in ("no_msaa", "default"):
        v = vtk[key]
        print("VTK path (%d samples) / Core's frame: %.2fx (over its own trace %.2fx)" % (
            v["multisamples"], v["frame"] / ours["frame"], 1.0 + v["overhead"]))


if __name__ == "__main__":
    main()
