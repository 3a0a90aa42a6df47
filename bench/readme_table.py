#!/usr/bin/env python3
"""Writes README.md's performance table from the last benchmark outputs.

Reads bench/results/engine_benchmark.txt (engine_benchmark.py: IsoKD beside the VTK, GPU-mapper,
flying-edges and Embree anchors, one run), bench/results/packet_anchor.json (packet_anchor.py:
IsoKD against Embree's 16-wide packets per volume and thread count) and
bench/results/shadow_anchor.json (shadow_anchor.py: the same with shadow and ambient-occlusion
rays) and replaces the lines between the README's performance-table markers. Run after any of
them.
"""
import argparse
import json
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BEGIN, END = "<!-- performance-table: begin (bench/readme_table.py) -->", "<!-- performance-table: end -->"


def engine_rows(path):
    """(what, per frame, ratio) rows of engine_benchmark.txt's first block, and its heading."""
    with open(path) as f:
        lines = f.read().splitlines()
    heading = lines[0]
    rows = []
    for line in lines[2:]:
        if not line.strip():
            break
        match = re.match(r"(.+?)\s{2,}([\d.]+ ms)\s*([\d.]+x)?\s*$", line)
        if match:
            rows.append((match.group(1).strip(), match.group(2), match.group(3) or ""))
    return heading, rows


def anchor_rows(path):
    with open(path) as f:
        results = json.load(f)
    rows = []
    for r in results:
        for threads in (1, 2):
            isokd, embree = r["isokd%d" % threads], r["embree%d" % threads]
            rows.append(("%s %g" % (r["volume"], r["iso"]),
                         "IsoKD / Embree C++ 16-wide packets on the flying-edges mesh, %d thread%s"
                         % (threads, "s" if threads > 1 else ""),
                         "%.1f / %.1f ms" % (1e3 * isokd, 1e3 * embree), "%.2fx" % (isokd / embree)))
    return rows


def shadow_rows(path):
    with open(path) as f:
        results = json.load(f)
    rows = []
    for r in results:
        for threads in (1, 2):
            for isokd, embree, what in (("shadows", "shadow", "+ shadows"), ("ao", "ao", "+ AO %d" % r["ao"])):
                a, b = r["isokd_%s_%d" % (isokd, threads)], r["embree_%s_%d" % (embree, threads)]
                rows.append(("%s %g" % (r["volume"], r["iso"]),
                             "IsoKD / Embree %s, %d thread%s" % (what, threads, "s" if threads > 1 else ""),
                             "%.1f / %.1f ms" % (1e3 * a, 1e3 * b), "%.2fx" % (a / b)))
    return rows


def table(results):
    heading, rows = engine_rows(os.path.join(results, "engine_benchmark.txt"))
    lines = ["| volume, iso | what | per frame | relative |", "|---|---|---|---|"]
    volume = "engine 120"
    for what, frame, ratio in rows:
        lines.append("| %s | %s | %s | %s |" % (volume, what, frame, ratio))
    for volume, what, frame, ratio in anchor_rows(os.path.join(results, "packet_anchor.json")):
        lines.append("| %s | %s | %s | %s |" % (volume, what, frame, ratio))
    shadows = os.path.join(results, "shadow_anchor.json")
    if os.path.exists(shadows):
        for volume, what, frame, ratio in shadow_rows(shadows):
            lines.append("| %s | %s | %s | %s |" % (volume, what, frame, ratio))
    lines.append("")
    lines.append("Rows above the Embree pairs: `engine_benchmark.py` (%s); relative = frame / IsoKD's "
                 "2-thread frame. Embree pairs: `packet_anchor.py` and, with shadows and AO, `shadow_anchor.py` (one directional "
                 "light, 8 AO rays of a tenth of the diagonal), relative = IsoKD / Embree." % heading)
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", default=os.path.join(ROOT, "bench", "results"))
    parser.add_argument("--readme", default=os.path.join(ROOT, "README.md"))
    parser.add_argument("--check", action="store_true", help="exit 1 when the README's table is not the generated one")
    args = parser.parse_args()
    with open(args.readme) as f:
        text = f.read()
    if BEGIN not in text or END not in text:
        sys.exit("readme_table.py: %s has no performance-table markers" % args.readme)
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    updated = head + BEGIN + "\n" + "\n".join(table(args.results)) + "\n" + END + tail
    if args.check:
        sys.exit(0 if updated == text else "readme_table.py: README.md's performance table is stale; run bench/readme_table.py")
    with open(args.readme, "w") as f:
        f.write(updated)


if __name__ == "__main__":
    main()
