#!/usr/bin/env python3
"""docs/scene.md states each convention of `shadelab scene --json` once, as the code prints it: every
path below must be in the JSON (a renamed key fails) and its value in the docs as "`path`: value"
(a changed rule fails). Usage: scene_doc_test.py SHADELAB SOURCE_DIR [CONFIG]"""
import json, subprocess, sys

CONVENTIONS = [
    "schema", "frame.handedness", "frame.up", "frame.units", "output.quantity", "output.display.then",
    "camera.model", "camera.pixel_centre", "camera.row_0", "camera.ray",
    "object.normals",
    "environment.projection", "environment.orientation.u", "environment.orientation.v",
    "environment.orientation.centre_direction", "environment.orientation.u_three_quarters_direction",
    "environment.orientation.top_direction", "environment.map_from_world_note",
    "environment.texels.negative", "environment.texels.nan", "environment.texels.negative_infinity",
    "environment.texels.positive_infinity", "environment.texels.subnormal", "environment.texels.applied",
    "environment.background",
    "lights[].sides",
    "material.diffuse.brdf", "material.specular.alpha_from_roughness", "material.specular.distribution",
    "material.specular.shadowing", "material.specular.fresnel", "material.specular.brdf",
    "material.ambient_term.note",
]


def values(node, path):
    head, _, rest = path.partition(".")
    if head.endswith("[]"):
        out = []
        for item in node[head[:-2]]:
            out += values(item, rest)
        return out
    if head not in node:
        raise KeyError(path)
    return values(node[head], rest) if rest else [node[head]]


def text(v):
    return v if isinstance(v, str) else json.dumps(v)


def missing(doc, scenes):
    out = []
    for path in CONVENTIONS:
        seen = []
        for s in scenes:
            try:
                seen += values(s, path)
            except KeyError:
                pass
        if not seen:
            out.append(f"{path}: not in `shadelab scene --json` (renamed? update CONVENTIONS and docs/scene.md)")
        for v in dict.fromkeys(text(v) for v in seen):
            if f"`{path}`: {v}" not in doc:
                out.append(f"docs/scene.md lacks the line \"`{path}`: {v}\"")
    return out


def main():
    binary, src = sys.argv[1], sys.argv[2]
    extra = ["-c", sys.argv[3]] if len(sys.argv) > 3 else []
    scenes = []
    for t in ["ggx", "equirect-mirror"]:
        r = subprocess.run([binary, "scene", "--json", "-t", t] + extra, capture_output=True, text=True)
        if r.returncode != 0:
            print(f"FAIL: shadelab scene --json -t {t} exited {r.returncode}: {r.stderr.strip()}")
            return 1
        scenes.append(json.loads(r.stdout))
    doc = open(f"{src}/docs/scene.md").read()
    bad = missing(doc, scenes)
    # The check can fail: a changed rule in the docs is caught.
    if not missing(doc.replace("(x + 0.5, y + 0.5)", "(x, y)"), scenes):
        bad.append("a changed pixel-centre rule in docs/scene.md went unseen")
    for b in bad:
        print("FAIL:", b)
    if not bad:
        print(f"PASS: docs/scene.md states the {len(CONVENTIONS)} conventions `shadelab scene --json` prints")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
