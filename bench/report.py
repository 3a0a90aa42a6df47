"""Tables and plots of the evaluation (bench/evaluate.py): REPORT.md in the talk's layout with
the talk's own figures beside ours, the anchors' ratios, and matplotlib plots."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

KD_KINDS = ["midpoint", "sah", "hybrid"]
LABEL = {"none": "brute force", "grid": "uniform grid", "midpoint": "midpoint kD", "sah": "SAH kD",
         "hybrid": "hybrid kD"}

# The talk's tables (../shared/SEED_NOTES.md, beside the repository): (nodes, depth, build s, render s, intersect calls, ray-box tests,
# volume accesses); neghip iso 10000 / 53000 on its 16-bit scale correspond to 40 / 150 here.
TALK = {
    ("engine", 120, 4, "midpoint"): (1056183, 21, 1.21, 2.49, 195281, 2364250, 41050844),
    ("engine", 120, 4, "sah"): (562161, 130, 14.79, 4.16, 166365, 1966466, 7894580),
    ("engine", 120, 8, "midpoint"): (112359, 18, 0.34, 5.93, 244561, 6554875, 334116520),
    ("engine", 120, 8, "sah"): (427035, 126, 14.23, 4.23, 176210, 2274389, 18520868),
    ("neghip", 40, 4, "midpoint"): (35151, 16, 0.004, 2.97, 238632, 2851231, 68528248),
    ("neghip", 40, 4, "sah"): (31333, 51, 0.4, 4.12, 204067, 2627877, 8711280),
    ("neghip", 40, 8, "midpoint"): (4393, 23, 0.01, 10.18, 276515, 10205981, 753244902),
    ("neghip", 40, 8, "sah"): (23225, 51, 0.38, 4.47, 208623, 3208909, 37134946),
    ("neghip", 150, 4, "midpoint"): (31513, 16, 0.04, 1.81, 99157, 1815862, 38505276),
    ("neghip", 150, 4, "sah"): (8543, 28, 0.34, 2.87, 91435, 2574532, 4513244),
    ("neghip", 150, 8, "midpoint"): (4393, 13, 0.02, 4.83, 117948, 3909951, 330461150),
    ("neghip", 150, 8, "sah"): (7079, 28, 0.34, 3.1, 91799, 2784705, 18306844),
}
TALK_ISO = {("neghip", 40): "10000", ("neghip", 150): "53000", ("engine", 120): "120"}


def row(case, kind, threshold, method="exact"):
    for r in case["rows"]:
        if r["kind"] == kind and r["method"] == method and (kind == "none" or r["threshold"] == threshold):
            return r
    return None


def fmt(n):
    return "{:,}".format(int(n))


def tables(results):
    out = []
    out.append("## Trees (exact intersection)\n")
    out.append("| data, iso | thr | tree | nodes | max depth | tree MB | SAT MB | build s | render s |")
    out.append("|---|---|---|---|---|---|---|---|---|")
    for case in results["cases"]:
        for kind in ["none", "grid"] + KD_KINDS:
            for thr in ([None] if kind == "none" else [4, 8]):
                r = row(case, kind, thr)
                out.append("| %s, %g | %s | %s | %s | %s | %.2f | %.1f | %.3f | %.3f |" % (
                    case["dataset"], case["iso"], thr or "-", LABEL[kind], fmt(r["nodes"]), r["max_depth"],
                    r["tree_bytes"] / 2**20, r["sat_bytes"] / 2**20, r["build_seconds"], r["render_seconds"]))
    out.append("\n## Counters per frame (exact intersection)\n")
    out.append("| data, iso | thr | tree | intersect calls | ray-box tests | volume accesses |")
    out.append("|---|---|---|---|---|---|")
    for case in results["cases"]:
        for kind in ["none", "grid"] + KD_KINDS:
            for thr in ([None] if kind == "none" else [4, 8]):
                r = row(case, kind, thr)
                out.append("| %s, %g | %s | %s | %s | %s | %s |" % (
                    case["dataset"], case["iso"], thr or "-", LABEL[kind], fmt(r["intersect_calls"]),
                    fmt(r["ray_box_tests"]), fmt(r["volume_accesses"])))
    return out


def ratio_table(results):
    out = ["\n## SAH / midpoint kD ratios (ours, and the talk's where it has the case)\n",
           "| data, iso | thr | nodes | max depth | build | render | intersect calls | ray-box tests | volume accesses |",
           "|---|---|---|---|---|---|---|---|---|"]
    keys = ["nodes", "max_depth", "build_seconds", "render_seconds", "intersect_calls", "ray_box_tests",
            "volume_accesses"]
    for case in results["cases"]:
        for thr in [4, 8]:
            kd, sah = row(case, "midpoint", thr), row(case, "sah", thr)
            ours = [sah[k] / kd[k] if kd[k] else float("nan") for k in keys]
            talk = None
            t_kd = TALK.get((case["dataset"], case["iso"], thr, "midpoint"))
            t_sah = TALK.get((case["dataset"], case["iso"], thr, "sah"))
            if t_kd and t_sah:
                talk = [s / k for s, k in zip(t_sah, t_kd)]
            cells = ["%.2f" % o + (" (talk %.2f)" % t if talk else "") for o, t in zip(ours, talk or ours)]
            out.append("| %s, %g | %d | %s |" % (case["dataset"], case["iso"], thr, " | ".join(cells)))
    return out


def talk_comparison(results):
    out = ["\n## Beside the talk's own figures\n",
           "The talk gives no image size, camera or machine; compare the columns between tree kinds.\n",
           "| data, iso (talk's iso) | thr | tree | nodes: ours / talk | depth | build s | render s | "
           "intersect calls | ray-box tests | volume accesses |", "|---|---|---|---|---|---|---|---|---|---|"]
    keys = ["nodes", "max_depth", "build_seconds", "render_seconds", "intersect_calls", "ray_box_tests",
            "volume_accesses"]
    for case in results["cases"]:
        key = (case["dataset"], case["iso"])
        if key not in TALK_ISO:
            continue
        for thr in [4, 8]:
            for kind in ["midpoint", "sah"]:
                r, t = row(case, kind, thr), TALK[(case["dataset"], case["iso"], thr, kind)]
                cells = []
                for k, tv in zip(keys, t):
                    v = r[k]
                    cells.append(("%.3f / %.3g" if "seconds" in k else "%s / %s") % (
                        (v, tv) if "seconds" in k else (fmt(v), fmt(tv))))
                out.append("| %s, %g (%s) | %d | %s | %s |" % (case["dataset"], case["iso"], TALK_ISO[key], thr,
                                                              LABEL[kind], " | ".join(cells)))
    return out


def methods_table(results):
    out = ["\n## Intersection methods (midpoint kD, threshold 4): render time and hits against the reference\n",
           "Missed = the reference hits, the method does not; wrong = off by more than 1e-3 cells; false = a "
           "hit where the reference has none. Brute force, grid and every kD-tree give bit-identical hits "
           "(tests), so these counts hold for all of them.\n",
           "| data, iso | method | render s | intersect calls | rays | missed | false | wrong | mismatches |",
           "|---|---|---|---|---|---|---|---|---|"]
    for case in results["cases"]:
        for m in ["exact", "neubauer", "linear", "midpoint"]:
            r, v = row(case, "midpoint", 4, m), case["verify"][m]
            out.append("| %s, %g | %s | %.3f | %s | %s | %s | %s | %s | %s (%.3f%%) |" % (
                case["dataset"], case["iso"], m, r["render_seconds"], fmt(r["intersect_calls"]), fmt(v["rays"]),
                fmt(v["misses"]), fmt(v["false_hits"]), fmt(v["wrong_distance"]), fmt(v["mismatches"]),
                100.0 * v["mismatches"] / v["rays"]))
    return out


def best_tree(case):
    candidates = [row(case, k, t) for k in KD_KINDS for t in [4, 8]]
    return min(candidates, key=lambda r: r["render_seconds"])


def anchors_table(results):
    out = ["\n## Anchors, measured in the same run (same camera, same image size)\n",
           "| data, iso | IsoKD best tree | IsoKD frame s | GPU mapper (llvmpipe) s | ratio | flying edges + "
           "polygons s | ratio | FE extraction s | Embree 1 thread s | ratio |", "|---|---|---|---|---|---|---|---|---|---|"]
    for case in results["cases"]:
        a = case["anchors"]
        if not a:
            continue
        b = best_tree(case)
        name = "%s thr %d" % (LABEL[b["kind"]], b["threshold"])
        f = b["render_seconds"]
        gpu, fe = a.get("gpu", {}).get("frame"), a.get("fe", {}).get("frame")
        emb = a.get("embree", {}).get("frame") if a.get("embree") else None
        out.append("| %s, %g | %s | %.3f | %s | %s | %s | %s | %s | %s | %s |" % (
            case["dataset"], case["iso"], name, f, "%.3f" % gpu if gpu else "-", "%.1fx" % (gpu / f) if gpu else "-",
            "%.3f" % fe if fe else "-", "%.2fx" % (fe / f) if fe else "-",
            "%.3f" % a["fe"]["extract"] if fe else "-", "%.3f" % emb if emb else "-",
            "%.2fx" % (emb / f) if emb else "-"))
    out.append("\nRatios are anchor time / IsoKD time (above 1: IsoKD is faster). Embree traces primary rays "
               "only (no shading) on one thread against the mesh flying edges extracted; it needs the "
               "extraction and a BVH build for every new iso-value, IsoKD does not.")
    return out


def hybrid_table(results):
    out = ["\n## Hybrid tree: the SA/cells ratio at which it switches to midpoint splits (exact, threshold 4)\n",
           "| data, iso | ratio | nodes | max depth | build s | render s | volume accesses |",
           "|---|---|---|---|---|---|---|"]
    for r in results["hybrid_sweep"]:
        out.append("| %s, %g | %.2f | %s | %d | %.3f | %.3f | %s |" % (
            r["dataset"], r["iso"][0], r["ratio"], fmt(r["nodes"]), r["max_depth"], r["build_seconds"],
            r["render_seconds"], fmt(r["volume_accesses"])))
    return out


def cost_table(results):
    out = ["\n## The talk's three SAH cost formulas (exact, threshold 4)\n",
           "| data, iso | formula | nodes | max depth | build s | render s | ray-box tests | volume accesses |",
           "|---|---|---|---|---|---|---|---|"]
    for r in results.get("cost_sweep", []):
        out.append("| %s, %g | %s | %s | %d | %.3f | %.3f | %s | %s |" % (
            r["dataset"], r["iso"][0], r["cost"], fmt(r["nodes"]), r["max_depth"], r["build_seconds"],
            r["render_seconds"], fmt(r["ray_box_tests"]), fmt(r["volume_accesses"])))
    return out


def plots(results, images, out_dir):
    cases = results["cases"]
    labels = ["%s %g" % (c["dataset"], c["iso"]) for c in cases]
    series = [("none", None), ("grid", 4), ("grid", 8)] + [(k, t) for k in KD_KINDS for t in [4, 8]]
    for key, name, log in [("render_seconds", "render_time.png", False), ("volume_accesses", "volume_accesses.png", True)]:
        fig, ax = plt.subplots(figsize=(12, 5))
        width = 0.8 / len(series)
        for n, (kind, thr) in enumerate(series):
            values = [row(c, kind, thr)[key] for c in cases]
            ax.bar(np.arange(len(cases)) + n * width, values, width,
                   label=LABEL[kind] + ("" if thr is None else " thr %d" % thr))
        ax.set_xticks(np.arange(len(cases)) + 0.4 - width / 2)
        ax.set_xticklabels(labels)
        ax.set_ylabel({"render_seconds": "render time per frame (s), 1024x1024, exact",
                       "volume_accesses": "volume accesses per frame (log)"}[key])
        if log:
            ax.set_yscale("log")
        ax.legend(fontsize=8, ncol=3)
        ax.set_title(results["date"] + ", " + results["machine"][:60])
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, name), dpi=90)
        plt.close(fig)
    # The four methods zoomed onto the window where Linear and Neubauer differ most from Exact
    # (Midpoint differs everywhere: its blocks show in any window).
    pictures = {m: mpimg.imread(p)[..., :3] for m, p in images.items()}
    diff = sum(np.abs(pictures[m] - pictures["exact"]).sum(axis=2) for m in ["linear", "neubauer"])
    window = 96
    integral = np.pad(diff.cumsum(0).cumsum(1), ((1, 0), (1, 0)))
    sums = integral[window:, window:] - integral[:-window, window:] - integral[window:, :-window] + \
        integral[:-window, :-window]
    y, x = np.unravel_index(np.argmax(sums), sums.shape)
    fig, axes = plt.subplots(2, 2, figsize=(8, 8))
    for ax, m in zip(axes.flat, ["exact", "neubauer", "linear", "midpoint"]):
        ax.imshow(pictures[m][y:y + window, x:x + window], interpolation="nearest")
        ax.set_title(m)
        ax.axis("off")
    fig.suptitle("engine iso 120, %dx%d crop at (%d, %d) of 1024x1024" % (window, window, x, y))
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "methods_zoom.png"), dpi=90)
    plt.close(fig)


def write(results, images, out_dir, explanation=""):
    lines = ["# IsoKD evaluation: the source talk's tables on ../shared/data\n",
             "Generated by `python3 bench/evaluate.py` on %s; machine: %s. Image %dx%d, %d OpenMP threads, "
             "camera of `../shared/bench/anchors_vtk.py` for each dataset and iso-value (ResetCamera on the "
             "extracted mesh, Elevation 30, Azimuth 30); render times are medians of the frames measured "
             "after the build (3 for exact, 1 for the other methods)." % (
                 results["date"], results["machine"], results["size"], results["size"], results["threads"]), ""]
    lines += tables(results) + ratio_table(results) + talk_comparison(results) + methods_table(results)
    lines += anchors_table(results) + hybrid_table(results) + cost_table(results)
    lines += ["\n## Plots\n", "![render time](render_time.png)\n", "![volume accesses](volume_accesses.png)\n",
              "![methods](methods_zoom.png)\n"]
    notes = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results", "DISCUSSION.md")
    if os.path.exists(notes):
        lines += ["\n" + open(notes).read()]
    plots(results, images, out_dir)
    with open(os.path.join(out_dir, "REPORT.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
