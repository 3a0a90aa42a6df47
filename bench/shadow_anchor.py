#!/usr/bin/env python3
"""Shadows and ambient occlusion: IsoKD against Embree 3 (C++, 16-wide packets) tracing the same
kinds of secondary rays on the flying-edges mesh.

For engine (iso 120), neghip (40) and headsq (1150) at 1024x1024, 1 and 2 threads, in one run
(interleaved rounds): IsoKD plain / + shadows / + AO 8 / + both (`isokd stats --json`, exact +
midpoint kD-tree, shading), and Embree primary / + shadow / + AO 8 (build/bin/isokd-embree-anchor
--shadow / --ao). One directional light, the same for both; the AO rays are R = a tenth of the
volume's bounding-box diagonal long for both. Prints medians and ratios; writes
bench/results/shadow_anchor.json.
"""
import json
import math
import re

from packet_anchor import CASES, anchor_arguments, extract_mesh, run, write_results

LIGHT = "0.3,0.5,1"
AO = 8


def diagonal(path):
    """The world diagonal of a .vti's bounds (its header's WholeExtent and Spacing)."""
    with open(path, "rb") as f:
        header = f.read(4096).decode("latin-1")
    extent = [int(v) for v in re.search(r'WholeExtent="([^"]+)"', header).group(1).split()]
    spacing = [float(v) for v in re.search(r'Spacing="([^"]+)"', header).group(1).split()]
    return math.sqrt(sum(((extent[2 * a + 1] - extent[2 * a]) * spacing[a]) ** 2 for a in range(3)))


def main():
    args, isokd, embree = anchor_arguments(__doc__, frames=3, rounds=1)
    isokd_modes = {"plain": [], "shadows": ["--shadows", "--light", LIGHT], "ao": ["--ao", str(AO)],
                   "both": ["--shadows", "--light", LIGHT, "--ao", str(AO)]}
    results = []
    for name, iso in CASES:
        data, prefix = extract_mesh(name, iso, args.size)
        radius = 0.1 * diagonal(data)
        embree_modes = {"primary": [], "shadow": ["--shadow", LIGHT], "ao": ["--ao", str(AO), repr(radius)]}
        times = {}
        for _ in range(args.rounds):
            for threads in (1, 2):
                for mode, extra in isokd_modes.items():
                    if mode in ("ao", "both"):
                        extra = extra + ["--ao-radius", repr(radius)]
                    stats = json.loads(run([isokd, "stats", data, "--iso", str(iso), "--camera", prefix + "_camera.json",
                                            "--threads", str(threads), "--repeat", str(args.frames), "--json"] + extra))
                    times.setdefault("isokd_%s_%d" % (mode, threads), []).append(stats["render_seconds"])
                for mode, extra in embree_modes.items():
                    e = json.loads(run([embree, prefix, str(threads), str(args.frames)] + extra))
                    times.setdefault("embree_%s_%d" % (mode, threads), []).append(e["median"])
        median = {key: sorted(v)[len(v) // 2] for key, v in times.items()}
        results.append(dict(volume=name, iso=iso, size=args.size, radius=radius, light=LIGHT, ao=AO, **median))
    print("volume   thr  IsoKD plain  +shadows    +AO 8     +both  | Embree prim  +shadow    +AO 8 "
          "| shadows/Embree  AO/Embree")
    for r in results:
        for t in (1, 2):
            ms = lambda k: 1e3 * r["%s_%d" % (k, t)]  # noqa: E731
            print("%-8s %3d  %8.1f ms %8.1f %8.1f %8.1f  | %8.1f ms %8.1f %8.1f | %10.2fx %10.2fx" % (
                r["volume"], t, ms("isokd_plain"), ms("isokd_shadows"), ms("isokd_ao"), ms("isokd_both"),
                ms("embree_primary"), ms("embree_shadow"), ms("embree_ao"),
                ms("isokd_shadows") / ms("embree_shadow"), ms("isokd_ao") / ms("embree_ao")))
    write_results("shadow_anchor", results)


if __name__ == "__main__":
    main()
