#!/usr/bin/env python3
"""Checks that the repository stands alone and that its includes are in order.

    scripts/check-sources.py standalone [--root DIR]   no citation of a file outside the
                                                       repository or of a tracker's issue
    scripts/check-sources.py includes [--root DIR]     #include blocks in the house order
    scripts/check-sources.py includes --fix            rewrite include blocks in that order
    scripts/check-sources.py --self-test               prove both checks can fail

standalone (ctest `standalone`): every tracked text file of code and prose (C++, Python,
shell, CMake, JavaScript, HTML, Markdown, pattern files) is read; a line that points
outside the repository (`../shared`, an absolute `/work/` or home path, SPEC.md, a paper
file such as paper.pdf) or names a tracker's issue or pull request (`issue 12`, `#12` after
"issue", `/issues/12`, `PR #12`) fails with FILE:LINE. Recorded run data (JSON, CSV, JSON
Lines, SVG) is not prose and is not read: a manifest records the paths it was run with.

includes (ctest `includes`, docs/architecture.md "Conventions"): in every C++ file of src/,
tests/, bench/ and fuzz/, the includes of the first include block (up to the first line that
is neither an include, blank, a comment nor a preprocessor guard) come in this order:
  1. a .cpp file's own header ("module/name.hpp" for module/name.cpp), if it exists;
  2. C and POSIX headers (<unistd.h>, <sys/wait.h>);
  3. C++ standard headers (<vector>);
  4. other libraries (<fmt/format.h>, <nlohmann/json.hpp>, <CLI/CLI.hpp>, <gtest/gtest.h>);
  5. swarmform's own headers ("core/pattern.hpp"),
each group alphabetical and separated from the next by one blank line.
Every problem is printed as FILE:LINE: what is wrong; the exit code is 1 when there is any.
"""
import argparse
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

# ---------------------------------------------------------------------------- standalone

PROSE_SUFFIXES = {".cpp", ".hpp", ".h", ".cc", ".py", ".sh", ".cmake", ".mjs", ".js", ".html", ".css", ".md",
                  ".txt", ".in"}
PROSE_NAMES = {"Makefile", "CMakeLists.txt", "README", "run"}
OUTSIDE = [
    (re.compile(r"\.\./+shared\b"), "cites ../shared, a folder outside the repository"),
    (re.compile(r"(?<![\w.])/work/"), "cites an absolute /work/ path outside the repository"),
    (re.compile(r"(?<![\w.])(?:/home/\w+|/root)/"), "cites a home directory path outside the repository"),
    (re.compile(r"\bSPEC\.md\b"), "cites SPEC.md, a file outside the repository (cite docs/method.md)"),
    (re.compile(r"\bpaper\.(?:pdf|tex|txt|md)\b", re.IGNORECASE),
     "cites the paper's file, which is outside the repository (cite docs/method.md)"),
    (re.compile(r"\b(?:issue|ticket|bug)s?\s*(?:#\s*)?\d+\b", re.IGNORECASE), "names a tracker's issue number"),
    (re.compile(r"/(?:issues|pull)/\d+\b"), "links a tracker's issue or pull request"),
    (re.compile(r"\bPR\s*#?\d+\b"), "names a pull request number"),
]
# This script names the patterns it looks for; its own lines are not citations.
SELF = "scripts/check-sources.py"


def tracked_files(root):
    root = Path(root)
    try:
        out = subprocess.run(["git", "-C", str(root), "ls-files", "-z"], capture_output=True, check=True).stdout
        names = [n for n in out.decode("utf-8", "replace").split("\0") if n]
    except (OSError, subprocess.CalledProcessError):
        names = [p.relative_to(root).as_posix() for p in root.rglob("*") if p.is_file() and ".git" not in p.parts]
    return [n for n in names if (root / n).is_file()]


def standalone_problems(root):
    root = Path(root)
    problems = []
    for name in sorted(tracked_files(root)):
        path = Path(name)
        if name == SELF or "node_modules" in path.parts:
            continue
        if path.suffix not in PROSE_SUFFIXES and path.name not in PROSE_NAMES:
            continue
        text = (root / name).read_text(encoding="utf-8", errors="replace")
        for number, line in enumerate(text.splitlines(), 1):
            for pattern, what in OUTSIDE:
                if pattern.search(line):
                    problems.append(f"{name}:{number}: {what}: {line.strip()[:120]}")
                    break
    return problems

# ------------------------------------------------------------------------------ includes

CXX_SUFFIXES = {".cpp", ".hpp", ".h", ".cc"}
CXX_FOLDERS = ("src", "tests", "bench", "fuzz")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
NEUTRAL = re.compile(r"^\s*(?://.*|/\*.*\*/\s*|#\s*pragma\s+once\s*|)$")
GROUP_NAMES = {0: "its own header", 1: "C/POSIX headers", 2: "C++ standard headers", 3: "other libraries' headers",
               4: "swarmform headers"}


def include_group(path, root, kind, name):
    if kind == '"':
        own = own_header(path, root)
        return 0 if own == name else 4
    if name.endswith(".h") and "/" not in name or name.startswith(("sys/", "arpa/", "netinet/")):
        return 1
    if "/" not in name and "." not in name:
        return 2
    return 3


def own_header(path, root):
    """The include name of a .cpp file's own header, when there is one."""
    if path.suffix not in (".cpp", ".cc"):
        return None
    header = path.with_suffix(".hpp")
    if not header.exists():
        return None
    rel = path.relative_to(root)
    base = rel.parts[0]
    if base == "src":
        return header.relative_to(root / "src").as_posix()
    return header.relative_to(root).as_posix()


def include_block(lines):
    """(first, last) line indices of the first include block, or None when there is none."""
    first = last = None
    for i, line in enumerate(lines):
        if INCLUDE.match(line):
            if first is None:
                first = i
            last = i
        elif first is not None and not NEUTRAL.match(line):
            break
    return None if first is None else (first, last)


def sorted_block(path, root, lines, first, last):
    """The block's includes in the house order (comments directly above an include move with it)."""
    entries, pending = [], []
    for line in lines[first:last + 1]:
        match = INCLUDE.match(line)
        if match:
            group = include_group(path, root, match.group(1), match.group(2))
            entries.append((group, match.group(2), pending + [line.rstrip()]))
            pending = []
        elif line.strip():
            pending.append(line.rstrip())
    out, previous = [], None
    for group, _, text in sorted(entries, key=lambda e: (e[0], e[1])):
        if previous is not None and group != previous:
            out.append("")
        out.extend(text)
        previous = group
    return out + pending


def cxx_files(root):
    root = Path(root)
    for folder in CXX_FOLDERS:
        base = root / folder
        if base.is_dir():
            for path in sorted(base.rglob("*")):
                if path.suffix in CXX_SUFFIXES and path.is_file() and "node_modules" not in path.parts:
                    yield path


def include_problems(root, fix=False):
    root = Path(root)
    problems = []
    for path in cxx_files(root):
        lines = path.read_text(encoding="utf-8").splitlines()
        block = include_block(lines)
        if block is None:
            continue
        first, last = block
        want = sorted_block(path, root, lines, first, last)
        have = [l.rstrip() for l in lines[first:last + 1]]
        if want == have:
            continue
        shown = path.relative_to(root).as_posix()
        if fix:
            path.write_text("\n".join(lines[:first] + want + lines[last + 1:]) + "\n", encoding="utf-8")
            problems.append(f"{shown}: includes reordered")
            continue
        # Name the first line that differs, and why.
        for offset, (h, w) in enumerate(zip(have + [""] * len(want), want)):
            if h != w:
                match = INCLUDE.match(w)
                if match:
                    group = include_group(path, root, match.group(1), match.group(2))
                    problems.append(f"{shown}:{first + offset + 1}: expected {w.strip()} here ({GROUP_NAMES[group]} "
                                    "come in the order of scripts/check-sources.py, alphabetical, a blank line "
                                    "between groups)")
                else:
                    problems.append(f"{shown}:{first + offset + 1}: expected a blank line between include groups")
                break
    return problems

# ----------------------------------------------------------------------------- self test


def self_test(root):
    root = Path(root)
    failures = []
    for name, problems in (("standalone", standalone_problems(root)), ("includes", include_problems(root))):
        if problems:
            failures.append(f"the repository itself does not pass `{name}`: {problems[:3]!r}")
    with tempfile.TemporaryDirectory() as tmp:
        copy = Path(tmp) / "tree"
        for folder in ("src", "docs", "scripts"):
            shutil.copytree(root / folder, copy / folder)
        # standalone: a comment citing a file outside the repository, and an issue number.
        victim = copy / "src" / "core" / "cell.hpp"
        lines = victim.read_text(encoding="utf-8").splitlines()
        victim.write_text("\n".join(lines[:1] + ["// as ../shared/SPEC.md says (issue 7)"] + lines[1:]) + "\n",
                          encoding="utf-8")
        doc = copy / "docs" / "method.md"
        doc.write_text(doc.read_text(encoding="utf-8") + "\nSee /work/shared/paper.pdf and PR #3.\n", encoding="utf-8")
        got = standalone_problems(copy)
        if not any(p.startswith("src/core/cell.hpp:2: ") for p in got):
            failures.append(f"standalone: a comment citing ../shared was not reported: {got!r}")
        if not any(p.startswith("docs/method.md:") and "/work/" in p for p in got):
            failures.append(f"standalone: a doc citing /work/shared was not reported: {got!r}")
        for text in ("fixes issue #12", "see SPEC.md", "tracker/issues/4", "paper.pdf, page 3"):
            if not any(p.search(text) for p, _ in OUTSIDE):
                failures.append(f"standalone: {text!r} is not recognised")
        for text in ("the paper (section 7)", "src/paper/paper_claims.hpp", "docs/method.md §3", "robot 12"):
            if any(p.search(text) for p, _ in OUTSIDE):
                failures.append(f"standalone: {text!r} is reported but is fine")
        run = subprocess.run([sys.executable, str(root / SELF), "standalone", "--root", str(copy)],
                             capture_output=True, text=True)
        if run.returncode != 1 or "src/core/cell.hpp:2:" not in run.stdout:
            failures.append(f"standalone: the command exited {run.returncode} with {run.stdout[:300]!r}")
        # includes: a swarmform header above a standard one, and a missing own-header-first.
        victim = copy / "src" / "core" / "pattern_file.cpp"
        text = victim.read_text(encoding="utf-8")
        bad = text.replace('#include "core/pattern_file.hpp"\n', "", 1).replace(
            "#include <algorithm>\n", '#include <algorithm>\n#include "core/pattern_file.hpp"\n', 1)
        victim.write_text(bad, encoding="utf-8")
        got = include_problems(copy)
        if not any(p.startswith("src/core/pattern_file.cpp:") for p in got):
            failures.append(f"includes: a misplaced own header was not reported: {got!r}")
        run = subprocess.run([sys.executable, str(root / SELF), "includes", "--root", str(copy)],
                             capture_output=True, text=True)
        if run.returncode != 1 or "src/core/pattern_file.cpp:" not in run.stdout:
            failures.append(f"includes: the command exited {run.returncode} with {run.stdout[:300]!r}")
        include_problems(copy, fix=True)
        fixed = [l for l in victim.read_text(encoding="utf-8").splitlines() if INCLUDE.match(l)]
        if include_problems(copy) or fixed[0] != '#include "core/pattern_file.hpp"':
            failures.append("includes: --fix does not restore the order")
    for f in failures:
        print(f"self-test: {f}")
    if not failures:
        print("self-test: both checks pass on the repository and fail on injected citations and a bad include order")
    return 1 if failures else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("check", nargs="?", choices=["standalone", "includes"])
    parser.add_argument("--root", default=Path(__file__).resolve().parent.parent, help="the repository to check")
    parser.add_argument("--fix", action="store_true", help="includes: rewrite the blocks in order")
    parser.add_argument("--self-test", action="store_true", help="prove that both checks can fail")
    args = parser.parse_args()
    if args.self_test:
        return self_test(args.root)
    if args.check == "standalone":
        problems = standalone_problems(args.root)
        ok = "standalone: no file cites a file outside the repository or a tracker's issue"
    elif args.check == "includes":
        problems = include_problems(args.root, fix=args.fix)
        if args.fix:
            for p in problems:
                print(p)
            return 0
        ok = "includes: every include block is in the house order"
    else:
        parser.error("name a check: standalone or includes (or --self-test)")
    for p in problems:
        print(p)
    if not problems:
        print(ok)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
