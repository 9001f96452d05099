#!/usr/bin/env python3
"""Cycles as a peer: Blender 3.4 (bash scripts/setup.sh --blender) renders three scenes written by
`shadelab export --blender` (tests/data/cycles.toml): irradiance under the map (sh-irradiance's
white Lambert), GGX under the map (ggx-split-sum, F0 = 1, single scattering) and Lambert under a
rect light. Each frame is measured by `compare --image` against the lab's reference and must lie
within Cycles's own noise, estimated from a second seed, plus, for GGX, the bias the two Smith
forms give (Cycles 3.4's separable one against the lab's height-correlated one). The rect case's
frame with the light's power read as P = pi A L instead of Cycles's 4 A L must fail, so the check
can fail. Without Blender 3.4 it says so and exits 77 (ctest's skip).
Usage: cycles_test.py SHADELAB SOURCE_DIR [KEEP_DIR]"""
import json, math, os, re, shutil, subprocess, sys, tempfile

import numpy as np

SAMPLES = 1024  # per pixel: about 2% noise on the irradiance case at 48x27, 1% on GGX
# The measured relative RMSE may exceed the noise estimate by this factor: both come from ~350
# pixels (each RMS's own spread is ~1/sqrt(2 * 350) = 4%), and fireflies weigh on one seed more.
NOISE_FACTOR = 1.5
# Below the noise, Cycles and the lab differ by 2.3e-4 rel RMSE on the rect case at 8192 samples
# (noise 1.6e-4 there: Cycles's float arithmetic, its 0.01-pixel pixel filter); twice that is allowed.
SYSTEMATIC_FLOOR = 5e-4
CASES = [
    ("irradiance under the map (Lambert, E / pi)", "sh-irradiance"),
    ("GGX under the map (roughness 0.4, F0 = 1)", "ggx-split-sum"),
    ("Lambert under a rect light", "lambert"),
]


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def read_exr(path):
    """RGBA of an EXR, rows from the top, through oiiotool --dumpdata."""
    out = run(["oiiotool", "--dumpdata", path], check=True).stdout
    w, h = map(int, re.search(r":\s*(\d+) x\s*(\d+)", out).groups())
    img = np.zeros((h, w, 4))
    for m in re.finditer(r"Pixel \((\d+), (\d+)\): ([-0-9.e+ ]+)", out):
        v = [float(t) for t in m.group(3).split()]
        img[int(m.group(2)), int(m.group(1)), :len(v)] = v
    return img


def lam(cos, alpha):
    """Smith's Lambda for GGX (Heitz 2014)."""
    t2 = np.maximum(1.0 - cos * cos, 0.0) / np.maximum(cos * cos, 1e-12)
    return 0.5 * (np.sqrt(1.0 + alpha * alpha * t2) - 1.0)


def smith_bias(mu, alpha, n=256):
    """1 - A_separable / A_height-correlated: the directional albedo's relative deficit under a
    white map (F = 1) at n.v = mu, by a GGX-importance midpoint rule over the half vector."""
    xi = (np.arange(n) + 0.5) / n
    cos_h = 1.0 / np.sqrt(1.0 + alpha * alpha * xi / (1.0 - xi))[:, None]
    phi = 2 * math.pi * xi[None, :]
    sin_h = np.sqrt(1.0 - cos_h * cos_h)
    hx, hz = sin_h * np.cos(phi), cos_h * np.ones_like(phi)
    out = []
    for m in np.atleast_1d(mu):
        vx, vz = math.sqrt(max(1.0 - m * m, 0.0)), m
        vh = vx * hx + vz * hz
        lz = 2 * vh * hz - vz  # l = reflect(v, h): its n.l
        ok = (lz > 0) & (vh > 0)
        w = np.where(ok, vh / (hz * m), 0.0)  # pdf D(h)(n.h); dl = 4 (v.h) dh; f n.l = D G / (4 n.v)
        lv, ll = lam(m, alpha), lam(np.clip(lz, 1e-9, 1), alpha)
        sep = np.sum(w / ((1 + lv) * (1 + ll)))
        cor = np.sum(w / (1 + lv + ll))
        out.append(1.0 - sep / cor)
    return np.array(out)


def pixel_mu(scene):
    """n.v at each pixel's centre ray on the sphere (0 off it), from `scene --json`'s camera."""
    cam, ob = scene["camera"], scene["object"]
    w, h, t = cam["width"], cam["height"], math.tan(math.radians(cam["fov_y_deg"]) / 2)
    x = (2 * (np.arange(w) + 0.5) / w - 1) * t * w / h
    y = (1 - 2 * (np.arange(h) + 0.5) / h) * t
    d = (np.array(cam["forward"])[None, None, :] + x[None, :, None] * np.array(cam["right"])[None, None, :]
         + y[:, None, None] * np.array(cam["up"])[None, None, :])
    d /= np.linalg.norm(d, axis=2, keepdims=True)
    oc = np.array(cam["position"]) - np.array(ob["center"])
    b = d @ oc
    disc = b * b - (oc @ oc - ob["radius"] ** 2)
    s = -b - np.sqrt(np.maximum(disc, 0))
    p = oc[None, None, :] + s[..., None] * d
    return np.where(disc > 0, np.clip(-(p * d).sum(axis=2) / ob["radius"], 0, 1), 0.0)


def main():
    shadelab, src = sys.argv[1], sys.argv[2]
    blender = shutil.which("blender")
    if not blender:
        print("SKIP: blender is not installed (bash scripts/setup.sh --blender installs Debian 12's 3.4.1): "
              "the Cycles peer is not checked")
        return 77
    version = run([blender, "--version"]).stdout.split("\n")[0].strip()
    if not version.startswith("Blender 3.4"):
        print(f"SKIP: {version}: the export's node setup and Cycles's conventions are those of Blender 3.4 (docs/blender.md)")
        return 77
    if not shutil.which("oiiotool"):
        print("FAIL: oiiotool (OpenImageIO's tools) is not installed: the frames cannot be read")
        return 1
    cfg = os.path.join(src, "tests", "data", "cycles.toml")
    keep = sys.argv[3] if len(sys.argv) > 3 else None
    tmp = keep or tempfile.mkdtemp(prefix="shadelab-cycles-")
    os.makedirs(tmp, exist_ok=True)
    bad = []
    try:
        for title, tech in CASES:
            base = os.path.join(tmp, tech)
            r = run([shadelab, "export", "-c", cfg, "-t", tech, "--blender", base + ".py"])
            if r.returncode != 0:
                bad.append(f"{tech}: export --blender exited {r.returncode}: {r.stderr.strip()}")
                continue
            frames = []
            for seed in (1, 2):
                f = f"{base}-seed{seed}.exr"
                r = run(["nice", blender, "-b", "--factory-startup", "-noaudio", "-P", base + ".py", "--",
                         "--out", f, "--samples", str(SAMPLES), "--seed", str(seed), "--threads", "1"])
                if r.returncode != 0 or not os.path.exists(f):
                    bad.append(f"{tech}: blender exited {r.returncode}: {(r.stderr or r.stdout).strip()[-400:]}")
                    break
                frames.append(f)
            if len(frames) < 2:
                continue
            r = run([shadelab, "compare", "-c", cfg, "-t", tech, "--image", frames[0], "--json"])
            if r.returncode not in (0, 1, 2):  # 3: the frame was refused (size, alpha against the lab's mask, ...)
                bad.append(f"{tech}: compare --image exited {r.returncode}: {r.stderr.strip()}")
                continue
            fig = json.loads(r.stdout)
            ref_rms = fig["rmse"] / fig["rel_rmse"]
            a, b = read_exr(frames[0]), read_exr(frames[1])
            mask = a[..., 3] >= 0.5
            diff = np.sum((a[..., :3] - b[..., :3]) ** 2, axis=2)[mask]
            noise = math.sqrt(diff.mean()) / math.sqrt(2) / ref_rms  # one frame's: the two seeds' difference has twice its variance
            bias = 0.0
            if tech == "ggx-split-sum":
                scene = json.loads(run([shadelab, "scene", "--json", "-c", cfg, "-t", tech], check=True).stdout)
                alpha = scene["material"]["specular"]["alpha"]
                mu = pixel_mu(scene)[mask]
                table_mu = np.linspace(0.01, 1.0, 100)
                rel = np.interp(mu, table_mu, smith_bias(table_mu, alpha))
                c2 = np.sum(a[..., :3] ** 2, axis=2)[mask]
                bias = math.sqrt(np.sum(rel * rel * c2) / np.sum(c2))  # weighted as rel_rmse weighs pixels
            allowed = NOISE_FACTOR * math.sqrt(noise ** 2 + bias ** 2 + SYSTEMATIC_FLOOR ** 2)
            line = (f"{title}: rel RMSE {fig['rel_rmse']:.4f} over {fig['pixels']} pixels, Cycles's noise {noise:.4f}"
                    + (f", Smith forms' bias {bias:.4f}" if bias else "") + f" (allowed {allowed:.4f}); p99 rel {fig['p99_rel']:.3f}, "
                    f"display RMSE {fig['display_rmse']:.2f} code values")
            if fig["rel_rmse"] > allowed:
                bad.append(line)
            else:
                print("PASS:", line)
            if tech == "lambert":
                # The check can fail: the rect light's power read as P = pi A L makes every pixel pi / 4 of Cycles's.
                alt = base + "-pi.exr"
                k = math.pi / 4
                run(["oiiotool", frames[0], "--mulc", f"{k},{k},{k},1", "-o", alt], check=True)
                r = run([shadelab, "compare", "-c", cfg, "-t", tech, "--image", alt, "--json"])
                alt_rel = json.loads(r.stdout)["rel_rmse"] if r.returncode in (0, 1, 2) else float("nan")
                if not alt_rel > allowed:
                    bad.append(f"the rect light's power as P = pi A L went unseen: rel RMSE {alt_rel:.4f} (allowed {allowed:.4f})")
                else:
                    print(f"PASS: P = pi A L in place of 4 A L is caught: rel RMSE {alt_rel:.4f} > {allowed:.4f}")
    finally:
        if not keep:
            shutil.rmtree(tmp, ignore_errors=True)
    for b_ in bad:
        print("FAIL:", b_)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
