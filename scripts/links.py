#!/usr/bin/python3
"""Every link of the repository's Markdown that points into the repository resolves (a ctest).

  scripts/links.py [FILE.md ...]    default: README.md, docs/*.md, bench/*.md

A link [text](target) whose target is not a URL (no scheme) must name a file or folder that exists, relative to
the Markdown file, and must not leave the repository; so must a path in backticks that starts at one of the
repository's top folders (`src/...`, `tests/...`, `petsc_options/...`, ...), from the repository's root (a glob
such as `results/les_bench*.md` is left alone). Anchors (#...) are not checked.

"Exists" means what a clean clone has: a file git tracks or a folder holding one, so a file left in the work tree
but never added fails here as it would in CI. A path git ignores (a run's output folder such as `bench/work`) is
where the runs write, named on purpose, and passes. Outside a git work tree the file system decides.
"""
import glob, os, re, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOP = ("src/", "tests/", "bench/", "petsc_options/", "scripts/", "docs/", ".ci/")
files = [os.path.abspath(f) for f in sys.argv[1:]] or [os.path.join(ROOT, "README.md")] + sorted(
    glob.glob(os.path.join(ROOT, "docs", "*.md")) + glob.glob(os.path.join(ROOT, "bench", "*.md")))

def tracked_paths():
    """The files git tracks and their folders, relative to ROOT; None outside a git work tree."""
    try:
        out = subprocess.run(["git", "-C", ROOT, "ls-files", "-z"], capture_output=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    paths = set()
    for f in out.decode().split("\0"):
        while f:
            paths.add(f)
            f = os.path.dirname(f)
    return paths


TRACKED = tracked_paths()


def exists(path):
    """path (absolute, inside ROOT) is in a clean clone, or is an output folder git ignores."""
    if TRACKED is None:
        return os.path.exists(path)
    rel = os.path.relpath(path, ROOT)
    if rel == "." or rel in TRACKED:
        return True
    # "bench/work/" in .gitignore matches only a folder: ask for the name as a folder too (a clean clone has none)
    return any(subprocess.run(["git", "-C", ROOT, "check-ignore", "-q", r]).returncode == 0 for r in (rel, rel + "/"))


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
        elif not exists(path):
            bad.append(f"{os.path.relpath(f, ROOT)}: {target} does not exist")
    for target in re.findall(r"`([^`\s]+)`", text):
        if not target.startswith(TOP) or any(c in target for c in "*<>{}[]"):
            continue
        n += 1
        if not exists(os.path.join(ROOT, target.rstrip(".,:;"))):
            bad.append(f"{os.path.relpath(f, ROOT)}: `{target}` does not exist")
for b in bad:
    print("FAIL:", b)
print(f"{n} links in {len(files)} files, {len(bad)} broken")
print(f"{int(not bad)} passed, {int(bool(bad))} failed")
sys.exit(1 if bad else 0)
