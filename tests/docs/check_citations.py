#!/usr/bin/env python3
"""The project's docs are what the code, the config and the docs cite: this check fails, naming
file:line, on

* a citation docs/<file>.md or docs/<file>.md#<anchor> whose file does not exist, or whose
  anchor no heading of that file produces (GitHub's anchors: the heading's text lowercased, every
  character that is not a letter, a digit, a space, '-' or '_' removed, spaces turned into '-',
  "-1", "-2", ... after a repeated heading); in docs/*.md also a same-file link ](#<anchor>);
* any mention of the team's outside documents that the code used to cite (the guides that are
  not in the repository), of an issue number, or a section sign after a docs file name (cite
  the section's anchor instead).

It reads the tracked files (git ls-files; every file when there is no git) of include/, src/,
apps/, tests/, benchmarks/, fuzz/, python/, examples/, scripts/, cmake/, .ci/, configs/*.yaml,
README.md, CMakeLists.txt, Makefile and docs/*.md.

    /usr/bin/python3 tests/docs/check_citations.py [SOURCE_DIR]
"""
import os
import re
import subprocess
import sys
import unicodedata

SCANNED_DIRS = ("include/", "src/", "apps/", "tests/", "benchmarks/", "fuzz/", "python/",
                "examples/", "scripts/", "cmake/", ".ci/")
SCANNED_FILES = ("README.md", "CMakeLists.txt", "Makefile")

# The patterns are built from pieces so that this file does not match them itself.
FORBIDDEN = [
    (re.compile("ALGO" + "RITHMS"), "an outside document: cite a section of docs/ instead"),
    (re.compile("ALG" + " §"), "an outside document: cite a section of docs/ instead"),
    (re.compile("ARCHI" + r"TECTURE\.md"), "an outside document: cite docs/design.md instead"),
    (re.compile("SAF" + r"ETY\.md"), "an outside document: cite docs/safety.md instead"),
    (re.compile("DEV" + r"ICES\.md"), "an outside document: cite docs/devices.md instead"),
    (re.compile("STY" + r"LE(\.md| §)"), "an outside document: say the rule, or cite docs/"),
    (re.compile(r"\.\./sha" + "red"), "an outside folder: cite a section of docs/ instead"),
    (re.compile(r"\b[Ii]ss" + r"ues? #?[0-9]+"), "an issue number: say what it meant instead"),
    (re.compile(r"docs/[A-Za-z0-9_-]+\.md \u00a7"), "a section sign after a doc: cite its #anchor"),
]

CITATION = re.compile(r"(?<![\w./-])docs/([A-Za-z0-9_-]+(?:/[A-Za-z0-9_-]+)*\.md)(#[\w-]+)?")
LOCAL_LINK = re.compile(r"\]\(#([\w-]+)\)")


def slug(heading):
    """GitHub's anchor of a heading's text."""
    text = heading.strip().lower()
    kept = []
    for ch in text:
        if ch in " -_" or unicodedata.category(ch)[0] in "LN" or unicodedata.category(ch) == "Mn":
            kept.append(ch)
    return "".join(kept).replace(" ", "-")


_anchor_cache = {}


def anchors(path):
    """The anchors the headings of a Markdown file produce (fenced code skipped)."""
    if path in _anchor_cache:
        return _anchor_cache[path]
    found, seen, fenced = set(), {}, False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.lstrip().startswith("```"):
                fenced = not fenced
                continue
            if fenced:
                continue
            m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
            if not m:
                continue
            a = slug(m.group(1))
            if a in seen:
                seen[a] += 1
                a = f"{a}-{seen[a]}"
            else:
                seen[a] = 0
            found.add(a)
    _anchor_cache[path] = found
    return found


def tracked_files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z"], capture_output=True,
                             check=True).stdout.decode()
        files = [f for f in out.split("\0") if f]
        if files:
            return files
    except (OSError, subprocess.CalledProcessError):
        pass
    files = []
    for d, dirs, names in os.walk(root):
        dirs[:] = [x for x in dirs if not x.startswith(".git") and not x.startswith("build")]
        for n in names:
            files.append(os.path.relpath(os.path.join(d, n), root))
    return files


def scanned(path):
    if path.startswith(SCANNED_DIRS) or path in SCANNED_FILES:
        return True
    if re.fullmatch(r"configs/[^/]+\.ya?ml", path) or re.fullmatch(r"docs/[^/]+\.md", path):
        return True
    return False


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(os.path.dirname(__file__), "..", ".."))
    errors = []
    files = [f for f in tracked_files(root) if scanned(f)]
    for rel in sorted(files):
        path = os.path.join(root, rel)
        if not os.path.isfile(path):
            continue
        try:
            with open(path, "rb") as f:
                data = f.read()
            if b"\0" in data:
                continue
            text = data.decode("utf-8")
        except (OSError, UnicodeDecodeError):
            continue
        is_doc = rel.startswith("docs/") and rel.endswith(".md")
        for n, line in enumerate(text.split("\n"), 1):
            for pattern, why in FORBIDDEN:
                m = pattern.search(line)
                if m:
                    errors.append(f"{rel}:{n}: '{m.group(0)}': {why}")
            for m in CITATION.finditer(line):
                doc = "docs/" + m.group(1)
                target = os.path.join(root, doc)
                if not os.path.isfile(target):
                    errors.append(f"{rel}:{n}: {m.group(0)}: no such file {doc}")
                    continue
                anchor = (m.group(2) or "")[1:]
                if m.group(2) is not None and anchor not in anchors(target):
                    errors.append(f"{rel}:{n}: {m.group(0)}: no heading of {doc} gives "
                                  f"the anchor '{anchor}'")
            if is_doc:
                for m in LOCAL_LINK.finditer(line):
                    if m.group(1) not in anchors(path):
                        errors.append(f"{rel}:{n}: (#{m.group(1)}): no heading of {rel} gives "
                                      f"that anchor")
    for e in errors:
        print(e)
    print(f"{len(files)} files read, {len(errors)} problem(s)")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
