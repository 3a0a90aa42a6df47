#!/usr/bin/env python3
"""Translucent frames (ParaView's default look): IsoKD against Embree continuing past each hit.

For engine (iso 120) at 1024x1024 and opacities 1, 0.8 and 0.5: `isokd stats --opacity A` (exact +
midpoint kD-tree, shading, compositing front to back until alpha passes 0.99) and
build/bin/isokd-embree-anchor --opacity A (rtcIntersect16 again from just past each hit on the
flying-edges mesh, the same alpha rule, no shading), on 1 and 2 threads, interleaved rounds in
one run. Prints medians, IsoKD / Embree and each one's frame relative to its opaque frame;
writes bench/results/translucent_anchor.json. The mesh and camera are extracted as
packet_anchor.py extracts them (bench/out/engine_*).
"""
import json

from packet_anchor import anchor_arguments, extract_mesh, run, write_results

OPACITIES = (1.0, 0.8, 0.5)


def main():
    args, isokd, embree = anchor_arguments(__doc__, frames=5, rounds=3)
    data, prefix = extract_mesh("engine", 120, args.size)
    times = {(o, tool, t): [] for o in OPACITIES for tool in ("isokd", "embree") for t in (1, 2)}
    crossings = {}
    for _ in range(args.rounds):
        for opacity in OPACITIES:
            for threads in (1, 2):
                e = json.loads(run([embree, prefix, str(threads), str(args.frames), "--opacity", str(opacity)]))
                times[(opacity, "embree", threads)].append(e["median"])
                crossings[opacity] = e["crossings"]
                stats = json.loads(run([isokd, "stats", data, "--iso", "120", "--opacity", str(opacity), "--camera",
                                        prefix + "_camera.json", "--threads", str(threads), "--repeat",
                                        str(args.frames), "--json"]))
                times[(opacity, "isokd", threads)].append(stats["render_seconds"])
    median = {key: sorted(v)[len(v) // 2] for key, v in times.items()}
    results = []
    print("%-8s %10s %10s %10s %10s %9s %9s %16s %16s" % ("opacity", "IsoKD 1t", "IsoKD 2t", "Embree 1t", "Embree 2t",
                                                        "1t ratio", "2t ratio", "IsoKD / opaque", "Embree / opaque"))
    for opacity in OPACITIES:
        r = {"opacity": opacity, "embree_crossings": crossings[opacity],
             **{"%s%d" % (tool, t): median[(opacity, tool, t)] for tool in ("isokd", "embree") for t in (1, 2)}}
        results.append(r)
        print("%-8g %8.1f ms %8.1f ms %8.1f ms %8.1f ms %8.2fx %8.2fx %15.2fx %15.2fx" % (
            opacity, 1e3 * r["isokd1"], 1e3 * r["isokd2"], 1e3 * r["embree1"], 1e3 * r["embree2"],
            r["isokd1"] / r["embree1"], r["isokd2"] / r["embree2"],
            r["isokd1"] / median[(1.0, "isokd", 1)], r["embree1"] / median[(1.0, "embree", 1)]))
    print("(ratio = IsoKD frame / Embree frame; x / opaque at 1 thread; engine iso 120, %d^2)" % args.size)
    write_results("translucent_anchor", results)


if __name__ == "__main__":
    main()
