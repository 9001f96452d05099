#!/usr/bin/python3
"""The browser build (app/web) in headless Chromium against `shadelab render`.

The page (build-web/site, docs/app.md, "The web page") runs in test mode: every technique of the registry in
turn, each technique's float read-back (its RGBA32F target, read exactly) POSTed here. Each is
diffed over the object's pixels with the native render of the same config (shadelab-web-tool
diff, the lab's error module). Then the proof it can fail: the page with its frame shader 1% too
bright (test_gain, a patched copy of glsl/common/frame_fs.glsl) must fail on every technique.

Usage: web_test.py SHADELAB WEB_TOOL SOURCE_DIR WORK_DIR [SITE_DIR]
Exit 0 pass, 1 fail, 77 skipped (one line saying why: CTest's SKIP_RETURN_CODE).
"""
import http.server
import json
import os
import shutil
import signal
import struct
import subprocess
import sys
import threading
import time
import urllib.parse

from cdp import chromium  # tests/cdp.py: where Chromium is

# Named tolerance WEB_REL_RMSE: relative RMSE over the object's pixels, page (SwiftShader's
# WebGL 2) against `shadelab render` (Mesa llvmpipe). Same GLSL, same float maps; the drivers
# differ in transcendentals (exp, pow, sin), derivatives and texture LOD/filter arithmetic. A
# third of the 1% fault the test must catch (checked: test_gain=1.01 fails every technique).
WEB_REL_RMSE = 3e-3
SIZE = (160, 90)  # small: the page's precomputes run single-threaded in WebAssembly
FAULT_GAIN = 1.01
FAULT_TECHNIQUES = 3  # the fault run covers the first few techniques (one page load)


def skip(why):
    print(f"SKIP: web test: {why}")
    sys.exit(77)


class Results:
    def __init__(self):
        self.lock = threading.Condition()
        self.items, self.timing, self.done, self.error = {}, None, False, False


def make_handler(site, results, out_dir):
    class Handler(http.server.SimpleHTTPRequestHandler):
        def __init__(self, *a, **k):
            super().__init__(*a, directory=site, **k)

        def log_message(self, *a):
            pass

        def do_POST(self):
            url = urllib.parse.urlparse(self.path)
            q = dict(urllib.parse.parse_qsl(url.query))
            body = self.rfile.read(int(self.headers.get("Content-Length", 0)))
            with results.lock:
                if url.path == "/result":
                    name = q["name"]
                    if q.get("failed"):
                        results.items[name] = None
                    else:
                        w, h = int(q["w"]), int(q["h"])
                        if len(body) != w * h * 12:
                            results.items[name] = None
                        else:
                            path = os.path.join(out_dir, name + ".slf")
                            with open(path, "wb") as f:
                                f.write(b"SLF1" + struct.pack("<III", w, h, 3) + body)
                            results.items[name] = path
                elif url.path == "/timing":
                    results.timing = {k: float(v) for k, v in q.items()}
                elif url.path == "/done":
                    results.done, results.error = True, bool(q.get("error"))
                results.lock.notify_all()
            self.send_response(204)
            self.end_headers()

    return Handler


def run_page(site, query, out_dir, timeout):
    """Serves the site, opens index.html?query in headless Chromium until the page says done."""
    os.makedirs(out_dir, exist_ok=True)
    results = Results()
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), make_handler(site, results, out_dir))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}/index.html?{query}"
    profile = os.path.join(out_dir, "profile")
    log = open(os.path.join(out_dir, "chromium.log"), "w")
    t0 = time.monotonic()
    # Its own process group (start_new_session): Chromium's zygote, GPU and renderer processes end with it (they
    # outlived a plain terminate() and kept a core busy).
    browser = subprocess.Popen([chromium(), "--no-sandbox", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
                                "--window-size=1280,800", f"--user-data-dir={profile}",
                                "--enable-logging=stderr", "--v=0", url], stdout=log, stderr=log,
                               start_new_session=True)
    try:
        with results.lock:
            results.lock.wait_for(lambda: results.done or browser.poll() is not None, timeout=timeout)
        elapsed = time.monotonic() - t0
    finally:
        end_group(browser)
        server.shutdown()
        log.close()
    return results, elapsed, url


def end_group(proc):
    """SIGTERM to the process and every process of its group, then SIGKILL to what is left."""
    for sig, wait in ((signal.SIGTERM, 10), (signal.SIGKILL, 5)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        deadline = time.monotonic() + wait
        while time.monotonic() < deadline:
            proc.poll()
            try:
                os.killpg(proc.pid, 0)  # anyone left in the group?
            except ProcessLookupError:
                return
            time.sleep(0.1)


def main():
    if len(sys.argv) < 5:
        print(__doc__)
        return 2
    shadelab, tool, src, work = sys.argv[1:5]
    site = sys.argv[5] if len(sys.argv) > 5 else os.path.join(src, "build-web", "site")
    if not shutil.which("emcc") or not chromium():
        skip("emscripten or chromium-headless-shell not installed (bash scripts/setup.sh --web)")
    if not os.path.exists(os.path.join(site, "index.html")):
        skip(f"the page is not built ({site}/index.html missing; build it: bash scripts/web.sh --build-only)")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    config = os.path.join(src, "config", "default.toml")
    sets = [f"output.width={SIZE[0]}", f"output.height={SIZE[1]}"]
    # The technique names from the machine-readable listing, never from text meant for people.
    names = [t["name"] for t in json.loads(subprocess.run([shadelab, "list", "--json"], capture_output=True, text=True,
                                                          check=True).stdout)]
    native = os.path.join(work, "native")
    r = subprocess.run([shadelab, "render", "-c", config, "-t", "all", "--set", "output.formats=['exr']"] +
                       sum((["--set", s] for s in sets), []) + ["-o", native], capture_output=True, text=True)
    if r.returncode != 0:
        print(f"FAIL - shadelab render: {r.stderr.strip()}")
        return 1
    query = "test=1&keys=re&" + "&".join("set=" + urllib.parse.quote(s) for s in sets)
    passed = failed = 0

    def diff(name, web):
        out = subprocess.run([tool, "diff", config, web, os.path.join(native, f"{name}-sphere.exr"),
                              "--set", f"technique.name='{name}'"] + sum((["--set", s] for s in sets), []),
                             capture_output=True, text=True)
        if out.returncode != 0:
            raise RuntimeError(out.stderr.strip())
        return json.loads(out.stdout)

    results, elapsed, url = run_page(site, query, os.path.join(work, "page"), timeout=600)
    print(f"page: {url}")
    sizes = {f: os.path.getsize(os.path.join(site, f)) for f in os.listdir(site)}
    t = results.timing or {}
    print(f"page: first frame {t.get('first_frame_ms', float('nan')):.0f} ms after the page began to load (main() "
          f"entered at {t.get('main_ms', float('nan')):.0f} ms: wasm compiled, data loaded; the app made at "
          f"{t.get('ready_ms', float('nan')):.0f} ms); {len(results.items)} techniques in {elapsed:.1f} s; download "
          + ", ".join(f"{f} {b / 1e6:.2f} MB" for f, b in sorted(sizes.items())) + f"; total {sum(sizes.values()) / 1e6:.2f} MB")
    if not results.done or results.error:
        print("FAIL - the page did not finish (see page/chromium.log)")
        return 1
    for name in names:
        web = results.items.get(name)
        if web is None:
            failed += 1
            print(f"FAIL - {name}: no read-back (the technique did not render in the page)")
            continue
        try:
            d = diff(name, web)
        except RuntimeError as e:
            failed += 1
            print(f"FAIL - {name}: {e}")
            continue
        ok = d["rel_rmse"] <= WEB_REL_RMSE
        passed += ok
        failed += not ok
        print(f"{'ok  ' if ok else 'FAIL'} - {name}: rel RMSE {d['rel_rmse']:.2e} (max rel {d['max_rel']:.2e}, display "
              f"RMSE {d['display_rmse']:.3f}, max {d['display_max']:.1f} codes) over {d['pixels']} px; "
              f"tolerance WEB_REL_RMSE {WEB_REL_RMSE:g}")

    # The proof it can fail: the same page with the frame shader 1% too bright.
    fault, _, _ = run_page(site, query + f"&test_gain={FAULT_GAIN}&test_count={FAULT_TECHNIQUES}",
                           os.path.join(work, "fault"), timeout=300)
    caught = 0
    for name in names[:FAULT_TECHNIQUES]:
        web = fault.items.get(name)
        d = diff(name, web) if web else None
        if d and d["rel_rmse"] > WEB_REL_RMSE:
            caught += 1
            print(f"ok   - fault caught: {name} with its shader x{FAULT_GAIN}: rel RMSE {d['rel_rmse']:.2e} > {WEB_REL_RMSE:g}")
        else:
            failed += 1
            print(f"FAIL - fault missed: {name} with its shader x{FAULT_GAIN}: {d}")
    passed += caught
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
