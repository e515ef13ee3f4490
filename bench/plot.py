#!/usr/bin/env python3
"""plot.py - the benchmarks' figures, drawn from their JSON with matplotlib.

    python3 bench/plot.py RESULT.json FIGURE.png [--check]

The kind of figure follows from the JSON's program:
  isocast-bench-hybrid    (needs --sweep) the k sweep: median frame time,
                          Phase I and Phase II against k, the best k labelled;
                          below it the rays resumed, the misses after a partial
                          and after a full list, and all misses, in % of the
                          rays cast (the paper's Figs. 3-5).
  isocast-bench-accuracy  p99 |dt| against ms per frame, log-log, primary rays
                          above and grazing rays below: per data set one point
                          per level in float, joined fast -> balanced -> exact,
                          the fast point labelled with its miss rate.

--check re-reads the figure and the PNG and fails unless every series holds
the JSON's values and the PNG has the figure's size (the meson smoke test).

Needs python3 and matplotlib (Agg backend, no display).  Exit status: 0 done,
1 bad input or a failed check, 2 bad usage, 77 matplotlib missing (a skip
for meson; with ISOCAST_REQUIRE_ALL=1 in the environment, 1 instead).
"""
import json
import math
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image
    import matplotlib.pyplot as plt
    import matplotlib.ticker as ticker
except ImportError as e:
    REQUIRE = os.environ.get("ISOCAST_REQUIRE_ALL") == "1"
    print("plot.py: matplotlib is not importable (%s)%s" % (
        e, "; ISOCAST_REQUIRE_ALL=1 makes that a failure" if REQUIRE else ": skipped"), file=sys.stderr)
    sys.exit(1 if REQUIRE else 77)

DPI = 100
K_AXIS = "k = list bound per packet (k = 0: standard mode)"


def threads_text(n):
    return "all CPUs" if n == 0 else "%d thread%s" % (n, "" if n == 1 else "s")


def ksweep(d):
    """The k sweep of isocast-bench-hybrid: two stacked panels."""
    sw = d.get("sweep")
    if not sw:
        raise ValueError("the JSON has no k sweep: run isocast-bench-hybrid with --sweep")
    s, pts = d["settings"], sw["points"]
    ks = [p["k"] for p in pts]
    hyb = [p for p in pts if p["k"] > 0]   # k = 0 is the standard mode: no lists
    kh = [p["k"] for p in hyb]
    fig, (top, bot) = plt.subplots(2, 1, figsize=(10, 10.2), gridspec_kw={"height_ratios": [5.6, 4.6]})
    top.set_title("Time vs k: %s %d^3, %d^2, %s, %s" % (
        s["dataset"], s["size"], s["image"], sw["view"]["name"], threads_text(s["threads"])))
    series = [(top, "total", ks, [p["median_total_ms"] for p in pts], "o-", "C2"),
              (top, "Phase II (ray casting)", ks, [p["median_phase2_ms"] for p in pts], "s-", "C3"),
              (top, "Phase I (lists)", ks, [p["median_phase1_ms"] for p in pts], "^-", "C0"),
              (bot, "resumed (full list, no hit)", kh, [p["resumed_pct"] for p in hyb], "o-", "C1"),
              (bot, "miss after partial list", kh, [p["miss_after_partial_pct"] for p in hyb], "s-", "C4"),
              (bot, "miss after full list + resume", kh, [p["miss_after_full_pct"] for p in hyb], "^-", "C5"),
              (bot, "all misses (k=0: standard)", ks, [p["misses_pct"] for p in pts], "-", "C9")]
    for ax, name, xs, ys, style, colour in series:
        ax.plot(xs, ys, style, color=colour, label=name, markersize=5)
    best = sw["best_k"]
    bt = sw["best_total_ms"]
    top.plot([best], [bt], "o", markersize=13, markerfacecolor="none", markeredgecolor="black")
    top.annotate("best k=%d: %.1f ms" % (best, bt), (best, bt), xytext=(0, 24), textcoords="offset points",
                 ha="center", bbox=dict(boxstyle="round", fc="white", ec="0.6"),
                 arrowprops=dict(arrowstyle="-", color="0.4"))
    top.set_ylabel("ms per frame (median)")
    bot.set_title("Rays vs k (Fig. 4, 5)")
    bot.set_ylabel("% of rays cast")
    for ax in (top, bot):
        ax.set_xlabel(K_AXIS)
        ax.set_xlim(left=0)
        ax.set_ylim(bottom=0)
        ax.grid(True, alpha=0.4)
        ax.legend(loc="upper right")
    return fig


LEVELS = ("fast", "balanced", "exact")


def level_points(ds, panel):
    """(ms, p99, miss %) of the three levels in float on one ray set."""
    by = {c["level"]: c for c in ds["configs"] if c["precision"] == "float" and c["level"]}
    missing = [lv for lv in LEVELS if lv not in by]
    if missing:
        raise ValueError("%s: no float result for level %s" % (ds["name"], ", ".join(missing)))
    pre = "grazing_" if panel else ""
    return [(by[lv]["ms_median"], by[lv][pre + "dt_p99"], by[lv][pre + "miss_pct"]) for lv in LEVELS]


def accuracy(d):
    """p99 |dt| against ms per frame of isocast-bench-accuracy: two stacked panels."""
    fig, axes = plt.subplots(2, 1, figsize=(9.6, 11.2))
    markers = "osd^v<>Xph"
    for panel, ax in enumerate(axes):
        ax.set_title("%s rays: fast -> balanced -> exact (float), %dx%d, %s" % (
            "Grazing" if panel else "Primary", d["image"], d["image"], threads_text(d["threads"])))
        rows = [(ds, level_points(ds, panel)) for ds in d["datasets"]]
        positive = [p for _, pts in rows for _, p, _ in pts if p is not None and p > 0]
        floor = min(positive) / 10 if positive else 1e-12   # p99 = 0 (exact agreement) is drawn here
        for i, (ds, pts) in enumerate(rows):
            xs = [ms for ms, _, _ in pts]
            ys = [p if p is not None and p > 0 else floor for _, p, _ in pts]
            ax.plot(xs, ys, "-" + markers[i % len(markers)], color="C%d" % i, label=ds["name"], markersize=6)
            miss = pts[0][2]
            lab = "miss 0%" if miss == 0 else "miss %.2g%%" % miss if miss is not None else "miss -"
            ax.plot(xs[:1], ys[:1], "o", markersize=13, markerfacecolor="none", markeredgecolor="black")
            ax.annotate(lab, (xs[0], ys[0]), xytext=(7, 6), textcoords="offset points", fontsize=9)
        ax.set_xscale("log")
        ax.xaxis.set_major_locator(ticker.LogLocator(subs=(1, 2, 5)))
        ax.xaxis.set_major_formatter(ticker.FuncFormatter(lambda v, _: "%g" % v))
        ax.xaxis.set_minor_formatter(ticker.NullFormatter())
        ax.set_yscale("log")
        ax.set_xlabel("ms per frame (median)")
        ax.set_ylabel("p99 |dt|, voxels (vs exact double)")
        ax.grid(True, alpha=0.4)
        ax.legend(loc="best")
    return fig


def expected(d):
    """What --check looks for, read from the JSON by field name: (panel, label, xs, ys); xs None for a text."""
    if "sweep" in d:
        pts = d["sweep"]["points"]
        return ([(0, "total", [p["k"] for p in pts], [p["median_total_ms"] for p in pts]),
                 (0, "Phase I (lists)", [p["k"] for p in pts], [p["median_phase1_ms"] for p in pts]),
                 (1, "resumed (full list, no hit)", [p["k"] for p in pts if p["mode"] == "hybrid"],
                  [p["resumed_pct"] for p in pts if p["mode"] == "hybrid"]),
                 (1, "all misses (k=0: standard)", [p["k"] for p in pts], [p["misses_pct"] for p in pts]),
                 (0, "best k=%d: %.1f ms" % (d["sweep"]["best_k"], d["sweep"]["best_total_ms"]), None, None)])
    out = []
    for ds in d["datasets"]:
        fl = {c["level"]: c for c in ds["configs"] if c["precision"] == "float"}
        for panel, key in enumerate(("dt_p99", "grazing_dt_p99")):
            out.append((panel, ds["name"], [fl[lv]["ms_median"] for lv in LEVELS],
                        [fl[lv][key] if fl[lv][key] else None for lv in LEVELS]))
    return out


def check(fig, d, png):
    """Every expected series is in the figure with the JSON's values; the PNG has the figure's size."""
    axes = fig.get_axes()
    for panel, name, xs, ys in expected(d):
        ax = axes[panel]
        if xs is None:
            if not any(t.get_text() == name for t in ax.texts):
                raise AssertionError("label %r not drawn" % name)
            continue
        lines = [ln for ln in ax.get_lines() if ln.get_label() == name]
        if len(lines) != 1:
            raise AssertionError("series %r drawn %d times" % (name, len(lines)))
        gx, gy = list(lines[0].get_xdata()), list(lines[0].get_ydata())
        same = len(gx) == len(xs) and all(math.isclose(a, b) for a, b in zip(gx, xs)) and \
            all(b is None or math.isclose(a, b) for a, b in zip(gy, ys))
        if not same:
            raise AssertionError("series %r holds %r %r, the JSON %r %r" % (name, gx, gy, xs, ys))
    img = matplotlib.image.imread(png)
    want = (round(fig.get_figheight() * DPI), round(fig.get_figwidth() * DPI))
    if img.shape[:2] != want or img[..., :3].min() == img[..., :3].max():
        raise AssertionError("%s: %s pixels (want %s) or blank" % (png, img.shape[:2], want))


def main(argv):
    args = [a for a in argv[1:] if a != "--check"]
    if len(args) != 2 or any(a.startswith("-") for a in args):
        print("usage: plot.py RESULT.json FIGURE.png [--check]", file=sys.stderr)
        return 2
    src, png = args
    try:
        with open(src) as f:
            d = json.load(f)
        prog = d.get("benchmark") or d.get("program")
        kinds = {"isocast-bench-hybrid": ksweep, "isocast-bench-accuracy": accuracy}
        if prog not in kinds:
            raise ValueError("no figure for program %r" % prog)
        fig = kinds[prog](d)
        fig.tight_layout()
        fig.savefig(png, dpi=DPI)
        if "--check" in argv:
            check(fig, d, png)
    except (OSError, ValueError, KeyError, TypeError, AssertionError) as e:
        kind = "missing field" if isinstance(e, KeyError) else type(e).__name__
        print("plot.py: %s: %s: %s" % (src, kind, e), file=sys.stderr)
        return 1
    print("plot.py: wrote %s" % png, file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
