#!/usr/bin/env python3
"""docs/blender.md states the Cycles export's conventions as the builder writes them: every
"- `target`: value" line must be an assignment `target = value` in bench/peers/blender_scene.py
(compared as Python's ast prints both), and every render setting the builder assigns (cy., r., im.,
sc.view_settings.) must have its line. Usage: blender_doc_test.py SOURCE_DIR"""
import ast, re, sys

RENDER = ("cy.", "r.", "im.", "sc.view_settings.")


def assignments(code):
    """(target, value) as ast.unparse prints them, chained and tuple assignments split."""
    out = set()
    for node in ast.walk(ast.parse(code)):
        if not isinstance(node, ast.Assign):
            continue
        for t in node.targets:
            if isinstance(t, ast.Tuple) and isinstance(node.value, ast.Tuple) and len(t.elts) == len(node.value.elts):
                out |= {(ast.unparse(a), ast.unparse(b)) for a, b in zip(t.elts, node.value.elts)}
            else:
                out.add((ast.unparse(t), ast.unparse(node.value)))
    return out


def doc_lines(doc):
    out = []
    for m in re.finditer(r"^- `([^`]+)`: (.+)$", doc, re.M):
        try:
            out.append((m.group(1), ast.unparse(ast.parse(m.group(2), mode="eval").body)))
        except SyntaxError:
            pass  # a prose bullet, not a convention line
    return out


def missing(doc, code):
    have = assignments(code)
    stated = doc_lines(doc)
    bad = [f"docs/blender.md: `{t}`: {v} is not an assignment in bench/peers/blender_scene.py" for t, v in stated if (t, v) not in have]
    named = {t for t, _ in stated}
    bad += [f"bench/peers/blender_scene.py sets {t} = {v}, which docs/blender.md does not state"
            for t, v in sorted(have) if t.startswith(RENDER) and t not in named]
    return bad, len(stated)


def main():
    src = sys.argv[1]
    doc = open(f"{src}/docs/blender.md").read()
    code = open(f"{src}/bench/peers/blender_scene.py").read()
    bad, n = missing(doc, code)
    # The check can fail: a changed value in the docs, and a render setting the docs do not state.
    if not missing(doc.replace("`cy.filter_width`: 0.01", "`cy.filter_width`: 1.5"), code)[0]:
        bad.append("a changed pixel filter width in docs/blender.md went unseen")
    if not missing(doc, code + "\ncy.caustics_reflective = False\n")[0]:
        bad.append("an undocumented render setting went unseen")
    for b in bad:
        print("FAIL:", b)
    if not bad:
        print(f"PASS: docs/blender.md states {n} assignments of bench/peers/blender_scene.py, every render setting among them")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
