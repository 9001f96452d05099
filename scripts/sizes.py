#!/usr/bin/python3
"""The largest files and the longest C++ functions of the tree, for a structural change's before
and after: scripts/sizes.py [REPO] [--top N].

Files: the tracked source files (.cpp .h .glsl .py .sh) by lines. Functions: a definition that
starts at column 0 (or inside a namespace, at column 0 too: the lab does not indent namespaces)
and ends at the first `}` at column 0 after it; a heuristic, not a parser, good for this tree's
clang-format style. Lambdas and class members defined in a class count with their enclosing one."""
import os
import re
import subprocess
import sys

SOURCE = (".cpp", ".h", ".glsl", ".py", ".sh")
NOT_A_FUNCTION = re.compile(r"^(namespace|struct|class|enum|union|using|typedef|template|extern|static_assert|#|//|/\*|\}|\{)")


def tracked(repo):
    out = subprocess.run(["git", "-C", repo, "ls-files"], check=True, capture_output=True, text=True).stdout.split("\n")
    return [f for f in out if f.endswith(SOURCE) and not f.startswith(("tests/fuzz/corpus/", "media/"))]


def functions(path, lines):
    """(length, 'path:line name') of each column-0 definition in a C++ file."""
    out, i = [], 0
    while i < len(lines):
        line = lines[i]
        if line and not line[0].isspace() and "(" in line and not NOT_A_FUNCTION.match(line):
            # The signature may run over lines: it is a definition when a '{' ends it before a ';'.
            j = i
            while j < len(lines) and not lines[j].rstrip().endswith("{") and ";" not in lines[j]:
                j += 1
            if j < len(lines) and lines[j].rstrip().endswith("{") and ";" not in lines[j]:
                k = j + 1
                while k < len(lines) and not lines[k].startswith("}"):
                    k += 1
                m = re.search(r"([~\w:]+(?:operator\S*)?)\s*\(", line)
                out.append((k - i + 1, "%s:%d %s" % (path, i + 1, m.group(1) if m else line.strip()[:40])))
                i = k + 1
                continue
        i += 1
    return out


def main():
    args = [a for a in sys.argv[1:]]
    top = 10
    if "--top" in args:
        k = args.index("--top")
        top = int(args[k + 1])
        del args[k:k + 2]
    repo = args[0] if args else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    files, funcs = [], []
    for f in tracked(repo):
        try:
            with open(os.path.join(repo, f), encoding="utf-8", errors="replace") as h:
                lines = h.read().split("\n")
        except OSError:
            continue
        files.append((len(lines) - (1 if lines and lines[-1] == "" else 0), f))
        if f.endswith((".cpp", ".h")):
            funcs += functions(f, lines)
    print("largest files (lines):")
    for n, f in sorted(files, reverse=True)[:top]:
        print("  %5d  %s" % (n, f))
    print("longest functions (lines):")
    for n, f in sorted(funcs, reverse=True)[:top]:
        print("  %5d  %s" % (n, f))


if __name__ == "__main__":
    main()
