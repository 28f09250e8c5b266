#!/usr/bin/env python3
"""Fails when a tracked file cites a document or path outside the repository.

Usage: check_citations.py [--strict] [ROOT]

The project's rule: design notes live in docs/, and every citation points inside the
repository, so that a clone is self-contained. This script reads every file git tracks
under ROOT (default: the checkout this script is in; the whole tree minus build*/ and
out/ when git is not available), skips binary files and itself, and reports, as
"path:line: what: the line":

  errors (exit status 1)
  - a citation of the external design document (its file name, or "DESIGN sec./section");
  - a relative path to the shared folder next to the checkout (../shared, from any
    depth), or any other relative path that climbs out of the repository, resolved from
    the citing file's folder;
  - an absolute path under /work/ that is not the repository itself (e.g. /work/shared/,
    or a binary kept next to the checkout);
  - a citation of a design note docs/NAME.md that does not exist in the repository;

  warnings (exit status 0; errors with --strict)
  - an absolute path into this checkout (ROOT/..., or /work/main/..., the path the
    project's recorded commands use): it points inside the repository, but only on a
    machine with the same layout; a relative path says the same everywhere.

Exit status 0 when there are no errors, 1 otherwise, 2 on bad usage.
"""
import argparse
import os
import re
import subprocess
import sys

# The external document, by name ("DESIGN" followed by ".md"), or as "DESIGN sec. N".
DESIGN_DOC = re.compile(r"\bDESIGN(?:\.md\b|\s+(?:sec\b|section\b|§))")
# A run of ../ components and what follows, not preceded by a path character.
RELATIVE_UP = re.compile(r"(?<![\w.~/])((?:\.\./)+[\w.\-/]*)")
# The shared folder next to the checkout, however it is reached (../shared, ../../shared).
SHARED_UP = re.compile(r"(?:\.\./)+shared\b")
# A design note of the repository, docs/NAME.md (must exist).
DOCS_PAGE = re.compile(r"(?<![\w.~/-])docs/[\w.\-/]+\.md\b")
# An absolute path under /work/, not part of a longer path or URL.
ABSOLUTE_WORK = re.compile(r"(?<![\w.~/])/work/[\w.\-/]*")
# The checkout path the project's recorded commands and outputs use.
CHECKOUT_ALIASES = ("/work/main",)
SELF = os.path.realpath(__file__)


def tracked_files(root):
    """Paths (relative to root) of the files git tracks, or of the whole tree."""
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True,
                             capture_output=True).stdout
        return [p for p in out.decode("utf-8", "replace").split("\0") if p]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for folder, dirs, names in os.walk(root):
            dirs[:] = [d for d in dirs
                       if d != ".git" and d != "out" and not d.startswith("build")]
            files += [os.path.relpath(os.path.join(folder, n), root) for n in names]
        return files


def inside(path, root):
    return path == root or path.startswith(root + os.sep)


def check_line(rel, line, root, checkouts):
    """Yields (is_error, what) for each finding on one line of file rel."""
    if DESIGN_DOC.search(line):
        yield True, "cites the design document outside the repository (use docs/)"
    shared = SHARED_UP.search(line)
    if shared:
        yield True, "cites the shared folder outside the repository: " + shared.group(0)
    for m in DOCS_PAGE.finditer(line):
        if not os.path.isfile(os.path.join(root, m.group(0))):
            yield True, "cites a docs/ page that does not exist: " + m.group(0)
    folder = os.path.dirname(os.path.join(root, rel))
    for m in RELATIVE_UP.finditer(line):
        if SHARED_UP.match(m.group(1)):
            continue  # reported above
        target = os.path.normpath(os.path.join(folder, m.group(1)))
        if not inside(target, root):
            yield True, "relative path outside the repository: " + m.group(1)
    for m in ABSOLUTE_WORK.finditer(line):
        path = os.path.normpath(m.group(0))
        if any(inside(path, c) for c in checkouts):
            yield False, "absolute path into the checkout (make it relative): " + m.group(0)
        else:
            yield True, "absolute path outside the repository: " + m.group(0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("root", nargs="?",
                    default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap.add_argument("--strict", action="store_true",
                    help="absolute paths into the checkout are errors too")
    args = ap.parse_args()
    root = os.path.realpath(args.root)
    if not os.path.isdir(root):
        print("check_citations: not a folder: " + args.root, file=sys.stderr)
        return 2
    checkouts = [root] + [os.path.normpath(c) for c in CHECKOUT_ALIASES]
    errors = warnings = files = 0
    for rel in sorted(tracked_files(root)):
        path = os.path.join(root, rel)
        if os.path.realpath(path) == SELF or not os.path.isfile(path):
            continue
        with open(path, "rb") as f:
            data = f.read()
        if b"\0" in data:
            continue  # binary
        files += 1
        for number, line in enumerate(data.decode("utf-8", "replace").splitlines(), 1):
            for is_error, what in check_line(rel, line, root, checkouts):
                error = is_error or args.strict
                errors += error
                warnings += not error
                print("%s:%d: %s: %s: %s" % (rel, number, "error" if error else "warning",
                                             what, line.strip()),
                      file=sys.stdout if error else sys.stderr)
    print("check_citations: %d files, %d errors, %d warnings" % (files, errors, warnings),
          file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
