#!/usr/bin/python3
"""Every file a comment names exists: a comment that points a reader at `report/timing.h` after the
file moved sends them nowhere. Reads the comments of the sources (C++ // and /* */, GLSL,
Python and shell #, CMake #) and every word in them that looks like a path to a source file
(`dir/name.ext` with a known extension; a bare `name.ext` is too often a name, not a path). A path
is found when it exists relative to the repository, src/, glsl/, tests/ or the commenting file's
folder; `<family>/<name>.cpp`-style patterns (with <, *, or {a,b}) are expanded or skipped.

  scripts/comment_paths.py [ROOT]      check ROOT (default: the repository); exit 1 naming each stale path
  scripts/comment_paths.py --selftest  prove it catches a comment naming a file that does not exist
Run by CTest (tests `comment-paths`, `comment-paths-selftest`).
"""
import os
import re
import sys
import tempfile

SOURCES = ("src", "app", "tests", "glsl", "scripts", "bench", ".ci")
EXTS = ("h", "cpp", "c", "glsl", "py", "sh", "toml", "md", "txt", "json", "html", "js", "exr", "hdr", "png")
PATH = re.compile(r"(?<![\w./<{*-])((?:\.\./)?(?:[\w.-]+/)+[\w.-]+\.(?:%s))(?![\w/])" % "|".join(EXTS))
BRACES = re.compile(r"\{([^{}]*)\}")
ROOTS = ("", "src", "glsl", "tests", "media")
# Files made at run time, not on disk: the GLSL the light-kind list generates (scene/lights.cpp),
# and the choices' constants of the technique drawn (render/gl_renderer.cpp).
GENERATED = {"scene/light_kinds.glsl", "glsl/scene/light_kinds.glsl", "technique/choices.glsl", "glsl/technique/choices.glsl"}


def comments(path, text):
    """The comment text of a file, line by line (line number, text)."""
    ext = os.path.splitext(path)[1]
    out = []
    if ext in (".h", ".cpp", ".c", ".glsl", ".js"):
        in_block = False
        for n, line in enumerate(text.splitlines(), 1):
            if in_block:
                end = line.find("*/")
                out.append((n, line if end < 0 else line[:end]))
                in_block = end < 0
                continue
            # Drop string literals first so "//" inside a string is not a comment.
            code = re.sub(r'"(?:\\.|[^"\\])*"', '""', line)
            i, j = code.find("//"), code.find("/*")
            if i >= 0 and (j < 0 or i < j):
                out.append((n, code[i + 2:]))
            elif j >= 0:
                end = code.find("*/", j + 2)
                out.append((n, code[j + 2:] if end < 0 else code[j + 2:end]))
                in_block = end < 0
    elif ext in (".py", ".sh", ".txt", "") or os.path.basename(path) in ("CMakeLists.txt", "run"):
        for n, line in enumerate(text.splitlines(), 1):
            code = re.sub(r'"(?:\\.|[^"\\])*"|\'(?:\\.|[^\'\\])*\'', '""', line)
            i = code.find("#")
            if i >= 0 and not code.lstrip().startswith("#!"):
                out.append((n, code[i + 1:]))
        if ext == ".py":  # docstrings: the lines inside triple quotes
            in_doc = False
            for n, line in enumerate(text.splitlines(), 1):
                q = line.count('"""')
                if in_doc or q:
                    out.append((n, line.replace('"""', " ")))
                if q % 2 == 1:
                    in_doc = not in_doc
    return out


def expand(p):
    m = BRACES.search(p)
    if not m:
        return [p]
    return [x for alt in m.group(1).split(",") for x in expand(p[:m.start()] + alt.strip() + p[m.end():])]


def exists(root, here, p):
    for alt in expand(p):
        if any(os.path.exists(os.path.join(root, base, alt)) for base in ROOTS + (here,)):
            return True
    return False


def stale(root):
    bad = []
    files = [os.path.join(root, "CMakeLists.txt")]
    for top in SOURCES:
        for dirpath, dirs, names in os.walk(os.path.join(root, top)):
            # node_modules: three.js installed for bench/peers (setup.sh --peers), not the lab's text.
            dirs[:] = [d for d in dirs if d not in ("corpus", "__pycache__", "node_modules")]
            files += [os.path.join(dirpath, f) for f in names]
    for f in files:
        if not os.path.isfile(f) or os.path.abspath(f) == os.path.abspath(__file__):
            continue
        try:
            text = open(f, encoding="utf-8").read()
        except (UnicodeDecodeError, OSError):
            continue
        here = os.path.relpath(os.path.dirname(f), root)
        for n, c in comments(f, text):
            for m in PATH.finditer(c):
                p = m.group(1).rstrip(".")
                if any(ch in p for ch in "<>*") or "..." in p or p in GENERATED or re.search(r"(^|/)[A-Z_]+/", p) or re.match(r"[a-z]/", p):
                    continue
                if p.startswith(("build/", "out/", "build-web/", "/")) or "{" in c[max(0, m.start() - 1):m.start()]:
                    continue  # outputs of a run, not sources
                if not exists(root, here, p):
                    bad.append("%s:%d: names %s, which does not exist" % (os.path.relpath(f, root), n, p))
    return bad


def selftest():
    with tempfile.TemporaryDirectory() as d:
        os.makedirs(os.path.join(d, "src/core"))
        open(os.path.join(d, "src/core/timing.h"), "w").write("// The medians (core/timing.h).\n")
        open(os.path.join(d, "src/core/a.cpp"), "w").write('// Times are medians (report/timing.h).\nint x = 0;  // "a/b.h" in code is not read\n')
        bad = stale(d)
        if len(bad) != 1 or "report/timing.h" not in bad[0]:
            print("selftest: expected exactly the stale report/timing.h, got", bad)
            return 1
    print("selftest: a comment naming a file that does not exist is caught")
    return 0


def main(argv):
    if argv[1:2] == ["--selftest"]:
        return selftest()
    root = argv[1] if len(argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    bad = stale(root)
    for b in bad:
        print(b)
    print("%d stale path(s) named in comments" % len(bad) if bad else "every path a comment names exists")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
