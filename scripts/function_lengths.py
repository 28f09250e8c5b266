#!/usr/bin/env python3
"""Lists the longest functions in the project's C++ sources and fails past a limit.

Usage: function_lengths.py [--limit=N] [--top=K] ROOT

A function is a brace block whose opening is not a namespace, class, struct,
union, enum, extern "C" or initialiser list, and that is not inside another
function (lambdas count towards their enclosing function; a TEST(...) body is a
function). Its length is the number of lines from the line of its signature's
start to its closing brace. Comments, string and character literals are
skipped, so braces in them do not count. Exit status 1 when any function is
longer than --limit lines (default 150), listing each.
"""
import argparse
import os
import re
import sys

SOURCE_DIRS = ("estimation", "identification", "learning", "problems",
               "benchmarks", "tests", "examples")
EXTENSIONS = (".cc", ".h", ".cpp", ".hpp")


def strip(text):
    """Blanks comments and literals, keeping newlines so line numbers hold."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = ")" + m.group(1) + '"'
            j = text.find(end, i + m.end())
            j = n if j < 0 else j + len(end)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # digit separator 1'000
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (j + 1 - i))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


NOT_FUNCTION = re.compile(
    r"(^|[\s:;}])(namespace|class|struct|union|enum)\b|extern\s*$|=\s*$|"
    r"(^|[^\w])return\s*$|[\[,(]\s*$|\{\s*$")


def functions(text):
    """Yields (start_line, end_line, signature) of each outermost function."""
    text = strip(text)
    stack = []  # kinds of open blocks: 'scope' or 'function' or 'other'
    last_stop = 0  # index after the last ';', '{' or '}' at scope level
    start = None
    for i, c in enumerate(text):
        if c == "{":
            if "function" in stack:
                stack.append("other")
                continue
            head = text[last_stop:i]
            if NOT_FUNCTION.search(head.strip() and head or " ") or "(" not in head:
                kind = "scope"
            else:
                kind = "function"
                lead = len(head) - len(head.lstrip())
                start = (text.count("\n", 0, last_stop + lead) + 1,
                         " ".join(head.split())[:80])
            stack.append(kind)
            last_stop = i + 1
        elif c == "}":
            kind = stack.pop() if stack else "scope"
            if kind == "function":
                yield start[0], text.count("\n", 0, i) + 1, start[1]
            if "function" not in stack:
                last_stop = i + 1
        elif c == ";" and "function" not in stack:
            last_stop = i + 1


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--limit", type=int, default=150)
    parser.add_argument("--top", type=int, default=0)
    parser.add_argument("root")
    args = parser.parse_args()
    found = []
    for folder in SOURCE_DIRS:
        for dirpath, _, files in os.walk(os.path.join(args.root, folder)):
            for name in files:
                if not name.endswith(EXTENSIONS):
                    continue
                path = os.path.join(dirpath, name)
                with open(path, encoding="utf-8") as f:
                    text = f.read()
                rel = os.path.relpath(path, args.root)
                for first, last, sig in functions(text):
                    found.append((last - first + 1, rel, first, sig))
    found.sort(reverse=True)
    for length, rel, first, sig in found[:args.top]:
        print(f"{length:5d} {rel}:{first} {sig}")
    over = [f for f in found if f[0] > args.limit]
    for length, rel, first, sig in over:
        print(f"too long ({length} > {args.limit} lines): {rel}:{first} {sig}",
              file=sys.stderr)
    print(f"{len(found)} functions, longest {found[0][0] if found else 0} lines, "
          f"{len(over)} over {args.limit}")
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
