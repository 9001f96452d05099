#!/usr/bin/python3
"""Charts and the HTML report of a `shadelab bench` run: bench/report.py OUT_DIR.

Reads OUT_DIR/bench.json and, when there, OUT_DIR/area-lights.json and OUT_DIR/split-sum.json
(`shadelab bench area-lights|split-sum --json`) and OUT_DIR/peers/peers.json (`shadelab bench peers`); writes OUT_DIR/index.html, OUT_DIR/plotly.js
(Debian's python3-plotly's copy: the page works offline, from file://), and in OUT_DIR/charts/
each chart's data for the page (<stem>.js) and its static PNG and SVG (matplotlib), for slides.

Each chart answers one question on one quantity, named in its title: techniques that answer
different questions are never on one Pareto front, and neither are different materials (a swept
roughness or exponent changes what is rendered): those are small multiples, one front each. The
error axis is display space (8-bit sRGB code values after the config's exposure and tone map) for
what the eye judges and linear relative RMSE for irradiance; the other measure is drawn too."""
import csv
import ctypes
import html
import json
import math
import os
import re
import shutil
import signal
import sys
import time
import traceback

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402
from matplotlib.ticker import LogFormatterSciNotation  # noqa: E402

PLOTLY_JS = "/usr/share/python3-plotly/plotly.js"  # Debian's python3-plotly ships plotly.js itself
FLOOR = 1e-7  # error axis floor: exact techniques (error ~ float noise) sit here
DPI = 100  # the static charts' figure and file resolution (labels are placed at this one)
MARKERS = "osD^vP*Xhp<>"

METRICS = {
    "display_rmse": ("display RMSE, 8-bit sRGB code values (object pixels)", "ref_display_rmse", "display_near_reference"),
    "rel_rmse": ("relative RMSE, linear (object pixels)", "ref_rel_rmse", "rel_near_reference"),
}
SHORT = {"display_rmse": "display RMSE", "rel_rmse": "rel RMSE"}

# Each figure's meaning: the "how to read this" list and every tooltip (a column's or a figure's title).
FIELDS = {
    "display_rmse": "RMS difference from the reference in 8-bit sRGB code values, after the config's exposure and tone "
                    "map, over the object's pixels: what the eye judges (1 code is about the smallest step a viewer sees)",
    "rel_rmse": "relative RMSE, linear radiance: sqrt(mean(|t - r|^2) / mean(r^2)) over the object's pixels",
    "p99_rel": "99th percentile of the per-pixel relative error |t - r| / r over the object's pixels",
    "max_rel": "largest per-pixel relative error over the object's pixels",
    "max_abs_over_peak": "largest per-pixel absolute error over the reference's brightest pixel",
    "display_max": "largest per-pixel difference in 8-bit sRGB code values",
    "frame_rel_rmse": "relative RMSE over the whole frame, background included",
    "ref_rel_rmse": "the reference's own error: the reference against itself at a higher quality, same figure; a figure "
                    "near it says more about the reference than about the technique",
    "ref_display_rmse": "the reference's own error in display RMSE (the reference against itself at a higher quality)",
    "total_ms": "what a scene pays to use the technique: precompute once plus one GL frame (osmesa)",
    "frame_ms": "one GL frame on osmesa (llvmpipe, median of the bench's frames), at the bench's frame size",
    "precompute_ms": "building the technique's representation (maps, coefficients, tables) once",
    "bytes": "the representation's size in bytes (the environment map counted when the technique shades from it)",
    "twin_verdict": "the one rule: the GL frame against its C++ twin, within the technique's named tolerance",
    "front": "the Pareto front: the cases no other case beats on both cost and error; lower left wins",
}

# The first screen's budgets, per question's measure: an error budget (the advisor's rule: the
# figure plus the reference's own error within it) and a frame budget (one GL frame, osmesa, at
# the bench's size). Display codes: 2 is about where a viewer starts to see a difference on
# smooth gradients; 10 is a mirror's trilinear floor at these small frames (tests/report_test.sh).
BUDGETS = {
    "reflection": (10.0, "code values: a mirror's filtered floor at the bench's small frames"),
    "brdf-lights": (5.0, "code values: a visible but small difference"),
    "display_rmse": (2.0, "code values: about where a viewer sees a difference on a smooth gradient"),
    "rel_rmse": (0.05, "relative: 5%, the README's example budget for irradiance"),
}
FRAME_BUDGET_MS = 8.0  # one osmesa (llvmpipe) frame at the bench's size: half a 60 Hz frame on this CPU renderer
AREA_FRAME_BUDGET = 2.0  # `bench area-lights`: a frame at most twice a point light's


def e(s):
    return html.escape(str(s), quote=True)


def tip(text, field):
    """`text` with `field`'s meaning as its tooltip."""
    return "<abbr title='%s'>%s</abbr>" % (e(FIELDS[field]), e(text)) if field in FIELDS else e(text)


# ------------------------------------------------------------------------------ the rows
def questions(doc):
    """The charts: one per question the registry's techniques name (technique.h: Question), in the
    registry's order, each with its techniques. A technique without one is listed, not charted."""
    out = {}
    for name, t in doc["techniques"].items():
        q = t.get("question")
        if q:
            out.setdefault(q["id"], (q["title"], q["measure"], set()))[2].add(name)
    return [(key, title, names, measure) for key, (title, measure, names) in out.items()]


def frame_ms(r):
    for k in ("frame_ms_osmesa", "frame_ms_egl", "cpu_ms"):
        if r[k] >= 0:
            return r[k]
    return r["cpu_ms"]


def total_ms(r):
    """Precompute once plus one frame: what a scene pays to use the technique."""
    return max(r["precompute_ms"], 0) + frame_ms(r)


def pareto(rows, cost, metric):
    front = []
    for r in rows:
        if not any(cost(o) <= cost(r) and o[metric] <= r[metric] and
                   (cost(o) < cost(r) or o[metric] < r[metric]) for o in rows if o is not r):
            front.append(r)
    return sorted(front, key=cost)


def label(r):
    return r["technique"] + ("" if not r["param"] else " %s=%s" % (r["param"], r["value"]))


def floats_of(r):
    """A representation's size in floats (4 bytes each): what "the fewest numbers" counts."""
    return max(r["bytes"] / 4.0, 0.5)


def case_images(doc):
    """(technique, env, param, value) -> the case's images (bench.json's case_images; older files:
    the defaults' only)."""
    out = {}
    for im in doc.get("case_images") or [dict(i, param="", value="", own_reference=False) for i in doc["images"]]:
        out[(im["technique"], im["env"], im["param"], im["value"])] = im
    return out


def material_params(doc):
    """(technique, param) pairs whose sweep changes what is rendered (its own reference: a
    roughness, an exponent): each value is another material, charted in its own panel."""
    return {(im["technique"], im["param"]) for im in doc.get("case_images", []) if im.get("own_reference")}


def panels_of(rows, materials):
    """Small multiples: the configured material (defaults and every representation setting), then
    one panel per swept material value, each its own front. [(title, rows)]."""
    base = [r for r in rows if (r["technique"], r["param"]) not in materials]
    out = [("as configured (each technique's defaults and its settings' sweeps)", base)] if base else []
    keys = {}
    for r in rows:
        if (r["technique"], r["param"]) in materials:
            keys.setdefault((r["param"], r["value"]), []).append(r)

    def order(k):
        try:
            return (k[0], float(k[1].split()[0]))
        except ValueError:
            return (k[0], math.inf)
    for k in sorted(keys, key=order):
        out.append(("%s = %s" % k, keys[k]))
    return out


# ------------------------------------------------------------------------------ static charts
def overlaps(a, b):
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def label_boxes(fig):
    """Every drawn point label's box in display units (the renderer's text extents): the
    annotations on the axes, not titles, ticks or the legend."""
    renderer = fig.canvas.get_renderer()
    return [(t.get_text(), t.get_window_extent(renderer)) for ax in fig.axes for t in ax.texts if t.get_visible()]


def colliding_labels(fig):
    """Pairs of drawn labels whose boxes overlap: what tests/report_labels_test.py holds at none."""
    boxes = label_boxes(fig)
    return [(a[0], b[0]) for i, a in enumerate(boxes) for b in boxes[i + 1:] if overlaps(a[1], b[1])]


def place_labels(fig, ax, items):
    """Names points only where the name fits: each (x, y, text, colour) tries a few positions
    around its point and is drawn at the first whose box meets no label drawn before and stays in
    the axes; a name that fits nowhere is left out (the hover and the legend name it). Call after
    the layout is final. Returns the texts left out."""
    renderer = fig.canvas.get_renderer()
    frame = ax.get_window_extent(renderer)
    placed = [t.get_window_extent(renderer) for a in fig.axes for t in a.texts if t.get_visible()]
    left = []
    for x, y, text, colour in items:
        for dx, dy, ha, va in ((4, 3, "left", "bottom"), (4, -3, "left", "top"), (-4, 3, "right", "bottom"),
                               (-4, -3, "right", "top"), (0, 8, "center", "bottom"), (0, -8, "center", "top")):
            t = ax.annotate(text, (x, y), xytext=(dx, dy), textcoords="offset points", fontsize=7, color=colour, ha=ha, va=va)
            box = t.get_window_extent(renderer)
            if box.x0 >= frame.x0 and box.x1 <= frame.x1 and box.y0 >= frame.y0 and box.y1 <= frame.y1 and \
                    not any(overlaps(box, p) for p in placed):
                placed.append(box)
                break
            t.remove()
        else:
            left.append(text)
    return left


def draw_panel(ax, rows, cost, metric, style):
    """One panel: every technique's points (a line per swept setting through its defaults), the
    reference's own error dotted, rings near it, the front dashed. Returns the front."""
    ylabel, ref_key, near_key = METRICS[metric]
    y = lambda r: max(r[metric], FLOOR)  # noqa: E731
    for t in sorted({r["technique"] for r in rows}):
        mine = [r for r in rows if r["technique"] == t]
        col, marker = style[t]
        ax.plot([cost(r) for r in mine], [y(r) for r in mine], "x" if mine[0]["exact"] else marker, color=col, markersize=5,
                linestyle="none")
        near = [r for r in mine if r[near_key]]
        if near:
            ax.plot([cost(r) for r in near], [y(r) for r in near], "o", markerfacecolor="none", markeredgecolor="0.4",
                    markersize=10, zorder=4)
        base = [r for r in mine if not r["param"]]
        for p in sorted({r["param"] for r in mine if r["param"]}):
            pts = sorted(base + [r for r in mine if r["param"] == p], key=cost)
            ax.plot([cost(r) for r in pts], [y(r) for r in pts], "-", color=col, linewidth=0.8, alpha=0.7)
    refs = [r[ref_key] for r in rows if not r["exact"]]
    if refs and max(refs) > 0:
        ax.axhline(max(refs), color="0.5", linestyle=":", linewidth=1.2)
    front = pareto([r for r in rows if not r["exact"]], cost, metric)
    ax.plot([cost(r) for r in front], [y(r) for r in front], "k--", linewidth=1.1, zorder=5)
    log_axes(ax)
    ax.grid(True, which="both", alpha=0.3)
    return front


def chart_figure(panels, cost, xlabel, title, metric, xticks=None, xmax=None):
    """The static chart: one panel per material (small multiples, at most three a row), the
    front's points named where their names fit. Returns (fig, names left out)."""
    techs = sorted({r["technique"] for _, rows in panels for r in rows})
    cmap = plt.get_cmap("tab10" if len(techs) <= 10 else "tab20")
    style = {t: (cmap(i % cmap.N), MARKERS[i % len(MARKERS)]) for i, t in enumerate(techs)}
    if xmax:
        panels = [(pt, [r for r in rows if cost(r) <= xmax]) for pt, rows in panels]
        panels = [(pt, rows) for pt, rows in panels if rows]
    n = len(panels)
    cols = min(n, 3)
    nrows = (n + cols - 1) // cols
    w = 12.4 if n > 1 else 9.0
    fig, axes = plt.subplots(nrows, cols, figsize=(w, 3.9 * nrows + 1.3), dpi=DPI, squeeze=False, sharey=True)
    fronts = []
    for k, (ax, (ptitle, rows)) in enumerate(zip(axes.flat, panels)):
        fronts.append((ax, draw_panel(ax, rows, cost, metric, style)))
        if n > 1:
            ax.set_title(ptitle, fontsize=8)
        if xticks:
            ticks = [x for x in xticks if not xmax or x <= xmax]
            ax.set_xticks(ticks)
            ax.set_xticklabels(["%g" % x for x in ticks], fontsize=6, rotation=90)
            ax.minorticks_off()
        if k % cols == 0:
            ax.set_ylabel(METRICS[metric][0], fontsize=8)
        if k >= n - cols:
            ax.set_xlabel(xlabel, fontsize=8)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    # One legend for all panels: the techniques by colour and marker, the front, the reference's
    # own error and the ring.
    handles = [plt.Line2D([], [], color=style[t][0], marker=style[t][1], linestyle="none", label=t) for t in techs]
    handles += [plt.Line2D([], [], color="k", linestyle="--", label="Pareto front (named where a name fits)"),
                plt.Line2D([], [], color="0.5", linestyle=":", label="the reference's own error (max)"),
                plt.Line2D([], [], marker="o", markerfacecolor="none", markeredgecolor="0.4", linestyle="none", markersize=9,
                           label="under 3x the reference's own error")]
    fig.suptitle(title, fontsize=10)
    ncol = 4
    fig.legend(handles=handles, loc="lower center", ncol=ncol, fontsize=7, frameon=False)
    legend_h = (len(handles) + ncol - 1) // ncol * 0.18 + 0.25
    tight_layout(fig, (0, legend_h / fig.get_figheight(), 1, 0.96))
    left = []
    for ax, front in fronts:
        left += place_labels(fig, ax, [(cost(r), max(r[metric], FLOOR), label(r), "k") for r in front])
    return fig, left


SUPERSCRIPT = str.maketrans("0123456789-", "\u2070\u00b9\u00b2\u00b3\u2074\u2075\u2076\u2077\u2078\u2079\u207b")


class LogTicks(LogFormatterSciNotation):
    """Matplotlib's log tick labels (which ticks are named is its choice) as plain text with
    Unicode superscripts, 10\u207b\u2077: the same label without mathtext, whose parser was a sixth
    of each chart's drawing time."""

    def __call__(self, x, pos=None):
        s = super().__call__(x, pos)
        m = re.fullmatch(r"\$\\mathdefault\{(?:([0-9.]+)\\times)?([0-9.]+)\^\{([-\u2212]?[0-9]+)\}\}\$", s)
        if not m:
            return s
        mant, base, exp = m.groups()
        return (mant + "\u00d7" if mant else "") + base + exp.replace("\u2212", "-").translate(SUPERSCRIPT)


def log_axes(ax, x=True):
    """Log scale on y (and x), labelled by LogTicks."""
    for on, axis, scale in ((x, ax.xaxis, ax.set_xscale), (True, ax.yaxis, ax.set_yscale)):
        if on:
            scale("log")
            axis.set_major_formatter(LogTicks())
            axis.set_minor_formatter(LogTicks(labelOnlyBase=False))


def tight_layout(fig, rect):
    """fig.tight_layout(rect=rect) with each axes measured once: given a rect, matplotlib lays out
    twice and measures every axes (its ticks and labels) again in the second pass, at the same
    positions, so the same boxes; the layout is the same, for half the measuring."""
    boxes = {}

    def measure_once(ax):
        def get_tightbbox(*args, **kwargs):
            key = (id(ax), args, tuple(sorted(kwargs.items())))
            if key not in boxes:
                boxes[key] = type(ax).get_tightbbox(ax, *args, **kwargs)
            return boxes[key]
        return get_tightbbox
    for ax in fig.axes:
        ax.get_tightbbox = measure_once(ax)
    try:
        fig.tight_layout(rect=rect)
    finally:
        for ax in fig.axes:
            del ax.get_tightbbox


def save(fig, base):
    for ext in ("png", "svg"):
        fig.savefig(base + "." + ext, dpi=DPI)
    plt.close(fig)


def saved(fig_left, base):
    """save() for chart_figure's (fig, names left out): returns the names."""
    save(fig_left[0], base)
    return fig_left[1]


def die_with_parent(parent):
    """A drawing process ends with the report step (killed, interrupted, timed out): Linux's
    parent-death signal, and the parent checked once after it is set (it may have gone before)."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (AttributeError, OSError):
        pass
    if os.getppid() != parent:
        os._exit(1)


class Drawings:
    """The static figures to draw, each a function that draws and saves one (and returns what the
    page needs of it: JSON), drawn at the end side by side in forked processes, one a core:
    matplotlib draws on one core, and the page waits for every file. Each process takes the next
    figure when it is done with one, the heaviest (by weight: its panels) first, so that no
    process is left with a tail of heavy figures while the others wait."""

    def __init__(self):
        self.jobs = []
        self.weights = []

    def add(self, draw, weight=1):
        self.jobs.append(draw)
        self.weights.append(weight)
        return len(self.jobs) - 1

    def run(self):
        n = min(len(self.jobs), len(os.sched_getaffinity(0)))
        if n <= 1:
            return [draw() for draw in self.jobs]
        # The queue: every figure's index as 4 bytes, in one write before any process starts (far
        # under the pipe's 64 KiB). Each process reads exactly 4 bytes at a time, so reads stay on
        # record boundaries and no two processes take one figure.
        order = sorted(range(len(self.jobs)), key=lambda i: -self.weights[i])
        queue_r, queue_w = os.pipe()
        os.write(queue_w, b"".join(i.to_bytes(4, "little") for i in order))
        os.close(queue_w)
        parent, children = os.getpid(), []
        for _ in range(n):
            r, w = os.pipe()
            pid = os.fork()
            if pid == 0:  # figures from the queue until it is empty; their results as JSON on the pipe
                os.close(r)
                try:
                    die_with_parent(parent)
                    out = {}
                    while True:
                        record = os.read(queue_r, 4)
                        if not record:
                            break
                        i = int.from_bytes(record, "little")
                        out[i] = self.jobs[i]()
                    with os.fdopen(w, "wb") as f:
                        f.write(json.dumps(out).encode())
                    code = 0
                except KeyboardInterrupt:
                    code = 130
                except BaseException:  # noqa: B902 (the child's traceback, then the parent's one line)
                    traceback.print_exc()
                    code = 1
                sys.stderr.flush()
                os._exit(code)
            os.close(w)
            children.append((pid, r))
        os.close(queue_r)
        results, failed = {}, 0
        for pid, r in children:
            with os.fdopen(r, "rb") as f:
                data = f.read()
            _, status = os.waitpid(pid, 0)
            if status != 0:
                failed += 1
            else:
                results.update({int(i): v for i, v in json.loads(data).items()})
        if failed:
            sys.exit("report.py: %d of %d drawing processes failed (above)" % (failed, n))
        return [results[i] for i in range(len(self.jobs))]


# ------------------------------------------------------------------------------ interactive charts
def hover_of(r, metric, env):
    """A point's tooltip: the case, its parameter values, its figures and the reference's own error."""
    other = "rel_rmse" if metric == "display_rmse" else "display_rmse"
    lines = ["<b>%s</b>" % e(label(r)), "env %s; %s" % (e(env), e("defaults" if not r["param"] else "%s = %s" % (r["param"], r["value"]))),
             "%s %.4g (reference's own %.2g)" % (SHORT[metric], r[metric], r[METRICS[metric][1]]),
             "%s %.4g (reference's own %.2g)" % (SHORT[other], r[other], r[METRICS[other][1]]),
             "p99 rel %.3g, max rel %.3g" % (r["p99_rel"], r["max_rel"]),
             "total %.3g ms = precompute %.3g + frame %.3g ms" % (total_ms(r), max(r["precompute_ms"], 0), frame_ms(r)),
             "%d bytes; twin %s" % (r["bytes"], e(r["twin_verdict"])), "<i>click: its images</i>"]
    return "<br>".join(lines)


def case_of(r, ims, env):
    im = ims.get((r["technique"], env, r["param"], r["value"]))
    return {"label": label(r), "env": env, "images": [im["render"], im["reference"], im["error"]] if im else None,
            "figures": "%s %.4g, rel RMSE %.4g (reference's own %.2g / %.2g); total %.3g ms; %d bytes" % (
                SHORT["display_rmse"], r["display_rmse"], r["rel_rmse"], r["ref_display_rmse"], r["ref_rel_rmse"], total_ms(r),
                r["bytes"])}


def plotly_chart(chart_id, title, panels, cost, xlabel, metric, env, ims):
    """The page's chart: per panel, a Plotly figure (data and layout) whose every point names its
    case on hover and shows its images on click (the page's script, `shadelabChart`)."""
    ylabel, ref_key, _ = METRICS[metric]
    techs = sorted({r["technique"] for _, rows in panels for r in rows})
    palette = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22",
               "#17becf", "#aec7e8", "#ffbb78", "#98df8a", "#ff9896", "#c5b0d5", "#c49c94"]
    symbols = ["circle", "square", "diamond", "triangle-up", "triangle-down", "cross", "star", "x", "hexagon", "pentagon",
               "triangle-left", "triangle-right"]
    cases, out = [], []
    for ptitle, rows in panels:
        data = []
        for i, t in enumerate(techs):
            mine = sorted([r for r in rows if r["technique"] == t], key=cost)
            if not mine:
                continue
            ids = []
            for r in mine:
                ids.append(len(cases))
                cases.append(case_of(r, ims, env))
            data.append({"type": "scatter", "mode": "markers", "name": t, "legendgroup": t, "x": [cost(r) for r in mine],
                         "y": [max(r[metric], FLOOR) for r in mine], "customdata": ids,
                         "text": [hover_of(r, metric, env) for r in mine], "hovertemplate": "%{text}<extra></extra>",
                         "marker": {"color": palette[i % len(palette)], "symbol": symbols[i % len(symbols)], "size": 8,
                                    "line": {"width": 1.5, "color": "#555"} if mine[0]["exact"] else {"width": 0}}})
        front = pareto([r for r in rows if not r["exact"]], cost, metric)
        data.append({"type": "scatter", "mode": "lines", "name": "Pareto front", "x": [cost(r) for r in front],
                     "y": [max(r[metric], FLOOR) for r in front], "line": {"dash": "dash", "color": "black", "width": 1.2},
                     "hoverinfo": "skip"})
        refs = [r[ref_key] for r in rows if not r["exact"]]
        shapes = []
        if refs and max(refs) > 0:
            shapes.append({"type": "line", "xref": "paper", "x0": 0, "x1": 1, "y0": max(refs), "y1": max(refs),
                           "line": {"dash": "dot", "color": "#888"}})
        layout = {"title": {"text": e(ptitle) if len(panels) > 1 else "", "font": {"size": 12}},
                  "xaxis": {"type": "log", "title": {"text": e(xlabel), "font": {"size": 11}}},
                  "yaxis": {"type": "log", "title": {"text": e(ylabel), "font": {"size": 11}}},
                  "shapes": shapes, "margin": {"l": 60, "r": 10, "t": 30 if len(panels) > 1 else 10, "b": 45},
                  "showlegend": False, "hovermode": "closest", "height": 330}
        out.append({"data": data, "layout": layout})
    legend = [(t, palette[i % len(palette)]) for i, t in enumerate(techs)]
    return {"id": chart_id, "title": title, "panels": out, "cases": cases, "legend": legend}


def write_chart_data(out, stem, spec):
    """charts/<stem>.js: the chart's data as a script (fetch() is refused on file://)."""
    with open(os.path.join(out, "charts", stem + ".js"), "w") as f:
        f.write("shadelabChart(%s);\n" % json.dumps(spec, separators=(",", ":")))


# ------------------------------------------------------------------------------ error maps
def heat_cells(rows, xkey, ykey, zkey):
    xs = list(dict.fromkeys(r[xkey] for r in rows))
    ys = sorted({r[ykey] for r in rows})
    z = [[None] * len(xs) for _ in ys]
    for r in rows:
        z[ys.index(r[ykey])][xs.index(r[xkey])] = r[zkey]
    return xs, ys, z


def heatmap_figure(title, panels, xlabel, ylabel, zlabel, norm, cols=4):
    """Small multiples of heatmaps on one shared log colour scale; each cell's value printed.
    panels: [(title, xs, ys, z)]."""
    n = len(panels)
    cols = min(cols, n)
    nrows = (n + cols - 1) // cols
    pw, ph = (3.1, 2.5) if cols <= 5 else (2.0, 1.8)
    fig, axes = plt.subplots(nrows, cols, figsize=(pw * cols + 1.0, ph * nrows + 0.9), dpi=DPI, squeeze=False)
    im = None
    for ax, (pt, xs, ys, z) in zip(axes.flat, panels):
        zz = [[max(v, norm.vmin) if v is not None else float("nan") for v in row] for row in z]
        im = ax.imshow(zz, norm=norm, cmap="viridis", origin="lower", aspect="auto")
        ax.set_xticks(range(len(xs)))
        ax.set_xticklabels(["%g" % x if isinstance(x, (int, float)) else str(x) for x in xs], fontsize=6)
        ax.set_yticks(range(len(ys)))
        ax.set_yticklabels(["%.3g" % y for y in ys], fontsize=6)
        ax.set_title(pt, fontsize=7)
        ax.set_xlabel(xlabel, fontsize=7)
        ax.set_ylabel(ylabel, fontsize=7)
        if len(xs) * len(ys) <= 48:
            for j, row in enumerate(z):
                for i, v in enumerate(row):
                    if v is not None:
                        ax.text(i, j, "%.2g" % v, ha="center", va="center", fontsize=5,
                                color="white" if norm(max(v, norm.vmin)) < 0.6 else "black")
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.suptitle(title, fontsize=9)
    tight_layout(fig, (0, 0, 0.93, 0.95))
    cax = fig.add_axes((0.945, 0.15, 0.012, 0.7))
    fig.colorbar(im, cax=cax).set_label(zlabel, fontsize=7)
    return fig


def plotly_heatmaps(chart_id, title, panels, xlabel, ylabel, zlabel, lo, hi, hover, per_row=4):
    """The page's heatmaps: one shared log colour scale (log10 of the value), the value and the
    reference's own error on hover. hover(panel index, x, y) -> text."""
    out = []
    for k, (pt, xs, ys, z) in enumerate(panels):
        logz = [[math.log10(max(v, lo)) if v is not None else None for v in row] for row in z]
        text = [[hover(k, x, y) for x in xs] for y in ys]
        xl = ["%g" % x if isinstance(x, (int, float)) else str(x) for x in xs]
        data = [{"type": "heatmap", "x": xl, "y": ["%.3g" % y for y in ys], "z": logz, "zmin": math.log10(lo),
                 "zmax": math.log10(hi), "colorscale": "Viridis", "text": text, "hovertemplate": "%{text}<extra></extra>",
                 "showscale": k == len(panels) - 1,
                 "colorbar": {"title": {"text": "log10 " + zlabel, "side": "right"}, "thickness": 10}}]
        layout = {"title": {"text": e(pt), "font": {"size": 11}}, "xaxis": {"title": {"text": e(xlabel)}, "type": "category"},
                  "yaxis": {"title": {"text": e(ylabel)}, "type": "category"}, "margin": {"l": 78, "r": 10, "t": 30, "b": 40},
                  "height": 230}
        if per_row > 5:  # small panels: the axis titles once, in the chart's note, and a smaller title
            layout.update(margin={"l": 32, "r": 4, "t": 26, "b": 24}, height=175)
            layout["title"]["font"]["size"] = 9
            layout["xaxis"]["title"] = layout["yaxis"]["title"] = {"text": ""}
            layout["xaxis"]["tickfont"] = layout["yaxis"]["tickfont"] = {"size": 9}
        out.append({"data": data, "layout": layout})
    return {"id": chart_id, "title": title, "panels": out, "cases": [], "legend": [], "heatmap": True,
            "basis": max(1180 // per_row - 6, 120)}


MAP_TOP = 10.0  # the maps' colour scale ends at 1000% relative error: a larger figure (a point light's where the light is large) is the top colour


def log_range(values, top=None):
    v = [x for x in values if x is not None and x > 0]
    if not v:
        return 1e-4, 1.0
    hi = 10 ** math.ceil(math.log10(max(v)))
    return 10 ** math.floor(math.log10(min(v))), min(hi, top) if top else hi


def short(name):
    """A map's title in a small panel (its hover keeps the whole name)."""
    for a, b in (("^2", "\u00b2"), (" float", " f"), (" half", " h"), ("sphere-table", "sph-table"), ("sphere-analytic", "sph-analytic"),
                 ("point at the centre (ggx)", "point (ggx)"), ("point at the centre", "point"),
                 ("the reference's own error", "reference's own"), (", light ", " \u00b7 "), ("renormalised", "renorm."),
                 ("not renorm.", "no renorm.")):
        name = name.replace(a, b)
    return name


def sub_bench(out, name):
    """OUT_DIR/<name>.json (`shadelab bench <name> --json`), or None when it is not there."""
    path = os.path.join(out, name + ".json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def area_light_maps(out, drawings):
    """Each area-light approximation's relative error over roughness x view angle (the plane) or
    x elevation (the sphere), one shared colour scale, the reference's own error as its own map.
    Returns [(title, stem, spec, note)]."""
    doc = sub_bench(out, "area-lights")
    if doc is None:
        return []
    rows = [r for r in doc["rows"] if r["table"] == "area_lights"]
    # The scale spans the approximations' errors; a reference's own error below it is drawn at its
    # floor (the note gives its range).
    lo, hi = log_range([r["rel_rmse"] for r in rows], MAP_TOP)
    norm = LogNorm(lo, hi)
    made = []
    for light in dict.fromkeys(r["light"] for r in rows):
        for obj in dict.fromkeys(r["object"] for r in rows if r["light"] == light):
            sel = [r for r in rows if r["light"] == light and r["object"] == obj]
            cases = list(dict.fromkeys(r["case"] for r in sel))
            groups = list(dict.fromkeys(r["elevation"] for r in sel)) if obj == "plane" else [None]
            xkey = "view_deg" if obj == "plane" else "elevation"
            panels, owns, index = [], [], {}
            for g in groups:
                gs = [r for r in sel if g is None or r["elevation"] == g]
                for c in cases + ["the reference's own error"]:
                    own = c == "the reference's own error"
                    cs = [r for r in gs if r["case"] == (cases[0] if own else c)]
                    if own:
                        cs = [dict(r, rel_rmse=r["ref_rel_rmse"]) for r in cs]
                    xs, ys, z = heat_cells(cs, xkey, "roughness", "rel_rmse")
                    for r in cs:
                        index[(len(panels), str(r[xkey]), r["roughness"])] = r
                    panels.append((short(c if g is None else "%s, light %s" % (c, g)), xs, ys, z))
                    owns += [r["ref_rel_rmse"] for r in cs]
            xlabel = "camera elevation, degrees" if obj == "plane" else "light's elevation"
            title = "%s light on the %s: relative error of each approximation over roughness x %s" % (
                light, obj, "view" if obj == "plane" else "elevation")
            stem = "area-lights-map-%s-%s" % (light, obj)
            drawings.add(lambda a=(title, panels, xlabel, "roughness", "relative RMSE", norm), c=len(cases) + 1, stem=stem:
                         save(heatmap_figure(*a, cols=c), os.path.join(out, "charts", stem)), weight=len(panels))

            def hover(k, x, y, panels=panels, index=index):
                r = index.get((k, str(x), y))
                if r is None:
                    return "not measured"
                return "%s<br>roughness %g, %s %s<br>rel RMSE %.3g, display RMSE %.3g<br>the reference's own: rel %.2g, display %.2g" % (
                    e(panels[k][0]), y, xkey.replace("_deg", " (deg)"), x, r["rel_rmse"], r["display_rmse"], r["ref_rel_rmse"],
                    r["ref_display_rmse"])
            spec = plotly_heatmaps(stem, title, panels, xlabel, "roughness", "relative RMSE", lo, hi, hover, per_row=len(cases) + 1)
            note = ("Each map: roughness (up) against %s (across); one row per light elevation. Against the exact integral "
                    "over the light (lighting/area_reference.h), %dx%d, over the object's pixels; colour log10 relative RMSE, "
                    "%.0e to %.0e for every map (beyond it: its end colour); the reference's own error (against itself at more "
                    "nodes): %.2g to %.2g relative." % (
                        xlabel, doc["settings"]["width"], doc["settings"]["height"], lo, hi, min(owns), max(owns)))
            made.append((title, stem, spec, note))
    return made


def split_sum_maps(out, drawings):
    """Each split-sum stage's relative error over roughness x n.v, per environment, one shared
    colour scale, the reference's own error as its own map. Returns [(title, stem, spec, note)]."""
    doc = sub_bench(out, "split-sum")
    if doc is None:
        return []
    rows = [r for r in doc["rows"] if r["table"] == "split_sum"]
    lo, hi = log_range([r["rel_rmse"] for r in rows], MAP_TOP)  # the stages'; a reference's own error below: the floor colour
    norm = LogNorm(lo, hi)
    made = []
    for env in dict.fromkeys(r["env"] for r in rows):
        sel = [r for r in rows if r["env"] == env]
        cases = list(dict.fromkeys(r["case"] for r in sel))
        panels, index = [], {}
        for k, c in enumerate(cases + ["the reference's own error"]):
            own = k == len(cases)
            cs = [r for r in sel if r["case"] == (cases[0] if own else c)]
            if own:
                cs = [dict(r, rel_rmse=r["ref_rel_rmse"]) for r in cs]
            xs, ys, z = heat_cells(sorted(cs, key=lambda r: -r["nv"]), "nv", "roughness", "rel_rmse")
            for r in cs:
                index[(k, str(r["nv"]), r["roughness"])] = r
            panels.append((short(("%d. %s" % (k + 1, c)) if not own else c), xs, ys, z))
        title = "the split sum taken apart on %s: each stage's relative error over roughness x n.v" % env
        stem = "split-sum-map-%s" % env
        drawings.add(lambda a=(title, panels, "n.v", "roughness", "relative RMSE", norm), stem=stem:
                     save(heatmap_figure(*a, cols=7), os.path.join(out, "charts", stem)), weight=len(panels))

        def hover(k, x, y, panels=panels, index=index):
            r = index.get((k, str(x), y))
            if r is None:
                return "not measured"
            return "%s<br>roughness %g, n.v %s<br>rel RMSE %.3g, p99 rel %.3g<br>the reference's own: rel %.2g" % (
                e(panels[k][0]), y, x, r["rel_rmse"], r["p99_rel"], r["ref_rel_rmse"])
        spec = plotly_heatmaps(stem, title, panels, "n.v", "roughness", "relative RMSE", lo, hi, hover, per_row=7)
        owns = [r["ref_rel_rmse"] for r in sel]
        note = ("Each map: roughness (up) against n.v (across), colour log10 relative RMSE, %.0e to %.0e for every map "
                "(below: the floor colour). Against the full integral of L f_GGX cos over every texel of the source, %d directions a cell; each stage adds "
                "one approximation to the one above it. The reference's own error (the source against itself upsampled 2x): "
                "%.2g to %.2g relative." % (lo, hi, doc["settings"]["directions"], min(owns), max(owns)))
        made.append((title, stem, spec, note))
    return made


def ltc_residual_maps(out, media, drawings):
    """LTC's fit residual over its table (media/ltc/ggx-<size>-residual.csv, `shadelab ltc fit`)."""
    panels, settings, values = [], [], []
    for size in (64, 32):
        path = os.path.join(media, "ltc", "ggx-%d-residual.csv" % size)
        if not os.path.exists(path):
            continue
        with open(path) as f:
            lines = f.read().splitlines()
        settings.append(lines[0].lstrip("# "))
        rows = [dict(roughness=float(r["roughness"]), cos_theta=float(r["cos_theta"]), residual=float(r["residual"]))
                for r in csv.DictReader(x for x in lines if not x.startswith("#"))]
        # One texel in `step` on each axis when the table is large (a readable map); the note's worst is over all.
        step = max(1, size // 16)
        rs = sorted({r["roughness"] for r in rows})[::step]
        cs = sorted({r["cos_theta"] for r in rows})[::step]
        keep = [r for r in rows if r["roughness"] in rs and r["cos_theta"] in cs]
        xs, ys, z = heat_cells(sorted(keep, key=lambda r: r["roughness"]), "roughness", "cos_theta", "residual")
        panels.append(("%d^2 table (%s)" % (size, "every %d texels on each axis" % step if step > 1 else "every texel"),
                       ["%.2f" % x for x in xs], ys, z))
        values += [r["residual"] for r in rows]
    if not panels:
        return []
    lo, hi = log_range(values)
    lo = max(lo, 1e-6)
    title = "LTC's fit residual over its table: the share of the GGX lobe the fitted cosine misplaces"
    stem = "ltc-residual"
    drawings.add(lambda: save(heatmap_figure(title, panels, "roughness", "cos theta (view)", "fit residual", LogNorm(lo, hi), cols=2),
                              os.path.join(out, "charts", stem)), weight=len(panels))
    spec = plotly_heatmaps(stem, title, panels, "roughness", "cos theta (view)", "fit residual", lo, hi,
                           lambda k, x, y: "roughness %s, cos theta %g" % (x, y))
    for p in spec["panels"]:
        p["data"][0]["hovertemplate"] = "%{text}<br>log10 residual %{z:.2f}<extra></extra>"
    note = ("Residual: the integral of |f - A D| over the integral of f, f = GGX f_s cos (F = 1), A D the fitted cosine, "
            "worst %.3g; its own error: the integral is a stratified estimate (%s), not measured against a finer one." % (
                max(values), "; ".join(settings)))
    return [(title, stem, spec, note)]


# ------------------------------------------------------------------------------ peers
PEER_LIGHTS = {"rect": "RectAreaLight (LTC)", "pmrem": "PMREM environment", "probe": "SH LightProbe"}


def peers_chart(out):
    """three.js against the exact answer, beside the lab's technique on the same cells
    (OUT_DIR/peers/peers.json, `shadelab bench peers`): relative RMSE over the object's pixels,
    one panel per three.js light, against roughness (the probe: against the camera's elevation).
    Returns [(title, stem, spec, note)]."""
    path = os.path.join(out, "peers", "peers.json")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        doc = json.load(f)
    rows = doc["rows"]
    kinds = [k for k in PEER_LIGHTS if any(r["three_light"] == k for r in rows)]
    title = "how far three.js %s is from the exact answer, beside the lab's technique: relative RMSE" % doc["three_version"]
    stem = "peers-three"
    fig, axes = plt.subplots(1, len(kinds), figsize=(4.2 * len(kinds), 3.6), dpi=DPI, squeeze=False)
    panels = []
    for ax, k in zip(axes[0], kinds):
        sel = [r for r in rows if r["three_light"] == k]
        xkey = "roughness" if len({r["roughness"] for r in sel}) > 1 else "elevation_deg"
        lab = sel[0]["lab_technique"]
        data = []
        for i, el in enumerate(sorted({r["elevation_deg"] for r in sel})):
            cs = sorted([r for r in sel if r["elevation_deg"] == el or xkey == "elevation_deg"], key=lambda r: r[xkey])
            if xkey == "elevation_deg" and i > 0:
                break
            tag = "" if xkey == "elevation_deg" else ", camera %g deg" % el
            for who, key, dash, col in (("three.js", "three_rel_rmse", "solid", "#d62728"), (lab, "lab_rel_rmse", "dash", "#1f77b4"),
                                        ("reference's own", "reference_own_error", "dot", "#888")):
                xs, ys = [r[xkey] for r in cs], [max(r[key], FLOOR) for r in cs]
                ax.plot(xs, ys, linestyle={"solid": "-", "dash": "--", "dot": ":"}[dash], color=col,
                        marker=MARKERS[i % len(MARKERS)], label=who + tag)
                data.append({"type": "scatter", "mode": "lines+markers", "name": who + tag, "x": xs, "y": ys,
                             "text": ["%s%s<br>%s %g<br>rel RMSE %.3g (reference's own %.2g), %d px" % (
                                 e(who), e(tag), xkey.replace("_deg", " (deg)"), r[xkey], r[key], r["reference_own_error"],
                                 r["pixels"]) for r in cs],
                             "hovertemplate": "%{text}<extra></extra>",
                             "line": {"dash": dash, "color": col}, "marker": {"symbol": ["circle", "square", "diamond"][i % 3]}})
        ptitle = "%s vs the lab's %s" % (PEER_LIGHTS[k], lab)
        log_axes(ax, x=False)
        ax.set_title(ptitle, fontsize=9)
        ax.set_xlabel("roughness" if xkey == "roughness" else "camera elevation, degrees", fontsize=8)
        ax.set_ylabel("relative RMSE, linear (object pixels)", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.legend(fontsize=6)
        panels.append({"data": data, "layout": {
            "title": {"text": e(ptitle), "font": {"size": 12}},
            "xaxis": {"title": {"text": "roughness" if xkey == "roughness" else "camera elevation, degrees", "font": {"size": 11}}},
            "yaxis": {"type": "log", "title": {"text": "relative RMSE (object pixels)", "font": {"size": 11}}},
            "margin": {"l": 60, "r": 10, "t": 30, "b": 45}, "showlegend": True, "legend": {"font": {"size": 9}},
            "hovermode": "closest", "height": 360}})
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    save(fig, os.path.join(out, "charts", stem))
    spec = {"id": stem, "title": title, "panels": panels, "cases": [], "legend": [], "basis": 390}
    note = ("three.js %s (pinned) in headless Chromium, %dx%d, its MeshStandardMaterial; red: three.js, blue dashed: the "
            "lab's technique on the same cell, grey dotted: the reference's own error (%s). From `shadelab bench peers`." % (
                doc["three_version"], doc["size"][0], doc["size"][1], doc.get("measure", "")))
    return [(title, stem, spec, note)]


# ------------------------------------------------------------------------------ the page
PAGE_CSS = """body{font-family:sans-serif;margin:0 auto;padding:0 16px;max-width:1240px;line-height:1.3}
h1{font-size:24px;margin:10px 0 4px}.answers td{padding:2px 5px}.answers small{font-size:11px}
img{max-width:100%;height:auto}table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:2px 6px}
th{background:#eee}th.sort{cursor:pointer}.scroll{overflow-x:auto;max-width:100%}code{background:#f4f4f4}
abbr{text-decoration:underline dotted;cursor:help}nav{background:#f6f6f6;padding:6px 10px;font-size:13px}
nav a{margin-right:10px}.answers td{vertical-align:top}.answers small{color:#555}
.panels{display:flex;flex-wrap:wrap;gap:4px}.panel{flex:1 1 380px;min-width:300px;max-width:100%}
.heat .panel{flex:1 1 290px;min-width:240px}.legend span{margin-right:12px;font-size:12px;white-space:nowrap}
.legend i{display:inline-block;width:10px;height:10px;margin-right:3px}.shown{border:1px solid #ccc;padding:6px;margin:4px 0;
display:none}.shown img{width:32%;margin-right:1%;image-rendering:pixelated}.broken{color:#b00;font-weight:bold}
td.near{background:#ffe9a8}.imgs img{width:32%;margin-right:1%}.bar{height:12px;width:100%;
background:linear-gradient(to right,#30123b,#4686fb,#1ae4b6,#a2fc3c,#fabb39,#e4460a,#7a0403)}
details>summary{cursor:pointer;font-weight:bold;margin:8px 0}h2{border-bottom:1px solid #ddd;margin-top:1.4em}"""

# The page's script: draws each chart from its data file, shows a clicked case's images, sorts the
# table. window.shadelabCharts holds each chart's state for tests/report_browser_test.py.
PAGE_JS = r"""
window.shadelabCharts = window.shadelabCharts || {};
function shadelabChart(spec) {
  const box = document.getElementById(spec.id);
  if (!box) { console.error('shadelab: no place for chart ' + spec.id); return; }
  const state = {panels: 0, drawn: 0, cases: (spec.cases || []).length};  // cases: points a click opens
  window.shadelabCharts[spec.id] = state;
  const row = box.querySelector('.panels');
  const shown = box.querySelector('.shown');
  if (spec.legend && spec.legend.length) {
    box.querySelector('.legend').innerHTML = spec.legend.map(([n, c]) =>
      `<span><i style="background:${c}"></i>${n}</span>`).join('');
  }
  // Every panel's place first, then the plots: each is sized to its place in the finished row.
  const divs = spec.panels.map(() => {
    const div = document.createElement('div');
    div.className = 'panel';
    if (spec.basis) { div.style.flex = `1 1 ${spec.basis}px`; div.style.minWidth = `${spec.basis - 10}px`; }
    row.appendChild(div);
    return div;
  });
  spec.panels.forEach((p, k) => {
    const div = divs[k];
    state.panels++;
    Plotly.newPlot(div, p.data, p.layout, {responsive: true, displayModeBar: false}).then(() => { state.drawn++; });
    div.on('plotly_click', ev => {
      const pt = ev.points[0];
      if (pt.customdata === undefined) return;
      const c = spec.cases[pt.customdata];
      shown.style.display = 'block';
      shown.innerHTML = `<b>${c.label}</b> on ${c.env}: ${c.figures}<br>` + (c.images ?
        `<img src="${c.images[0]}" title="technique" alt="technique"><img src="${c.images[1]}" title="reference" alt="reference">` +
        `<img src="${c.images[2]}" title="error" alt="error"><br><small>technique | reference | error (log10 relative ` +
        `error, 1e-5 blue to 1 red; grey: not the object)</small>` : '<small>no images for this case in bench.json</small>');
    });
  });
}
window.addEventListener('load', () => {
  document.querySelectorAll('.chart').forEach(b => {
    if (!window.shadelabCharts[b.id]) {
      b.querySelector('.panels').innerHTML = '<p class="broken">This chart\'s data (' + b.dataset.src +
        ') did not load or is broken.</p>';
      console.error('shadelab: chart ' + b.id + ': its data file ' + b.dataset.src + ' did not run');
    }
  });
});
function sortBy(c){const t=document.getElementById('t').tBodies[0];const rows=[...t.rows];
const asc=t.dataset.col==c&&t.dataset.dir!='asc';t.dataset.col=c;t.dataset.dir=asc?'asc':'desc';
rows.sort((a,b)=>{const x=a.cells[c].textContent,y=b.cells[c].textContent;const nx=parseFloat(x),ny=parseFloat(y);
const r=(!isNaN(nx)&&!isNaN(ny))?nx-ny:x.localeCompare(y);return asc?r:-r;});rows.forEach(r=>t.appendChild(r));}
"""


def chart_box(stem, title, static, note=""):
    """A chart's place on the page: its title, its panels (drawn by its data file), the clicked
    case's images, and its static PNG/SVG."""
    links = "; ".join("%s <a href='charts/%s.png'>PNG</a> <a href='charts/%s.svg'>SVG</a>" % (
        e(static_name(s)), e(s), e(s)) for s in static)
    return ("<div class='chart' id='%s' data-src='charts/%s.js'><h3>%s</h3><div class='legend'></div><div class='panels'></div>"
            "<div class='shown'></div><p><small>%s static, for slides: %s</small></p></div>"
            "<script src='charts/%s.js'></script>") % (e(stem), e(stem), e(title), e(note) + (" " if note else ""), links, e(stem))


def static_name(stem):
    """A static chart's name on the page, from its file stem."""
    for end, name in (("-time-rel_rmse", "against time, rel RMSE"), ("-time-display_rmse", "against time, display RMSE"),
                      ("-time", "against time"), ("-memory-compact", "against size, up to 256 floats"),
                      ("-memory", "against size")):
        if stem.endswith(end):
            return name
    return "the chart" if stem.startswith("peers") else "the maps"


def budget_for(key, metric):
    return BUDGETS.get(key, BUDGETS[metric])


def answers(doc, rows, charts, extra=""):
    """The first screen: per chart, the cheapest case within the error budget (the advisor's rule:
    the figure plus the reference's own error within it, by total time) and the most accurate
    within the frame budget, on the configured material."""
    out = ["<table class='answers'><tr><th>question (chart)</th><th>error budget <small>(hover: why)</small></th>"
           "<th>cheapest within it (%s)</th><th>most accurate within %s ms a frame</th></tr>" % (
               tip("total time", "total_ms"), "%g" % FRAME_BUDGET_MS)]
    for c in charts:
        key, metric, env, sel, stem, title = c["key"], c["metric"], c["env"], c["base"], c["stem"], c["title"]
        ref_key = METRICS[metric][1]
        budget, why = budget_for(key, metric)
        ok = sorted([r for r in sel if not r["exact"] and r[metric] + r[ref_key] <= budget],
                    key=lambda r: (total_ms(r), r[metric]))
        fast = sorted([r for r in sel if not r["exact"] and frame_ms(r) <= FRAME_BUDGET_MS], key=lambda r: (r[metric], total_ms(r)))
        unit = " codes" if metric == "display_rmse" else ""
        best = min((r for r in sel if not r["exact"]), key=lambda r: (r[metric], total_ms(r)), default=None)
        quickest = min((r for r in sel if not r["exact"]), key=lambda r: (frame_ms(r), r[metric]), default=None)

        def cell(pick, r, none, instead=None):
            # data-pick and data-case: what tests/report_test.sh compares with `shadelab advise`.
            if r is None and instead is not None:
                return cell(pick + "-none", instead, None)[:-5] + "<br><small><i>%s</i></small></td>" % none
            if r is None:
                return "<td data-pick='%s-none'><small>%s</small></td>" % (pick, none)
            im = c["ims"].get((r["technique"], env, r["param"], r["value"]))
            img = " · <a href='%s'>images</a>" % e(im["render"]) if im else ""
            return ("<td data-pick='%s' data-chart='%s' data-case='%s'><b>%s</b><br><small>%s %.3g%s (reference's own %.2g), "
                    "total %.3g ms (frame %.3g), %d bytes · <a href='#%s'>chart</a>%s</small></td>") % (
                pick, e(stem), e(json.dumps([r["technique"], r["param"], r["value"]])), e(label(r)), tip(SHORT[metric], metric),
                r[metric], unit, r[ref_key], total_ms(r), frame_ms(r), r["bytes"], e(stem), img)
        out.append("<tr><td><a href='#%s'>%s</a></td><td>%s <abbr title='%s'>&le; %g%s</abbr></td>%s%s</tr>" % (
            e(stem), e(title), tip(SHORT[metric], metric), e(why), budget, unit,
            cell("cheapest", ok[0] if ok else None, "nothing within the budget: above, the most accurate", best),
            cell("accurate", fast[0] if fast else None, "no frame within the budget: above, the quickest", quickest)))
    out.append(extra + "</table>")
    return "".join(out)


def area_light_answers(out):
    """The first screen's rows for `bench area-lights`, per light kind: the cheapest approximation
    whose worst display RMSE over every cell plus the reference's own there is within the budget
    (the rule of `shadelab advise --kind area-lights`), and the most accurate (worst cell) whose GL
    frame is within AREA_FRAME_BUDGET times a point light's."""
    doc = sub_bench(out, "area-lights")
    if doc is None:
        return ""
    budget = BUDGETS["display_rmse"][0]
    picks = {}
    for r in doc["rows"]:
        if r["table"] == "area_lights":
            p = picks.setdefault((r["light"], r["case"]), {"worst": 0.0, "ref": 0.0, "over": None})
            p["worst"] = max(p["worst"], r["display_rmse"])
            p["ref"] = max(p["ref"], r["ref_display_rmse"])
    for r in doc["rows"]:
        if r["table"] == "area_lights_frame" and (r["light"], r["case"]) in picks:
            picks[(r["light"], r["case"])]["over"] = r["over_point"]
    out_rows = []
    for light in dict.fromkeys(k[0] for k in picks):
        mine = [(c, p) for (l, c), p in picks.items() if l == light]
        timed = [(c, p) for c, p in mine if p["over"] is not None]
        ok = sorted([(c, p) for c, p in timed if p["worst"] + p["ref"] <= budget], key=lambda x: x[1]["over"])
        fast = sorted([(c, p) for c, p in timed if p["over"] <= AREA_FRAME_BUDGET], key=lambda x: x[1]["worst"])

        def cell(x, none, instead=None):
            if x is None and instead is not None:
                return cell(instead, None)[:-5] + "<br><small><i>%s</i></small></td>" % none
            if x is None:
                return "<td><small>%s</small></td>" % none
            c, p = x
            return ("<td><b>%s</b><br><small>worst %s %.3g codes over every cell (reference's own %.2g); frame %s x a point "
                    "light's · <a href='#area-lights-map-%s-plane'>maps</a></small></td>") % (
                e(c), tip("display RMSE", "display_rmse"), p["worst"], p["ref"],
                "%.2f" % p["over"] if p["over"] is not None else "?", e(light))
        out_rows.append("<tr><td><a href='#area-lights-map-%s-plane'>specular from a %s light: which approximation "
                        "(<code>bench area-lights</code>)</a></td><td>worst %s <abbr title='%s'>&le; %g codes</abbr><br>"
                        "<small>frame &le; %g x a point light's</small></td>%s%s</tr>" % (
                            e(light), e(light), tip("display RMSE", "display_rmse"), e(BUDGETS["display_rmse"][1]), budget,
                            AREA_FRAME_BUDGET,
                            cell(ok[0] if ok else None, "nothing within the budget: above, the most accurate",
                                 min(timed, key=lambda x: x[1]["worst"], default=None)),
                            cell(fast[0] if fast else None, "no frame within the budget: above, the quickest",
                                 min(timed, key=lambda x: x[1]["over"], default=None))))
    return "".join(out_rows)


def main(out):
    t0 = time.monotonic()
    here = os.path.dirname(os.path.abspath(__file__))
    media = os.path.join(os.path.dirname(here), "media")
    os.makedirs(os.path.join(out, "charts"), exist_ok=True)
    if not os.path.exists(PLOTLY_JS):
        sys.exit("report.py: %s is missing: install python3-plotly (scripts/setup.sh)" % PLOTLY_JS)
    shutil.copyfile(PLOTLY_JS, os.path.join(out, "plotly.js"))
    drawings = Drawings()  # the static figures, drawn at the end
    maps = area_light_maps(out, drawings) + split_sum_maps(out, drawings)
    peers = peers_chart(out)
    for _, stem, spec, _ in peers:
        write_chart_data(out, stem, spec)
    has_bench = os.path.exists(os.path.join(out, "bench.json"))
    maps += ltc_residual_maps(out, media, drawings) if has_bench or maps else []
    for _, stem, spec, _ in maps:
        write_chart_data(out, stem, spec)
    doc = {"rows": [], "techniques": {}, "images": [], "settings": {}}
    if has_bench:
        with open(os.path.join(out, "bench.json")) as f:
            doc = json.load(f)
    rows = doc["rows"]
    ims = case_images(doc) if has_bench else {}
    materials = material_params(doc)
    exponent = doc["techniques"].get("glossy-cube", {}).get("params", {}).get("exponent", "?")
    charts = []
    charted = set()
    fronts = []  # (env, the irradiance front of floats against error, its measure)
    for env in sorted({r["env"] for r in rows}):
        for key, question, names, metric in questions(doc):
            # An exact technique's figure is its GPU image against its own twin: it answers no
            # question of accuracy, so it is listed under "Not charted", not drawn at float noise.
            sel = [r for r in rows if r["env"] == env and r["technique"] in names and not r["exact"]]
            if not sel:
                continue
            charted |= {r["technique"] for r in sel}
            title = question.format(exponent=exponent) + " (%s)" % env
            stem = "%s-%s" % (key, env)
            base = os.path.join(out, "charts", stem)
            other = "rel_rmse" if metric == "display_rmse" else "display_rmse"
            panels = panels_of(sel, materials)
            xt = "total time: precompute + one frame, ms (osmesa, %s)" % doc["settings"]["size"]
            left = drawings.add(lambda a=(panels, total_ms, xt, title, metric), base=base: saved(chart_figure(*a), base + "-time"),
                                weight=len(panels))
            drawings.add(lambda a=(panels, total_ms, xt, title, other), base=base, other=other:
                         saved(chart_figure(*a), base + "-time-" + other), weight=len(panels))
            static = [stem + "-time", stem + "-time-" + other, stem + "-memory"]
            if key == "irradiance":
                ticks = sorted({floats_of(r) for r in sel})
                drawings.add(lambda a=(panels, floats_of, "representation size, floats (4 bytes each)",
                                       title + ": error against size", metric), ticks=ticks, base=base:
                             saved(chart_figure(*a, xticks=ticks), base + "-memory"), weight=len(panels))
                drawings.add(lambda a=(panels, floats_of, "representation size, floats (4 bytes each)",
                                       title + ": error against size, up to 256 floats", metric), ticks=ticks, base=base:
                             saved(chart_figure(*a, xticks=ticks, xmax=256), base + "-memory-compact"), weight=len(panels))
                static.append(stem + "-memory-compact")
                fronts.append((env, pareto(sel, floats_of, metric), metric))
            else:
                drawings.add(lambda a=(panels, lambda r: max(r["bytes"], 1), "representation size, bytes (1 = none)", title, metric),
                             base=base: saved(chart_figure(*a), base + "-memory"), weight=len(panels))
            spec = plotly_chart(stem, title, panels, total_ms, xt, metric, env, ims)
            write_chart_data(out, stem, spec)
            base_rows = panels[0][1] if panels and panels[0][0].startswith("as configured") else sel
            charts.append({"key": key, "metric": metric, "env": env, "base": base_rows, "stem": stem, "title": title,
                           "static": static, "ims": ims, "left": left, "panels": len(panels)})

    drawn = drawings.run()
    for c in charts:
        c["left"] = drawn[c["left"]]

    parts = ["<!doctype html><html><head><meta charset='utf-8'><meta name='viewport' content='width=device-width'>"
             "<title>shadelab: speed against accuracy</title><style>%s</style>" % PAGE_CSS,
             "<script src='plotly.js'></script><script>%s</script></head><body>" % PAGE_JS,
             "<h1>shadelab: speed against accuracy</h1>"]
    disp = doc.get("display", {})
    if has_bench:
        parts.append("<p><small>%s; frames %s, median of %d GL frames a case; display: exposure %s EV, %s tone map; "
                     "references at quality %s. Figures: see <a href='#how'>how to read this</a>.</small></p>" % (
                         e(", ".join(sorted({r['env'] for r in rows}))), e(doc["settings"]["size"]), doc["settings"]["frames"],
                         e(disp.get("exposure_ev", "?")), e(disp.get("tonemap", "?")), e(doc.get("reference_quality", "?"))))
    nav = [("answers", "Answers"), ("how", "How to read this"), ("charts", "Charts"), ("maps", "Error maps")]
    if peers:
        nav.append(("peers", "Other renderers"))
    if has_bench:
        nav += [("refs", "References' own error"), ("all", "All measurements"), ("techniques", "Techniques' images")]
    parts.append("<nav><b>Contents:</b> %s</nav>" % " ".join("<a href='#%s'>%s</a>" % k for k in nav))
    if has_bench:
        parts.append("<h2 id='answers'>Answers</h2><p><small>Per question, on the configured material: the cheapest case "
                     "whose figure plus its reference's own error is within the budget (the rule of <code>shadelab advise"
                     "</code>), and the most accurate whose one GL frame is within %g ms (osmesa, %s). Exact techniques "
                     "are not ranked (their figure is the GPU against the CPU twin).</small></p>" % (
                         FRAME_BUDGET_MS, e(doc["settings"]["size"])))
        parts.append(answers(doc, rows, charts, area_light_answers(out)))
    if maps:
        parts.append("<p>Error maps: %s.</p>" % ", ".join("<a href='#%s'>%s</a>" % (e(s), e(t)) for t, s, _, _ in maps))
    missing = [n for n in ("area-lights", "split-sum") if not os.path.exists(os.path.join(out, n + ".json"))]
    if missing:
        parts.append("<p><small>Not in this report: %s (run <code>shadelab bench %s --json %s/%s.json</code>, then "
                     "<code>bench/report.py %s</code>).</small></p>" % (
                         ", ".join(missing), missing[0], e(out), missing[0], e(out)))

    parts.append("<h2 id='how'>How to read this</h2><p>Each chart: error against cost, log-log; lower left wins; the dashed "
                 "line is the Pareto front (a point on it is the cheapest for its error); the dotted line the reference's "
                 "own error; a grey ring (static charts) a figure under %sx it. Hover a point for its case and figures, "
                 "click it for its technique | reference | error images. A swept material (a roughness, an exponent) is "
                 "another thing rendered: its own panel, its own front.</p><details><summary>The figures</summary><ul>%s</ul>"
                 "<p>%s</p></details>" % (
                     doc.get("well_above", 3), "".join("<li><b>%s</b>: %s</li>" % (e(k), e(v)) for k, v in FIELDS.items()),
                     e(doc.get("error_definition", ""))))

    parts.append("<h2 id='charts'>Charts</h2>")
    if charts:
        parts.append("<p>%s</p>" % " · ".join("<a href='#%s'>%s</a>" % (e(c["stem"]), e(c["title"])) for c in charts))
    uncharted = sorted({r["technique"] for r in rows} - charted)
    asked = set().union(*[names for _, _, names, _ in questions(doc)]) if rows else set()
    exact = [t for t in uncharted if t in asked]
    unasked = [t for t in uncharted if t not in asked]
    if exact:
        parts.append("<p><small>Not charted (exact, their figure is the GPU against the CPU twin): %s.</small></p>" %
                     e(", ".join(exact)))
    for name, why in sorted(doc.get("not_measured", {}).items()):
        parts.append("<p><small>Not measured: %s (%s; <code>shadelab bench area-lights</code> measures the area-light "
                     "techniques).</small></p>" % (e(name), e(why)))
    if unasked:
        parts.append("<p><small>Not charted (they name no question in the registry: visualisations): %s.</small></p>" %
                     e(", ".join(unasked)))
    for c in charts:
        note = "%d panels, one front each." % c["panels"] if c["panels"] > 1 else ""
        if c["left"]:
            note += " Front points not named on the static chart (no room): %s." % ", ".join(c["left"])
        parts.append(chart_box(c["stem"], c["title"], c["static"], note))
    if fronts:
        parts.append("<details><summary>The fewest numbers: irradiance, size against error</summary><p>Per environment, the "
                     "settings no other setting beats on both size (floats) and error; <code>shadelab advise --kind irradiance "
                     "--minimise bytes --max-error E</code> names the smallest within a budget.</p>")
        for env, front, metric in fronts:
            parts.append("<h3>%s</h3><table><tr><th>floats</th><th>setting</th><th>%s</th><th>reference's own</th></tr>" % (
                e(env), tip(metric, metric)))
            for r in front:
                parts.append("<tr><td>%g</td><td>%s</td><td>%.4g</td><td>%.2g</td></tr>" % (
                    floats_of(r), e(label(r)), r[metric], r[METRICS[metric][1]]))
            parts.append("</table>")
        parts.append("</details>")

    if peers:
        parts.append("<h2 id='peers'>Other renderers</h2>")
        for title, stem, _, note in peers:
            parts.append(chart_box(stem, title, [stem], note))
    parts.append("<h2 id='maps'>Error maps</h2>")
    if not maps:
        parts.append("<p>None in this report.</p>")
    for title, stem, _, note in maps:
        parts.append(chart_box(stem, title, [stem], note).replace("class='chart'", "class='chart heat'"))

    if has_bench:
        parts.append(tables(doc, rows))
    parts.append("<p><small>Written by bench/report.py in %.1f s.</small></p></body></html>" % (time.monotonic() - t0))
    with open(os.path.join(out, "index.html"), "w") as f:
        f.write("\n".join(parts))


def tables(doc, rows):
    """The references' own error, every measurement (sortable), and each technique's images: folded."""
    parts = ["<h2 id='refs'>References: their own error</h2><details><summary>The table</summary><p>Each reference "
             "(quality %s) against itself at quality %s, on the object's pixels of every %s-th pixel of every %s-th row, "
             "with the same figures.</p><div class='scroll'><table><tr><th>technique</th><th>env</th><th>ref rel RMSE</th>"
             "<th>ref p99 rel</th><th>ref display RMSE</th><th>pixels</th><th>render ms</th></tr>" % (
                 doc.get("reference_quality", "?"), doc.get("check_quality", "?"), doc.get("check_stride", "?"),
                 doc.get("check_stride", "?"))]
    seen = set()
    for r in rows:
        k = (r["technique"], r["env"], r["value"] if r["param"] and r["reference_ms"] > 0 else "")
        if r["exact"] or k in seen or (r["param"] and r["reference_ms"] == 0):
            continue
        seen.add(k)
        parts.append("<tr><td>%s</td><td>%s</td><td>%.3g</td><td>%.3g</td><td>%.3g</td><td>%d</td><td>%s</td></tr>" % (
            e(label(r) if r["param"] else r["technique"]), e(r["env"]), r["ref_rel_rmse"], r["ref_p99_rel"],
            r["ref_display_rmse"], r["ref_pixels"], "cached" if r["reference_cached"] else "%.0f" % r["reference_ms"]))
    parts.append("</table></div></details>")
    parts.append("<h2 id='all'>All measurements</h2><details><summary>%d cases, click a column to sort</summary>"
                 "<div class='scroll'><table id='t'><thead><tr>" % len(rows))
    cols = ["technique", "family", "env", "param", "value", "precompute_ms", "frame_ms_osmesa", "frame_ms_egl", "cpu_ms",
            "bytes", "pixels", "rel_rmse", "ref_rel_rmse", "display_rmse", "ref_display_rmse", "p99_rel", "max_rel",
            "max_abs_over_peak", "display_max", "frame_rel_rmse", "twin_verdict"]
    near = {"rel_rmse": "rel_near_reference", "display_rmse": "display_near_reference"}
    # Each column's meaning: the report's own words, else bench.json's "fields" (the one vocabulary,
    # src/report/bench_doc.cpp, for every key of the row table src/report/measurement_row.cpp).
    meaning = {**doc.get("fields", {}), **FIELDS}
    parts += ["<th class='sort' onclick='sortBy(%d)'%s>%s</th>" % (
        i, " title='%s'" % e(meaning[c]) if c in meaning else "", e(c)) for i, c in enumerate(cols)]
    parts.append("</tr></thead><tbody>")
    for r in rows:
        cells = []
        for c in cols:
            v = r[c]
            cls = " class='near'" if c in near and r[near[c]] else ""
            cells.append("<td%s>%s</td>" % (cls, ("%.4g" % v) if isinstance(v, float) else e(str(v))))
        parts.append("<tr>%s</tr>" % "".join(cells))
    parts.append("</tbody></table></div></details><h2 id='techniques'>Techniques</h2><details><summary>Each technique's "
                 "render, reference and error at its defaults</summary>")
    for im in doc["images"]:
        t = doc["techniques"][im["technique"]]
        r = next(x for x in rows if x["technique"] == im["technique"] and x["env"] == im["env"] and not x["param"])
        parts.append("<h3 id='img-%s-%s'>%s on %s</h3><p>%s. <code>%s</code></p>" % (
            e(im["technique"]), e(im["env"]), e(im["technique"]), e(im["env"]), e(t["summary"]), e(t["formula"])))
        parts.append("<div class='imgs'><img src='%s' title='technique' loading='lazy'><img src='%s' title='reference' "
                     "loading='lazy'><img src='%s' title='error' loading='lazy'></div>" % (im["render"], im["reference"], im["error"]))
        parts.append("<div style='width:32%;margin-left:66%'><div class='bar'></div>"
                     "<small>relative error 1e-5 &rarr; 1 (log); grey: not the object</small></div>")
        ref = ("its reference at quality %s" % r["reference_quality"]) if t["has_reference"] else \
            "its CPU twin (the technique is exact)"
        parts.append("<p>technique | reference (%s) | error heatmap. Over %d object pixels: rel RMSE %.4g (reference's "
                     "own %.2g), display RMSE %.3g code values (reference's own %.2g), p99 rel %.4g, max rel %.4g; "
                     "whole frame rel RMSE %.4g; frame %.2f ms (osmesa), %.2f ms (CPU twin); precompute %.1f ms; "
                     "%d bytes.</p>" % (
                         e(ref), r["pixels"], r["rel_rmse"], r["ref_rel_rmse"], r["display_rmse"], r["ref_display_rmse"],
                         r["p99_rel"], r["max_rel"], r["frame_rel_rmse"], frame_ms(r), r["cpu_ms"], r["precompute_ms"],
                         r["bytes"]))
    parts.append("</details>")
    return "\n".join(parts)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: report.py OUT_DIR")
    main(sys.argv[1])
