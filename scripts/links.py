#!/usr/bin/python3
"""Every link of the repository's Markdown that points into the repository resolves (a ctest).

  scripts/links.py [FILE.md ...]    default: README.md, docs/*.md, bench/README.md

A link [text](target) whose target is not a URL (no scheme) must name a file or folder that exists, relative to
the Markdown file, and must not leave the repository; so must a path in backticks that starts at one of the
repository's top folders (`src/...`, `tests/...`, `petsc_options/...`, ...), from the repository's root (a glob
such as `results/les_bench*.md` is left alone). Anchors (#...) are not checked.
"""
import glob, os, re, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOP = ("src/", "tests/", "bench/", "petsc_options/", "scripts/", "docs/", ".ci/")
files = [os.path.abspath(f) for f in sys.argv[1:]] or [os.path.join(ROOT, "README.md"), os.path.join(ROOT, "bench", "README.md")] + sorted(
    glob.glob(os.path.join(ROOT, "docs", "*.md")))
bad, n = [], 0
for f in files:
    text = re.sub(r"```.*?```", "", open(f).read(), flags=re.S)  # code blocks hold no links
    for target in re.findall(r"\[[^\]]*\]\(([^)\s]+)\)", text):
        if re.match(r"^[a-z]+:", target) or target.startswith("#"):
            continue
        n += 1
        path = os.path.normpath(os.path.join(os.path.dirname(f), target.split("#")[0]))
        if not path.startswith(ROOT + os.sep) and path != ROOT:
            bad.append(f"{os.path.relpath(f, ROOT)}: {target} leaves the repository")
        elif not os.path.exists(path):
            bad.append(f"{os.path.relpath(f, ROOT)}: {target} does not exist")
    for target in re.findall(r"`([^`\s]+)`", text):
        if not target.startswith(TOP) or any(c in target for c in "*<>{}[]"):
            continue
        n += 1
        if not os.path.exists(os.path.join(ROOT, target.rstrip(".,:;"))):
            bad.append(f"{os.path.relpath(f, ROOT)}: `{target}` does not exist")
for b in bad:
    print("FAIL:", b)
print(f"{n} links in {len(files)} files, {len(bad)} broken")
print(f"{int(not bad)} passed, {int(bool(bad))} failed")
sys.exit(1 if bad else 0)
