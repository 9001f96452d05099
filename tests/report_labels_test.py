#!/usr/bin/python3
"""The static charts' point labels never collide: bench/report.py's charts, drawn from the rows of
a real bench (tests/data/report-labels.json: the mirror, split-sum and area-specular questions),
have no two labels whose boxes (matplotlib's renderer's text extents) overlap, every label inside
its panel, each front point named or listed as left out, one panel per swept material. And the
check can fail: the same rows drawn the old way (every swept point and every front point named)
must collide.

Usage: report_labels_test.py SOURCE_DIR. Prints "N passed, M failed"; exit 0 when none failed."""
import json
import os
import sys

src = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
sys.path.insert(0, os.path.join(src, "bench"))
import report  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

passed = failed = 0


def check(ok, what, detail=""):
    global passed, failed
    if ok:
        passed += 1
        print("ok   - " + what)
    else:
        failed += 1
        print("FAIL - %s%s" % (what, (": " + str(detail)) if detail else ""))


def old_chart(rows, cost, metric):
    """The chart as it was drawn before labels were placed: one front across every material, each
    swept point named by its value, each front point by its case."""
    fig, ax = plt.subplots(figsize=(9, 6), dpi=report.DPI)
    y = lambda r: max(r[metric], report.FLOOR)  # noqa: E731
    for t in sorted({r["technique"] for r in rows}):
        for r in rows:
            if r["technique"] == t and r["param"]:
                ax.annotate("%s=%s" % (r["param"], r["value"]), (cost(r), y(r)), fontsize=6, xytext=(3, -8),
                            textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    for r in rows:
        ax.plot([cost(r)], [y(r)], "o")
    for r in report.pareto(rows, cost, metric):
        ax.annotate(report.label(r), (cost(r), y(r)), fontsize=7, xytext=(4, 4), textcoords="offset points")
    fig.tight_layout()
    return fig


def main():
    with open(os.path.join(src, "tests", "data", "report-labels.json")) as f:
        fx = json.load(f)
    materials = {tuple(m) for m in fx["materials"]}
    for key, title, names, metric in report.questions(fx):
        rows = [r for r in fx["rows"] if r["technique"] in names and not r["exact"]]
        panels = report.panels_of(rows, materials)
        swept = {(r["param"], r["value"]) for r in rows if (r["technique"], r["param"]) in materials}
        check(len(panels) == (1 if any((r["technique"], r["param"]) not in materials for r in rows) else 0) + len(swept),
              "%s: one panel per swept material (%d) and one as configured" % (key, len(swept)), [p[0] for p in panels])
        for other in (metric, "rel_rmse" if metric == "display_rmse" else "display_rmse"):
            fig, left = report.chart_figure(panels, report.total_ms, "total ms", title, other)
            boxes = report.label_boxes(fig)
            pairs = report.colliding_labels(fig)
            check(boxes and not pairs, "%s (%s): %d labels drawn, none overlapping" % (key, other, len(boxes)), pairs[:5])
            outside = []
            renderer = fig.canvas.get_renderer()
            for ax in fig.axes:
                frame = ax.get_window_extent(renderer)
                for t in ax.texts:
                    b = t.get_window_extent(renderer)
                    if b.x0 < frame.x0 or b.x1 > frame.x1 or b.y0 < frame.y0 or b.y1 > frame.y1:
                        outside.append(t.get_text())
            check(not outside, "%s (%s): every label inside its panel" % (key, other), outside[:5])
            fronts = [report.label(r) for _, prs in panels for r in report.pareto(prs, report.total_ms, other)]
            named = {t for t, _ in boxes}
            check(all(n in named or n in left for n in fronts), "%s (%s): each front point named or listed as left out "
                  "(%d named, %d left out)" % (key, other, len(named), len(left)))
            plt.close(fig)
        fig = old_chart(rows, report.total_ms, metric)
        pairs = report.colliding_labels(fig)
        check(len(pairs) > 0, "%s drawn the old way: the check finds %d overlapping label pairs (e.g. %s)" % (
            key, len(pairs), pairs[:1]))
        plt.close(fig)
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed or not passed else 0


if __name__ == "__main__":
    sys.exit(main())
