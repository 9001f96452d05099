#!/usr/bin/python3
"""The bench report (bench/report.py) in headless Chromium, offline from file://: every chart
draws with no console error and no request off the machine, the page has no sideways scroll at
1280 px, hovering a point shows its tooltip (its case named), clicking it shows the case's
technique | reference | error images (loaded), hovering a heatmap cell shows its figures. And the
check can fail: the same report with one chart's data file broken must fail.

Usage:
  report_browser_test.py SHADELAB SOURCE_DIR WORK_DIR   makes a small report (bench, bench split-sum,
                                                        bench area-lights) and checks it, then a broken copy
  report_browser_test.py --check REPORT_DIR [--shots DIR]   checks a report made elsewhere, taking
                                                        screenshots (first screen, each chart kind)
Exit 0 pass, 1 fail, 77 skipped (one line saying why: CTest's SKIP_RETURN_CODE)."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cdp  # noqa: E402

WIDTH, HEIGHT = 1280, 900  # the window the page must fit (issue: no sideways scrolling at 1280 px)
DRAW_TIMEOUT_S = 120  # every chart drawn: Plotly on a loaded 2-core machine, tens of panels

# The position of a point (or a heatmap cell) in the page, from Plotly's own axes.
POINT_JS = r"""((id, panel, trace, k) => {
  const box = document.getElementById(id);
  const gd = box.querySelectorAll('.panel')[panel];
  gd.scrollIntoView({block: 'center'});
  const fl = gd._fullLayout, tr = gd._fullData[trace];
  const xa = fl.xaxis, ya = fl.yaxis;
  let x, y;
  if (tr.type === 'heatmap') { x = xa._length / 2; y = ya._length / 2; }  // a cell in the middle
  else { x = xa.c2p(tr.x[k]); y = ya.c2p(tr.y[k]); }
  const r = gd.getBoundingClientRect();
  return {x: r.left + xa._offset + x, y: r.top + ya._offset + y, type: tr.type, name: tr.name};
})"""


def check_report(folder, shots=None, interact=True):
    """Loads the report folder's index.html; returns (passed, failures). interact=False: the
    drawing and the console only (no hovers and clicks)."""
    passed, fails = 0, []

    def check(ok, what, detail=""):
        nonlocal passed
        if ok:
            passed += 1
            print("ok   - " + what)
        else:
            fails.append(what)
            print("FAIL - %s%s" % (what, (": " + str(detail)) if detail else ""))

    profile = tempfile.mkdtemp(prefix="report-browser-")
    log = open(os.path.join(profile, "chromium.log"), "w")
    b = cdp.Browser(profile, WIDTH, HEIGHT, log=log)
    try:
        url = "file://" + os.path.abspath(os.path.join(folder, "index.html"))
        t0 = time.monotonic()
        b.navigate(url)
        ids = b.eval("[...document.querySelectorAll('.chart')].map(c => c.id)")
        # Drawn: each chart's data file ran and Plotly resolved every panel.
        end = time.monotonic() + DRAW_TIMEOUT_S
        state = {}
        while time.monotonic() < end:
            state = b.eval("Object.fromEntries([...document.querySelectorAll('.chart')].map(c => [c.id, "
                           "window.shadelabCharts[c.id] || null]))")
            # A chart whose data file did not run has no state once the page has loaded: broken, not slow.
            if all(s is None or s["drawn"] == s["panels"] for s in state.values()):
                break
            b.pump(0.5)
        print("page: %d charts drawn in %.1f s (%s)" % (sum(1 for s in state.values() if s and s["drawn"] == s["panels"]),
                                                      time.monotonic() - t0, url))
        check(len(ids) > 0, "the report has charts (%d)" % len(ids))
        for i in ids:
            s = state.get(i)
            check(bool(s) and s["panels"] > 0 and s["drawn"] == s["panels"],
                  "chart %s renders (%s panels drawn)" % (i, "%d/%d" % (s["drawn"], s["panels"]) if s else "none"))
        wide = b.eval("[...document.querySelectorAll('.chart .panel')].filter(d => d._fullLayout && "
                      "d._fullLayout.width > d.getBoundingClientRect().width + 1).map(d => d.closest('.chart').id)")
        check(not wide, "every panel's plot fits its place", sorted(set(wide or [])))
        b.pump(0.5)
        errors = b.console_errors()
        check(not errors, "no console error", errors[:5])
        off = [u for u in b.requests() if not u.startswith(("file:", "data:", "blob:", "about:"))]
        check(not off, "no request off the machine (offline from file://)", off[:5])
        sw = b.eval("document.documentElement.scrollWidth")
        check(sw <= WIDTH, "no sideways scrolling at %d px (page %d px wide)" % (WIDTH, sw))
        print("page: %d px tall at %d px" % (b.eval("document.documentElement.scrollHeight"), WIDTH))
        if shots:
            os.makedirs(shots, exist_ok=True)
            b.eval("window.scrollTo(0, 0)")
            b.pump(0.3)
            b.screenshot(os.path.join(shots, "first-screen.png"))
        shot_done = set()
        for i in ids if interact else []:
            s = state.get(i)
            if not s or s["drawn"] != s["panels"]:
                continue
            heat = b.eval("document.getElementById(%r).classList.contains('heat')" % i)
            for _ in range(3):  # the page may still move (images loading above): measure, move, look again
                b.eval(POINT_JS + "(%r, 0, 0, 0)" % i)
                b.pump(0.3)
                p = b.eval(POINT_JS + "(%r, 0, 0, 0)" % i)
                b.mouse("mouseMoved", p["x"] - 30, p["y"] - 30)
                b.mouse("mouseMoved", p["x"], p["y"])
                b.pump(0.4)
                tipx = b.eval("(() => { const t = document.getElementById(%r).querySelector('.hoverlayer .hovertext');"
                              " return t ? t.textContent : null })()" % i)
                want = "roughness" if heat else p["name"]
                if tipx and want in tipx:
                    break
            check(bool(tipx) and want in tipx, "chart %s: hovering a %s shows its tooltip" % (
                i, "cell" if heat else "point"), (tipx, p))
            if shots and not heat and "hover" not in shot_done:
                shot_done.add("hover")
                b.screenshot(os.path.join(shots, "hover-%s.png" % i))  # the viewport, the tooltip in it
            if not heat and s.get("cases"):  # a chart without cases (the peers') has no images to open
                b.mouse("mousePressed", p["x"], p["y"], button="left", clicks=1)
                b.mouse("mouseReleased", p["x"], p["y"], button="left", clicks=1)
                imgs = None
                for _ in range(20):
                    b.pump(0.25)
                    imgs = b.eval("[...document.getElementById(%r).querySelectorAll('.shown img')].map(m => "
                                  "[m.getAttribute('src'), m.complete && m.naturalWidth > 0])" % i)
                    if imgs and all(ok for _, ok in imgs):
                        break
                check(imgs is not None and len(imgs) == 3 and all(ok for _, ok in imgs),
                      "chart %s: clicking a point shows its technique | reference | error images" % i, imgs)
            kind = "heat-" + i.split("-map")[0] if heat else "chart"
            if shots and (kind not in shot_done or "reflection" in i):
                shot_done.add(kind)
                r = b.eval("(() => { const c = document.getElementById(%r); c.scrollIntoView(); const r = c.getBoundingClientRect();"
                           " return [r.top + scrollY, r.height] })()" % i)
                b.pump(0.3)
                b.screenshot(os.path.join(shots, "%s.png" % i), clip={"x": 0, "y": r[0], "width": WIDTH, "height": min(r[1], 1600)})
        b.pump(0.3)
        late = b.console_errors()[len(errors):]
        check(not late, "no console error after the hovers and clicks", late[:5])
    finally:
        b.close()
        log.close()
        shutil.rmtree(profile, ignore_errors=True)
    return passed, fails


def run(cmd, what):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        print("FAIL - %s: %s" % (what, (r.stderr or r.stdout).strip()[-400:]))
        sys.exit(1)


def main():
    if not cdp.chromium():
        print("SKIP: report browser test: chromium-headless-shell not installed (bash scripts/setup.sh --web)")
        return 77
    if len(sys.argv) >= 3 and sys.argv[1] == "--check":
        shots = sys.argv[sys.argv.index("--shots") + 1] if "--shots" in sys.argv else None
        passed, fails = check_report(sys.argv[2], shots)
        print("%d passed, %d failed" % (passed, len(fails)))
        return 1 if fails else 0
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    shadelab, src, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    rep = os.path.join(work, "rep")
    env = os.path.join(src, "media", "world", "studio.exr")
    # Small: two mirrors (one front), ltc and the representative point over roughness (small
    # multiples), the split sum's stages and the area lights' maps at a few cells.
    run([shadelab, "bench", "--env", env, "-t", "cube-mirror", "-t", "equirect-mirror", "-t", "ltc", "-t", "representative-point",
         "--size", "64x36", "--frames", "1", "--backends", "osmesa", "--no-report", "-o", rep], "bench")
    run([shadelab, "bench", "split-sum", "--envs", "studio", "--roughness", "0.1,0.5,1", "--nv", "1,0.4,0.1", "--directions", "4",
         "--size", "16", "--levels", "3", "--samples", "8", "--json", os.path.join(rep, "split-sum.json")], "bench split-sum")
    run([shadelab, "bench", "area-lights", "--roughness", "0.15,1", "--views", "45,10", "--elevations", "above",
         "--objects", "plane", "--lights", "rect,sphere", "--width", "16", "--height", "9", "--frames", "1", "--time-width", "64",
         "--time-height", "36", "--json", os.path.join(rep, "area-lights.json")], "bench area-lights")
    # The peers' chart from a peers.json of bench/peers/run.py's schema (three.js itself is not
    # needed to draw it: `shadelab bench peers` makes the real one where it is installed).
    os.makedirs(os.path.join(rep, "peers"))
    cells = [(k, t, r, el) for k, t in (("rect", "ltc"), ("pmrem", "ggx-split-sum")) for r in (0.1, 0.8) for el in (10.0, 45.0)]
    cells += [("probe", "sh-irradiance", 0.1, el) for el in (10.0, 45.0)]
    with open(os.path.join(rep, "peers", "peers.json"), "w") as f:
        json.dump({"three_version": "0.187.0", "size": [32, 18], "measure": "rel RMSE over the object's pixels", "rows": [
            {"cell": "%s-r%g-e%g" % (k, r, el), "three_light": k, "roughness": r, "elevation_deg": el, "pixels": 100,
             "three_rel_rmse": 0.2 + r / 10 + el / 1000, "three_p99_rel": 0.5, "lab_technique": t, "lab_rel_rmse": 0.02 + r / 100,
             "lab_p99_rel": 0.1, "reference_own_error": 1e-4} for k, t, r, el in cells]}, f)
    run(["/usr/bin/python3", os.path.join(src, "bench", "report.py"), rep], "bench/report.py")
    passed, fails = check_report(rep, os.path.join(work, "shots"))

    # The proof it can fail: one chart's data file cut short (a syntax error) must fail the check.
    broken = os.path.join(work, "broken")
    shutil.copytree(rep, broken)
    victim = os.path.join(broken, "charts", "reflection-studio.js")
    with open(victim) as f:
        text = f.read()
    with open(victim, "w") as f:
        f.write(text[:len(text) // 2])
    print("-- the same report with charts/reflection-studio.js cut in half (must fail):")
    # What the cut breaks shows while the page draws: the hovers and clicks were checked above.
    _, broken_fails = check_report(broken, interact=False)
    caught = any("reflection-studio renders" in x for x in broken_fails) and any("console error" in x for x in broken_fails)
    print("%s - a broken data file fails the check (%s)" % ("ok  " if caught else "FAIL", "; ".join(broken_fails[:3])))
    passed += caught
    if not caught:
        fails.append("broken data file not caught")
    print("%d passed, %d failed" % (passed, len(fails)))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
