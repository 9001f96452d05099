#!/usr/bin/python3
"""three.js (the pinned npm copy in bench/peers/node_modules) against the lab's reference.

three.js renders the lab's scene (bench/peers/scene.toml: the default camera, size rule and sphere)
in headless Chromium (WebGL 2, SwiftShader) with its own MeshStandardMaterial under
  rect   a RectAreaLight (RectAreaLightUniformsLib: LTC)            beside the lab's `ltc`
  pmrem  PMREMGenerator.fromEquirectangular of the lab's map        beside the lab's `ggx-split-sum`
  probe  a LightProbe from LightProbeGenerator (three.js's own SH9) beside the lab's `sh-irradiance`
over roughness x camera elevation. Each frame is a linear float read-back (tone mapping off, output
colour space linear), diffed over the object's pixels with the technique's exact reference by the
lab's error module (shadelab-web-tool diff, as the web page test does); the lab's technique is
measured the same way (`shadelab compare --against reference`); the reference's own error is its
quality-1 frame against quality 4. Nothing is fetched: the page loads the installed copy.

Usage: run.py SHADELAB WEB_TOOL [--out DIR] [--size WxH] [--roughness R ...] [--elevation DEG ...]
              [--lights rect pmrem probe] [--check]
--check: exit 77 (one line saying why) when Chromium or the npm copy is missing, 1 unless every
figure is finite (the ctest entry: one small cell per light).
Writes DIR/peers.json and DIR/peers.csv.
"""
import argparse
import csv
import http.server
import json
import math
import os
import struct
import subprocess
import sys
import threading
import time
import urllib.parse

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(SRC, "tests"))
from web_test import chromium, end_group  # noqa: E402  (the web test's browser handling)

THREE = os.path.join(HERE, "node_modules", "three")
CONFIG = os.path.join(HERE, "scene.toml")
# The lab's technique beside each three.js light, and three.js's material for it: the lab's
# parameters as MeshStandardMaterial spells them (metalness 0: F0 = 0.04 and the albedo; 1: F0 = colour).
LIGHTS = {
    "rect": {"technique": "ltc", "color": [0.5, 0.5, 0.5], "metalness": 0.0, "roughness": True},
    "pmrem": {"technique": "ggx-split-sum", "color": [0.95, 0.93, 0.88], "metalness": 1.0, "roughness": True},
    # sh-irradiance's frame is E / pi (a white Lambert's radiance: glsl/common/frame_fs.glsl); three.js's
    # is L = E rho / pi times its own (1 - F_ss - F_ms) split with F0 = 0.04: rho = 1, compared as is.
    "probe": {"technique": "sh-irradiance", "color": [1.0, 1.0, 1.0], "metalness": 0.0, "roughness": False},
}
SPHERE_SEGMENTS = 512   # the chord's sag r (1 - cos(pi / 512)) = 2e-5 r: far under a pixel at these sizes
PROBE_CUBE = 128        # LightProbeGenerator's cube face: SH9 of the map converges long before
REFERENCE_CHECK_QUALITY = 4


def fail(msg, check):
    print(("SKIP: peers: " if check else "peers: ") + msg)
    sys.exit(77 if check else 1)


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 1, 2):  # compare's verdict codes: pass, warn, fail
        raise RuntimeError(f"{' '.join(cmd)}: {r.stderr.strip()}")
    return r.stdout


def toml_vec(v):
    return "[" + ", ".join(repr(float(x)) for x in v) + "]"


def scene_from_config(tool):
    """The camera, sphere, rect light and map the page needs, from the lab's own config (one source)."""
    import tomllib
    with open(CONFIG, "rb") as f:
        c = tomllib.load(f)
    rects = [l for l in c["lights"] if l["kind"] == "rect"]
    if len(c["lights"]) != 1 or not rects:
        raise RuntimeError(f"{CONFIG}: the rect cells need exactly one light, a rect")
    L = rects[0]
    u, v = L["half_u"], L["half_v"]
    lu, lv = math.sqrt(sum(x * x for x in u)), math.sqrt(sum(x * x for x in v))
    uh, vh = [x / lu for x in u], [x / lv for x in v]
    n = [uh[1] * vh[2] - uh[2] * vh[1], uh[2] * vh[0] - uh[0] * vh[2], uh[0] * vh[1] - uh[1] * vh[0]]
    # RectAreaLight is lit towards its local -Z; its corners are +-width/2 local x, +-height/2 local y.
    light = {"position": L["position"], "radiance": L["radiance"], "color": L.get("color", [1.0, 1.0, 1.0]),
             "width": 2 * lu, "height": 2 * lv, "axis_u": uh, "axis_v": [-x for x in vh], "axis_back": [-x for x in n]}
    env = c["environment"]
    if env.get("rotation", 0.0) != 0.0 or env.get("exposure", 0.0) != 0.0 or env.get("sh_order", 0) != 0:
        raise RuntimeError(f"{CONFIG}: the page reads the map as is (environment.rotation, exposure, sh_order 0)")
    return c, light, os.path.normpath(os.path.join(HERE, env["file"]))


class Page:
    def __init__(self):
        self.lock = threading.Condition()
        self.items, self.logs, self.info, self.done, self.error = {}, [], {}, False, None


def handler(page, spec, env_bytes, out_dir):
    class H(http.server.BaseHTTPRequestHandler):
        def log_message(self, *a):
            pass

        def reply(self, body, ctype):
            self.send_response(200)
            self.send_header("Content-Type", ctype)
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)

        def do_GET(self):
            path = urllib.parse.urlparse(self.path).path
            if path == "/spec.json":
                return self.reply(json.dumps(spec).encode(), "application/json")
            if path == "/env.slf":
                return self.reply(env_bytes, "application/octet-stream")
            if path in ("/page.html", "/page.js"):
                file = os.path.join(HERE, path[1:])
            elif path.startswith("/three/"):
                file = os.path.normpath(os.path.join(THREE, path[len("/three/"):]))
                if not file.startswith(THREE + os.sep):
                    file = ""
            else:
                file = ""
            if not os.path.isfile(file):
                self.send_response(404)
                self.end_headers()
                return
            with open(file, "rb") as f:
                self.reply(f.read(), "text/html" if file.endswith(".html") else "text/javascript")

        def do_POST(self):
            url = urllib.parse.urlparse(self.path)
            q = dict(urllib.parse.parse_qsl(url.query))
            body = self.rfile.read(int(self.headers.get("Content-Length", 0)))
            with page.lock:
                if url.path == "/result":
                    w, h = int(q["w"]), int(q["h"])
                    page.items[q["name"]] = (w, h, body) if len(body) == w * h * 12 else None
                elif url.path == "/log":
                    page.logs.append(body.decode(errors="replace"))
                elif url.path == "/info":
                    page.info = json.loads(body)
                elif url.path == "/done":
                    page.done = True
                    if q.get("error"):
                        page.error = body.decode(errors="replace")
                page.lock.notify_all()
            self.send_response(204)
            self.end_headers()

    return H


def run_page(spec, env_bytes, out_dir, timeout):
    page = Page()
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler(page, spec, env_bytes, out_dir))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}/page.html"
    log = open(os.path.join(out_dir, "chromium.log"), "w")
    browser = subprocess.Popen([chromium(), "--no-sandbox", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
                                f"--user-data-dir={os.path.join(out_dir, 'profile')}", "--enable-logging=stderr",
                                "--v=0", url], stdout=log, stderr=log, start_new_session=True)
    t0 = time.monotonic()
    try:
        with page.lock:
            page.lock.wait_for(lambda: page.done or browser.poll() is not None, timeout=timeout)
    finally:
        end_group(browser)
        server.shutdown()
        log.close()
    return page, time.monotonic() - t0


def write_slf(path, w, h, body):
    """The lab's packed float RGB (core/image_packed.cpp), row 0 the top."""
    with open(path, "wb") as f:
        f.write(b"SLF1" + struct.pack("<III", w, h, 3) + body)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("shadelab")
    ap.add_argument("tool")
    ap.add_argument("--out", default="out/peers")
    ap.add_argument("--size", default="320x180")
    ap.add_argument("--roughness", type=float, nargs="+", default=[0.1, 0.4, 0.8])
    ap.add_argument("--elevation", type=float, nargs="+", default=None,
                    help="camera elevation in degrees at the config camera's distance (default: the config's and 45)")
    ap.add_argument("--lights", nargs="+", default=list(LIGHTS), choices=list(LIGHTS))
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    if not chromium():
        fail("chromium-headless-shell not installed (bash scripts/setup.sh --web)", a.check)
    if not os.path.isfile(os.path.join(THREE, "build", "three.module.js")):
        fail(f"three.js not installed in {THREE} (bash scripts/setup.sh --peers)", a.check)
    W, H = (int(x) for x in a.size.split("x"))
    os.makedirs(a.out, exist_ok=True)
    cfg, light, env_file = scene_from_config(a.tool)
    cam = cfg["camera"]
    tgt = cam["target"]
    off = [p - t for p, t in zip(cam["position"], tgt)]
    dist = math.sqrt(sum(x * x for x in off))
    base_elev = math.degrees(math.asin(off[1] / dist))
    elevations = a.elevation or [round(base_elev, 2), 45.0]
    with open(os.path.join(HERE, "package.json")) as f:
        pinned = json.load(f)["dependencies"]["three"]
    with open(os.path.join(THREE, "package.json")) as f:
        installed = json.load(f)["version"]
    if installed != pinned:
        fail(f"{THREE}: three.js {installed} installed, {pinned} pinned (bash scripts/setup.sh --peers)", a.check)

    env_slf = os.path.join(a.out, "env.slf")
    subprocess.run([a.tool, "pack", env_file, env_slf], check=True, capture_output=True)
    with open(env_slf, "rb") as f:
        env_bytes = f.read()

    cells = []
    for kind in a.lights:
        for r in (a.roughness if LIGHTS[kind]["roughness"] else a.roughness[:1]):
            for e in elevations:
                # The camera turned about the target's x axis: same distance, the horizontal direction kept.
                hz = math.hypot(off[0], off[2])
                pos = [tgt[0] + dist * math.cos(math.radians(e)) * off[0] / hz, tgt[1] + dist * math.sin(math.radians(e)),
                       tgt[2] + dist * math.cos(math.radians(e)) * off[2] / hz]
                cells.append({"name": f"{kind}-r{r:g}-e{e:g}", "kind": kind, "roughness": r, "elevation": e,
                              "camera": {"position": pos}, "light": light,
                              "material": {"color": LIGHTS[kind]["color"], "metalness": LIGHTS[kind]["metalness"]}})
    sph = cfg["scene"]["sphere"]
    spec = {"width": W, "height": H, "camera": {"fov_y": cam["fov_y"], "target": tgt}, "probe_cube_size": PROBE_CUBE,
            "sphere": {"center": sph["center"], "radius": sph["radius"], "segments": SPHERE_SEGMENTS}, "cells": cells}
    page, secs = run_page(spec, env_bytes, a.out, timeout=600)
    for line in page.logs:
        print("page: " + line)
    if not page.done or page.error:
        fail(f"the page did not finish ({page.error or 'timeout'}; see {a.out}/chromium.log)", False)
    print(f"page: {len(page.items)} frames in {secs:.1f} s")

    rows = []
    for c in cells:
        t = LIGHTS[c["kind"]]["technique"]
        sets = [f"output.width={W}", f"output.height={H}", f"technique.name='{t}'",
                f"camera.position={toml_vec(c['camera']['position'])}"]
        if LIGHTS[c["kind"]]["roughness"]:
            sets.append(f"params.{t}.roughness={c['roughness']}")
        S = sum((["--set", s] for s in sets), [])
        base = os.path.join(a.out, c["name"])
        ref, ref_hi = base + "-reference.exr", base + f"-reference-q{REFERENCE_CHECK_QUALITY}.exr"
        run([a.tool, "reference", CONFIG, ref, "1"] + S)
        run([a.tool, "reference", CONFIG, ref_hi, str(REFERENCE_CHECK_QUALITY)] + S)
        own = json.loads(run([a.tool, "diff", CONFIG, ref, ref_hi] + S))
        lab = json.loads(run([a.shadelab, "compare", "-c", CONFIG, "-t", t, "--against", "reference", "--json"] + S))
        lab = lab[0] if isinstance(lab, list) else lab
        item = page.items.get(c["name"])
        if item is None:
            three = {"rel_rmse": float("nan"), "p99_rel": float("nan"), "max_rel": float("nan"), "pixels": 0}
        else:
            frame = base + "-three.slf"
            write_slf(frame, *item)
            three = json.loads(run([a.tool, "diff", CONFIG, frame, ref] + S))
        rows.append({"cell": c["name"], "three_light": c["kind"], "roughness": c["roughness"],
                     "elevation_deg": c["elevation"], "pixels": three["pixels"],
                     "three_rel_rmse": three["rel_rmse"], "three_p99_rel": three["p99_rel"],
                     "lab_technique": t, "lab_rel_rmse": lab["rel_rmse"], "lab_p99_rel": lab["p99_rel"],
                     "reference_own_error": own["rel_rmse"]})
        r = rows[-1]
        print(f"{r['cell']:<22} three.js {r['three_rel_rmse']:.3e}  {t} {r['lab_rel_rmse']:.3e}  "
              f"reference's own {r['reference_own_error']:.1e}  ({r['pixels']} px)")
    doc = {"three_version": installed, "size": [W, H], "config": os.path.relpath(CONFIG, SRC), "page": page.info,
           "measure": "rel RMSE over the object's pixels against the technique's reference (quality 1); the "
                      f"reference's own error is quality 1 against {REFERENCE_CHECK_QUALITY}",
           "rows": rows}
    with open(os.path.join(a.out, "peers.json"), "w") as f:
        json.dump(doc, f, indent=1)
    with open(os.path.join(a.out, "peers.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {a.out}/peers.json, {a.out}/peers.csv (three.js {installed})")
    bad = [r["cell"] for r in rows for k in ("three_rel_rmse", "lab_rel_rmse", "reference_own_error")
           if not math.isfinite(r[k])]
    if bad:
        print("FAIL - figures not finite: " + ", ".join(sorted(set(bad))))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
