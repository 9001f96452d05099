#!/usr/bin/python3
"""Charts and the HTML report of a `shadelab bench` run: bench/report.py OUT_DIR.

Reads OUT_DIR/bench.json; writes OUT_DIR/charts/*.png|svg (matplotlib, Debian's python3-matplotlib)
and OUT_DIR/index.html (static, offline, one folder)."""
import html
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FLOOR = 1e-7  # error axis floor: exact techniques (error ~ float noise) sit here


def frame_ms(r):
    for k in ("frame_ms_osmesa", "frame_ms_egl", "cpu_ms"):
        if r[k] >= 0:
            return r[k]
    return r["cpu_ms"]


def total_ms(r):
    """Precompute once plus one frame: what a scene pays to use the technique."""
    return max(r["precompute_ms"], 0) + frame_ms(r)


def pareto(rows, cost):
    front = []
    for r in rows:
        if not any(cost(o) <= cost(r) and o["rel_rmse"] <= r["rel_rmse"] and
                   (cost(o) < cost(r) or o["rel_rmse"] < r["rel_rmse"]) for o in rows if o is not r):
            front.append(r)
    return sorted(front, key=cost)


def label(r):
    return r["technique"] + ("" if not r["param"] else " %s=%s" % (r["param"], r["value"]))


def chart(rows, cost, xlabel, title, path):
    fig, ax = plt.subplots(figsize=(8, 5.5))
    techs = sorted({r["technique"] for r in rows})
    cmap = plt.get_cmap("tab20")
    for i, t in enumerate(techs):
        mine = [r for r in rows if r["technique"] == t]
        exact = bool(mine) and mine[0]["exact"]
        ax.plot([cost(r) for r in mine], [max(r["rel_rmse"], FLOOR) for r in mine], "x" if exact else "o",
                color=cmap(i % 20), label=t + (" (exact)" if exact else ""), markersize=5 if exact else 4)
        # One line per swept parameter, through the defaults.
        base = [r for r in mine if not r["param"]]
        for p in sorted({r["param"] for r in mine if r["param"]}):
            pts = sorted(base + [r for r in mine if r["param"] == p], key=cost)
            ax.plot([cost(r) for r in pts], [max(r["rel_rmse"], FLOOR) for r in pts], "-", color=cmap(i % 20),
                    linewidth=0.8)
    # Exact techniques are their own reference: their error is the GPU/CPU difference, not an
    # approximation's, so they are drawn but kept off the front.
    front = pareto([r for r in rows if not r["exact"]], cost)
    ax.plot([cost(r) for r in front], [max(r["rel_rmse"], FLOOR) for r in front], "k--", linewidth=1.2,
            label="Pareto front", zorder=5)
    for r in front:
        ax.annotate(label(r), (cost(r), max(r["rel_rmse"], FLOOR)), fontsize=7, xytext=(4, 4),
                    textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("relative RMSE against the exact reference")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(path + "." + ext, dpi=110)
    plt.close(fig)


def main(out):
    with open(os.path.join(out, "bench.json")) as f:
        doc = json.load(f)
    rows = doc["rows"]
    os.makedirs(os.path.join(out, "charts"), exist_ok=True)
    charts = []
    for env in sorted({r["env"] for r in rows}):
        for fam in sorted({r["family"] for r in rows}):
            sel = [r for r in rows if r["env"] == env and r["family"] == fam]
            if not sel:
                continue
            base = "%s-%s" % (fam, env)
            chart(sel, total_ms, "total time: precompute + one frame, ms (osmesa, %s)" % doc["size"],
                  "%s on %s: error against time" % (fam, env),
                  os.path.join(out, "charts", base + "-time"))
            chart(sel, lambda r: max(r["bytes"], 1), "representation size, bytes (1 = none)",
                  "%s on %s: error against memory" % (fam, env), os.path.join(out, "charts", base + "-memory"))
            charts += ["charts/%s-time.png" % base, "charts/%s-memory.png" % base]
    e = html.escape
    parts = ["<!doctype html><html><head><meta charset='utf-8'><title>shadelab: speed against accuracy</title>",
             "<style>body{font-family:sans-serif;margin:1.5em;max-width:1400px}img{max-width:100%}"
             "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:2px 6px}"
             "th{cursor:pointer;background:#eee}.imgs img{width:32%}.bar{height:12px;width:100%;"
             "background:linear-gradient(to right,#30123b,#4686fb,#1ae4b6,#a2fc3c,#fabb39,#e4460a,#7a0403)}"
             "code{background:#f4f4f4}</style></head><body>",
             "<h1>shadelab: speed against accuracy</h1>",
             "<p>%s. Frames %s, median of %d GL frames per case. Error: %s.</p>" % (
                 e(", ".join(sorted({r['env'] for r in rows}))), e(doc["size"]), doc["frames"], e(doc["error_definition"])),
             "<h2>Charts</h2><div>"]
    parts += ["<a href='%s'><img src='%s' style='width:49%%'></a>" % (c.replace(".png", ".svg"), c) for c in charts]
    parts.append("</div><h2>All measurements</h2><p>Click a column to sort.</p><table id='t'><thead><tr>")
    cols = ["technique", "family", "env", "param", "value", "precompute_ms", "frame_ms_osmesa", "frame_ms_egl", "cpu_ms",
            "bytes", "rel_rmse", "max_rel", "p99_rel"]
    parts += ["<th onclick='sortBy(%d)'>%s</th>" % (i, e(c)) for i, c in enumerate(cols)]
    parts.append("</tr></thead><tbody>")
    for r in rows:
        cells = []
        for c in cols:
            v = r[c]
            cells.append("<td>%s</td>" % (("%.4g" % v) if isinstance(v, float) else e(str(v))))
        parts.append("<tr>%s</tr>" % "".join(cells))
    parts.append("</tbody></table><h2>Techniques</h2>")
    for im in doc["images"]:
        t = doc["techniques"][im["technique"]]
        r = next(x for x in rows if x["technique"] == im["technique"] and x["env"] == im["env"] and not x["param"])
        parts.append("<h3>%s on %s</h3><p>%s. <code>%s</code></p>" % (e(im["technique"]), e(im["env"]), e(t["summary"]),
                                                                      e(t["formula"])))
        parts.append("<div class='imgs'><img src='%s' title='technique'><img src='%s' title='reference'>"
                     "<img src='%s' title='error'></div>" % (im["render"], im["reference"], im["error"]))
        parts.append("<div style='width:32%;margin-left:66%'><div class='bar'></div>"
                     "<small>relative error 1e-5 &rarr; 1 (log)</small></div>")
        ref = "its exact reference" if t["has_reference"] else "its CPU twin (the technique is exact)"
        parts.append("<p>technique | reference (%s) | error heatmap. rel RMSE %.4g, max %.4g, p99 %.4g; frame %.2f ms "
                     "(osmesa), %.2f ms (CPU twin); precompute %.1f ms; %d bytes.</p>" % (
                         e(ref), r["rel_rmse"], r["max_rel"], r["p99_rel"], frame_ms(r), r["cpu_ms"], r["precompute_ms"],
                         r["bytes"]))
    parts.append("""<script>
function sortBy(c){const t=document.getElementById('t').tBodies[0];const rows=[...t.rows];
const asc=t.dataset.col==c&&t.dataset.dir!='asc';t.dataset.col=c;t.dataset.dir=asc?'asc':'desc';
rows.sort((a,b)=>{const x=a.cells[c].textContent,y=b.cells[c].textContent;const nx=parseFloat(x),ny=parseFloat(y);
const r=(!isNaN(nx)&&!isNaN(ny))?nx-ny:x.localeCompare(y);return asc?r:-r;});rows.forEach(r=>t.appendChild(r));}
</script></body></html>""")
    with open(os.path.join(out, "index.html"), "w") as f:
        f.write("\n".join(parts))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: report.py OUT_DIR")
    main(sys.argv[1])
