#!/usr/bin/python3
"""The classroom, live: every lesson's reference view, time to its first estimate and to converged.

Runs `shadelab view --lesson L` (with --techniques: `shadelab view -t T`, the default config, for
every technique of `shadelab list --json`) under Xvfb at the classroom's size for a few seconds each, reads
the app's --progress-json log (one JSON line at the first estimate and one when the reference has
every pixel) and prints a table against the goals (issue 38: a first estimate within 0.3 s, the
converged answer within 5 s). Times are from the reference's start for the lesson's state.
Usage: bench/lessons.py [--bin build/shadelab] [--size 640x360] [--seconds 8] [--out DIR] [--techniques] [NAME...]
Writes DIR/lessons.json (DIR/techniques.json) and DIR/<name>.png (the window when the run ends).
"""
import argparse
import json
import os
import subprocess
import sys
import time

FIRST_GOAL_MS = 300     # a first estimate the class sees at once
CONVERGED_GOAL_MS = 5000  # the converged answer while the teacher still talks about it


def run_lesson(args, lesson, out, technique=False):
    log = os.path.join(out, lesson + ".progress.json")
    shot = os.path.join(out, lesson + ".png")
    for f in (log, shot):
        if os.path.exists(f):
            os.remove(f)
    cmd = ["xvfb-run", "-a", "-s", "-screen 0 1920x1080x24", args.bin, "view", "-t" if technique else "--lesson", lesson, "-s", args.size,
           "--seconds", str(args.seconds), "--progress-json", log, "--screenshot", shot]
    t0 = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.monotonic() - t0
    events = []
    if os.path.exists(log):
        with open(log) as f:
            events = [json.loads(line) for line in f if line.strip()]
    ref = [e for e in events if e.get("view") == "reference"]
    first = next((e for e in ref if e["event"] == "first"), None)
    done = next((e for e in ref if e["event"] == "converged"), None)
    if first is None and done is not None:
        first = done  # converged before a first estimate was shown
    return {
        "lesson": lesson,
        "technique": (first or done or {}).get("technique"),
        "exact": (first or done or {}).get("exact"),
        "first_ms": first["ms"] if first else None,
        "converged_ms": done["ms"] if done else None,
        "pixels": (first or done or {}).get("pixels"),
        "rc": p.returncode,
        "wall_s": round(wall, 2),
        "screenshot": shot if os.path.exists(shot) else None,
        "tail": p.stdout[-400:] if p.returncode != 0 else "",
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default="build/shadelab")
    ap.add_argument("--size", default="640x360")
    ap.add_argument("--seconds", type=float, default=8.0, help="each lesson's scripted run")
    ap.add_argument("--out", default="out/lessons")
    ap.add_argument("--techniques", action="store_true",
                    help="every technique's reference view with the default config (names: techniques) in place of the lessons")
    ap.add_argument("lessons", nargs="*", help="lesson names (default: every file in config/lessons), or with --techniques "
                    "technique names (default: every one of `shadelab list --json`)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    what = "techniques" if args.techniques else "lessons"
    if args.techniques:
        listed = subprocess.run([args.bin, "list", "--json"], stdout=subprocess.PIPE, check=True, text=True).stdout
        lessons = args.lessons or [t["name"] for t in json.loads(listed)]
    else:
        src = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "config", "lessons")
        lessons = args.lessons or sorted(f[:-5] for f in os.listdir(src) if f.endswith(".toml"))
    rows = []
    print("%s at %s, %g s each, %d cores, load %.1f, %s" % (what, args.size, args.seconds, os.cpu_count(), os.getloadavg()[0], args.bin))
    print("%-30s %-24s %6s %9s %12s  %s" % (what[:-1], "reference of", "exact", "first ms", "converged ms", "goals"))
    for lesson in lessons:
        r = run_lesson(args, lesson, args.out, args.techniques)
        rows.append(r)
        ok_first = r["first_ms"] is not None and r["first_ms"] <= FIRST_GOAL_MS
        ok_done = r["converged_ms"] is not None and r["converged_ms"] <= CONVERGED_GOAL_MS
        fmt = lambda v: "%.0f" % v if v is not None else "-"
        print("%-30s %-24s %6s %9s %12s  %s%s" % (lesson, r["technique"] or "?", {True: "yes", False: "twin"}.get(r["exact"], "?"),
              fmt(r["first_ms"]), fmt(r["converged_ms"]) if r["converged_ms"] is not None else "> %g s" % args.seconds,
              "first " + ("ok" if ok_first else "LATE") + ", converged " + ("ok" if ok_done else "LATE"),
              "" if r["rc"] == 0 else "  (exit %d: %s)" % (r["rc"], r["tail"].strip().splitlines()[-1] if r["tail"].strip() else "")))
        sys.stdout.flush()
    with open(os.path.join(args.out, what + ".json"), "w") as f:
        json.dump({"size": args.size, "seconds": args.seconds, "first_goal_ms": FIRST_GOAL_MS,
                   "converged_goal_ms": CONVERGED_GOAL_MS, what: rows}, f, indent=1)
    late = [r["lesson"] for r in rows if r["converged_ms"] is None or r["converged_ms"] > CONVERGED_GOAL_MS
            or r["first_ms"] is None or r["first_ms"] > FIRST_GOAL_MS]
    print("%d of %d %s within both goals%s" % (len(rows) - len(late), len(rows), what, "; late: " + ", ".join(late) if late else ""))
    return 1 if any(r["rc"] != 0 for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
