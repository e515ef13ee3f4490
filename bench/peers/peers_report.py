"""peers_report.py - the markdown report and the plot of the peers benchmark
(bench/peers/peers_bench.py), made from its JSON result."""

RERUN = ("meson setup build --buildtype=release && meson compile -C build && "
         "python3 bench/peers/peers_bench.py --oracle build/bench/isocast-bench-oracle")


def _ms(s):
    return "%.1f" % s if s is not None else "-"


def _pct(v):
    return "%.0f" % v if v is not None else "?"


def _mm(summary):
    """min / median of a summary."""
    return "%s / %s" % (_ms(summary["min"]), _ms(summary["median"]))


def _table(head, rows):
    """An aligned markdown table; a header starting with '<' is a left-aligned text column."""
    names = [h.lstrip("<") for h in head]
    cells = [[str(c) for c in r] for r in rows]
    width = [max([len(n)] + [len(r[i]) for r in cells]) for i, n in enumerate(names)]
    left = [h.startswith("<") for h in head]

    def line(vals):
        return "| " + " | ".join(v.ljust(w) if l else v.rjust(w)
                                 for v, w, l in zip(vals, width, left)) + " |"
    sep = "| " + " | ".join("-" * w if l else "-" * (w - 1) + ":" for w, l in zip(width, left)) + " |"
    return "\n".join([line(names), sep] + [line(r) for r in cells]) + "\n"


def _machine(res):
    m = res["machine"]
    emb = m.get("embree") or {}
    tasking = {0: "internal", 1: "TBB", 2: "PPL"}.get(emb.get("tasking_system"), "?")
    return [
        "- machine: %s, %s CPUs, Linux %s; compiler %s" % (m["cpu_model"], m["cpus"], m["kernel"],
                                                          m["compiler"]),
        "- isocast %s at %s; Embree %s (tasking %s, native 8-wide packets: %s); VTK %s; "
        "numpy %s; Python %s" % (m["isocast_version"], m["git_commit"],
                                 emb.get("embree_version", "not built"), tasking,
                                 "yes" if emb.get("native_ray8") else "no", m["vtk"] or "missing",
                                 m["numpy"], m["python"]),
    ]


def _load(res):
    checks = res.get("quiet_checks", [])

    def one(c):
        return "%s %s, others %s%%%s" % (c["time"], " ".join("%.2f" % x for x in c["loadavg"]),
                                         _pct(c.get("others_cpu_pct")),
                                         " (busy: %s)" % ", ".join(c["busy"][:4]) if c["busy"] else "")
    if len(checks) > 4:                                # the first two and the last two
        seen = "%d checks: %s; ...; %s" % (len(checks), "; ".join(one(c) for c in checks[:2]),
                                           "; ".join(one(c) for c in checks[-2:]))
    else:
        seen = "; ".join(one(c) for c in checks)
    return ("- load average (1/5/15 min) before: %s, after: %s; quiet checks (wanted: 1-minute load "
            "below %s and other processes below %s%% of the CPUs over 5 s): %s%s" % (
                " ".join("%.2f" % x for x in res["loadavg_before"]),
                " ".join("%.2f" % x for x in res["loadavg_after"]),
                res["settings"].get("quiet_load"), res["settings"].get("quiet_busy"), seen or "none",
                "" if res.get("quiet", True) else " (**the machine never got quiet**)"))


def _method(res):
    s = res["settings"]
    return [
        "- settings: %dx%d images, %d threads on both routes, "
        "%d timed frames per route and row after one warm-up, views %s (isocast_renderer_set_orbit "
        "60/30 at zoom 1 and 4), Embree build quality %s" % (
            s["image"], s["image"], s["threads"], s["frames"],
            ", ".join(s["views"]), s["embree_quality"]),
        "- interleaved: each round renders an isocast frame (BALANCED), a mesh-route frame, then "
        "isocast FAST and EXACT; ms: wall time of one frame (isocast: render() in the Python "
        "binding; Embree: its tracing threads' start to join), CPU ms: the process's CPU time over "
        "the frame, all threads (CLOCK_PROCESS_CPUTIME_ID)",
        "- same work per pixel: one primary ray per pixel from the eye through the pixel centre, "
        "the first hit, a normal (isocast: central differences of the interpolant; the mesh: "
        "flying edges' gradient normals interpolated at the hit), the diffuse headlight "
        "(ambient 0.1, colour 0.9/0.85/0.75) into RGBA8 plus a depth buffer",
        "- mesh route: vtkFlyingEdges3D (normals on, scalars off; SMP backend STDThread with the "
        "same thread count) -> isocast-peers-embree: Embree 3 triangle BVH, rtcIntersect8 over "
        "4x2-pixel packets (coherent context), 16x16 tiles shared by the threads",
        "- others' CPU %: the share of all CPUs that other processes used during the row's timed "
        "rounds (/proc/stat minus this process and its Embree child); on this shared machine "
        "the wall times are only as good as that number is low, the CPU times hold up better",
        "- agreement: from the last frame's depth of isocast (BALANCED) and of the mesh; "
        "'hit/miss' counts pixels that one route hits and the other misses, "
        "'depth > 0.5 voxel' hits on both whose depths differ by more than half a voxel",
        "- mesh route: %s; oracle: %s" % (res["mesh_route"], res["oracle"]),
    ]


def _volumes_table(res):
    rows = []
    for name, d in res["datasets"].items():
        rows.append([name, "x".join(str(n) for n in d["dims"]), d["type"], "%g" % d["iso"], "%g" % d["iso2"],
                     _ms(d["index_build_ms"]), d["what"], d["source"]])
    return _table(["<dataset", "<samples", "<type", "isovalue", "changed to", "isocast index ms",
                   "<what", "<made by"], rows)


def _frames_table(res):
    rows = []
    for r in res["rows"]:
        e, b = r.get("embree"), r["balanced"]
        a = r.get("agreement", {})
        rows.append([r["dataset"], r["view"], r["mesh"]["triangles"] if "mesh" in r else "-",
                     _mm(b["wall_ms"]), _ms(b["cpu_ms"]["median"]),
                     _mm(e["wall_ms"]) if e else "-", _ms(e["cpu_ms"]["median"]) if e else "-",
                     "%.2f" % b["mrays_s"], "%.2f" % e["mrays_s"] if e else "-",
                     b["hits"], e["hits"] if e else "-", a.get("hit_miss", "-"),
                     a.get("depth_over_half_voxel", "-"),
                     "%.2f" % r["ratio_wall_ms"] if e else "-", "%.2f" % r["ratio_cpu_ms"] if e else "-",
                     _pct(r.get("others_cpu_pct"))])
    return _table(["<dataset", "<view", "triangles", "isocast ms min / med", "isocast CPU ms",
                   "Embree ms min / med", "Embree CPU ms", "isocast Mrays/s", "Embree Mrays/s",
                   "isocast hits", "Embree hits", "hit/miss", "depth > 0.5 voxel",
                   "isocast/Embree ms", "isocast/Embree CPU", "others' CPU %"], rows)


def _accuracy_table(res):
    rows = []
    for r in res["rows"]:
        f, b, x = r["fast"], r["balanced"], r["exact"]
        rows.append([r["dataset"], r["view"], _mm(f["wall_ms"]), _mm(b["wall_ms"]), _mm(x["wall_ms"]),
                     _ms(f["cpu_ms"]["median"]), _ms(b["cpu_ms"]["median"]), _ms(x["cpu_ms"]["median"]),
                     "%.2f" % (b["wall_ms"]["median"] / f["wall_ms"]["median"]),
                     "%.2f" % (x["wall_ms"]["median"] / f["wall_ms"]["median"]),
                     "%d / %d / %d" % (f["hits"], b["hits"], x["hits"])])
    return _table(["<dataset", "<view", "fast ms min / med", "balanced ms min / med", "exact ms min / med",
                   "fast CPU ms", "balanced CPU ms", "exact CPU ms", "balanced/fast", "exact/fast",
                   "hits fast / balanced / exact"], rows)


def _change_table(res):
    rows = []
    for c in res["changes"]:
        mesh = "mesh_total_wall_ms" in c
        rows.append(["%s" % c["dataset"], "%g -> %g" % (c["iso_from"], c["iso_to"]),
                     _mm(c["isocast_wall_ms"]), _ms(c["isocast_cpu_ms"]["median"]),
                     _ms(c["mesh_extract_wall_ms"]["median"]) if mesh else "-",
                     _ms(c["mesh_build_wall_ms"]["median"]) if mesh else "-",
                     _ms(c["mesh_trace_wall_ms"]["median"]) if mesh else "-",
                     _mm(c["mesh_total_wall_ms"]) if mesh else "-",
                     _ms(c["mesh_total_cpu_ms"]["median"]) if mesh else "-",
                     c.get("mesh_triangles", "-"), c["isocast_hits"], c.get("mesh_hits", "-"),
                     "%.3f" % c["ratio_wall"] if mesh else "-",
                     _ms(c["mesh_transfer_ms"]["median"]) if mesh else "-", _pct(c.get("others_cpu_pct"))])
    return _table(["<dataset", "<isovalue", "isocast frame ms min / med", "isocast CPU ms",
                   "flying edges ms", "BVH build ms", "trace ms", "mesh total ms min / med",
                   "mesh total CPU ms", "triangles", "isocast hits", "mesh hits", "isocast/mesh",
                   "mesh file ms (not counted)", "others' CPU %"], rows)


def _setup_table(res):
    rows = []
    for r in res["rows"]:
        if "mesh" not in r:
            continue
        m = r["mesh"]
        rows.append([r["dataset"], r["view"], m["vertices"], m["triangles"], _ms(m["extract_wall_ms"]),
                     _ms(m["extract_cpu_ms"]), _ms(m["build_wall_ms"]), _ms(m["build_cpu_ms"]),
                     _ms(m["transfer_write_ms"] + m["transfer_load_ms"]),
                     _ms(res["datasets"][r["dataset"]]["index_build_ms"])])
    if not rows:
        return "The mesh route did not run.\n"
    return _table(["<dataset", "<view", "vertices", "triangles", "flying edges ms", "flying edges CPU ms",
                   "BVH build ms", "BVH build CPU ms", "mesh file ms", "isocast index ms"], rows)


def _oracle_section(res):
    rows = [r for r in res["rows"] if "oracle" in r]
    if not rows:
        return "Skipped: %s.\n" % res["oracle"]
    out = []
    for r in rows:
        o = r["oracle"]
        a = o.get("agreement_with_isocast", {})
        sv = o.get("solve_ns", {})
        solve = " / ".join("%.0f" % sv[k]["ns"] if k in sv else "-"
                           for k in ("fast_double", "balanced_double", "exact_double"))
        out.append([r["dataset"], r["view"], o["label"], _mm(o["wall_ms"]), _ms(o["cpu_ms"]["median"]),
                    o["hits"], a.get("hit_miss", "-"), a.get("depth_over_half_voxel", "-"),
                    "%.2f" % (r["balanced"]["wall_ms"]["median"] / o["wall_ms"]["median"])
                    if o["wall_ms"]["median"] > 0 else "-",
                    "%.2f" % (r["balanced"]["cpu_ms"]["median"] / o["cpu_ms"]["median"])
                    if o["cpu_ms"]["median"] > 0 else "-",
                    "%.0f" % o["ns_per_hit_cpu"] if "ns_per_hit_cpu" in o else "-", solve])
    return ("Program: `%s`; run after the interleaved rounds of its row, handed isocast's hit "
            "cells of that row (CELL channel, BALANCED).\n\n" % res["oracle"] +
            _table(["<dataset", "<view", "<label", "oracle ms min / med", "oracle CPU ms", "hits",
                    "hit/miss vs isocast", "depth > 0.5 voxel", "isocast/oracle ms", "isocast/oracle CPU",
                    "oracle CPU ns per hit", "solve ns fast / balanced / exact (double, 1 thread)"], out))


def markdown(res):
    parts = ["# isocast against the mesh route (VTK flying edges + Embree 3)\n",
             "Rerun (from the source root; about 6 minutes on 2 cores after it has waited for a quiet "
             "machine; writes docs/bench/peers.json, peers.md, peers.png):\n\n    %s\n" % RERUN,
             "See bench/peers/README.md for the options (`--smoke`, `--oracle PATH`, "
             "`--datasets`, ...).\n",
             "\n".join(["- command: `%s`" % res["command"], "- run: %s to %s" % (res["started"], res["finished"])]
                       + _machine(res) + [_load(res)] + _method(res)) + "\n",
             "## Volumes\n",
             "Spacing 1 and origin 0 for all; both routes read the same samples (checked on 2002 "
             "of them per volume).\n",
             _volumes_table(res),
             "## Frames\n",
             "isocast at ACCURACY BALANCED (the default) against the mesh route; ratio < 1: isocast "
             "is faster.\n",
             _frames_table(res),
             "## The accuracy levels' cost (isocast, the same rounds)\n",
             _accuracy_table(res),
             "## After an isovalue change\n",
             "isocast: one frame after ISOVALUE changes (the index serves every isovalue). Mesh "
             "route: flying edges at the new isovalue + a new BVH + one frame; writing and reading "
             "the mesh file between the two processes is shown but not counted. Median of %d.\n"
             % res["settings"]["change_repeat"],
             _change_table(res),
             "## Mesh route set-up of the rows above\n",
             _setup_table(res),
             "## Oracle row\n",
             _oracle_section(res),
             "## Plot\n",
             ("![frame times](%s.png)\n" % res.get("name", "peers")) if res.get("plot") == "written"
             else "No plot: %s.\n" % res.get("plot")]
    return "\n".join(parts)


def write_plot(res, path):
    """Writes the plot; returns 'written' or why not."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        return "matplotlib is missing (%s)" % e
    rows = res["rows"]
    labels = ["%s\n%s" % (r["dataset"], r["view"]) for r in rows]
    series = [("isocast fast", "fast", "#9ecae1"), ("isocast balanced", "balanced", "#3182bd"),
              ("isocast exact", "exact", "#08519c"), ("Embree (mesh)", "embree", "#e6550d")]
    series = [s for s in series if all(s[1] in r for r in rows)]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(14, 5), gridspec_kw={"width_ratios": [3, 2]})
    width = 0.8 / max(1, len(series))
    for i, (name, key, color) in enumerate(series):
        xs = [j + (i - (len(series) - 1) / 2) * width for j in range(len(rows))]
        ax1.bar(xs, [r[key]["wall_ms"]["median"] for r in rows], width, label=name, color=color)
    ax1.set_xticks(range(len(rows)))
    ax1.set_xticklabels(labels, fontsize=8)
    ax1.set_ylabel("ms per frame (median, wall)")
    s = res["settings"]
    ax1.set_title("Frames, %dx%d, %d threads" % (s["image"], s["image"], s["threads"]))
    ax1.legend(fontsize=8)
    ch = res["changes"]
    bars = [("isocast frame", "isocast_wall_ms", "#3182bd")]
    if ch and "mesh_total_wall_ms" in ch[0]:
        bars += [("flying edges", "mesh_extract_wall_ms", "#fdae6b"),
                 ("BVH build", "mesh_build_wall_ms", "#fd8d3c"),
                 ("trace", "mesh_trace_wall_ms", "#e6550d"),
                 ("mesh route total", "mesh_total_wall_ms", "#a63603")]
    width = 0.8 / len(bars)
    for i, (name, key, color) in enumerate(bars):
        xs = [j + (i - (len(bars) - 1) / 2) * width for j in range(len(ch))]
        ax2.bar(xs, [c[key]["median"] for c in ch], width, label=name, color=color)
    ax2.set_yscale("log")
    ax2.set_xticks(range(len(ch)))
    ax2.set_xticklabels([c["dataset"] for c in ch], fontsize=8)
    ax2.set_ylabel("ms (median, wall; log scale)")
    ax2.set_title("After an isovalue change")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return "written"
