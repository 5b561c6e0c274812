#!/usr/bin/env python3
"""Lists the functions of C++ sources longer than a limit (lines from the opening brace of the body
to its closing brace, lambdas and nested blocks included).

  function_length.py [--max N] [--top K] DIR...

A brace-counting scanner, not a parser: comments, string and character literals are blanked, then
every `{` whose header (the text since the previous `;`, `{` or `}`) has a parameter list and sits
directly in a namespace, class or file scope opens a function body. Prints the K longest bodies and
exits 1 if one is longer than N lines (default 120).
"""
import argparse
import os
import re
import sys

SCOPE_WORDS = re.compile(r"\b(namespace|class|struct|union|enum)\b")
CONTROL = re.compile(r"^\s*(if|for|while|switch|catch|do|else|return)\b")


def blank(text):
    """Replaces comments and literals by spaces, keeping newlines (so line numbers hold)."""
    out, i, n = [], 0, len(text)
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
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = ")" + m.group(1) + '"'
            j = text.find(end, i + m.end())
            j = n if j < 0 else j + len(end)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and (text[i - 1].isalnum()):  # digit separator 1'000
                out.append(c)
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    """Yields (name, first line, length in lines) of each function body in the file."""
    with open(path, encoding="utf-8", errors="replace") as f:
        text = blank(f.read())
    # Preprocessor lines are not code for this purpose.
    text = re.sub(r"(?m)^\s*#.*$", lambda m: " " * len(m.group(0)), text)
    stack = []  # (kind, start index, name)
    header_start = 0
    for i, c in enumerate(text):
        if c in ";":
            header_start = i + 1
        elif c == "{":
            header = text[header_start:i]
            enclosing = stack[-1][0] if stack else "scope"
            if enclosing == "scope" and "(" in header and not CONTROL.match(header) and \
                    not (SCOPE_WORDS.search(header.split("(")[0]) and "=" not in header):
                m = re.search(r"([~\w:<>]+)\s*\(", header)
                stack.append(("function", i, m.group(1) if m else header.strip()[:40]))
            elif enclosing == "scope" and (SCOPE_WORDS.search(header) or header.strip() == "" or
                                           'extern' in header):
                stack.append(("scope", i, ""))
            else:
                stack.append(("block", i, ""))
            header_start = i + 1
        elif c == "}":
            if stack:
                kind, start, name = stack.pop()
                if kind == "function":
                    first = text.count("\n", 0, start) + 1
                    last = text.count("\n", 0, i) + 1
                    yield name, first, last - first + 1
            header_start = i + 1


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--max", type=int, default=120)
    ap.add_argument("--top", type=int, default=5)
    ap.add_argument("dirs", nargs="+")
    a = ap.parse_args()
    found = []
    for d in a.dirs:
        for root, _, files in os.walk(d):
            for name in sorted(files):
                if name.endswith((".cpp", ".hpp", ".h", ".cc")):
                    p = os.path.join(root, name)
                    found += [(n, p, line, length) for n, line, length in functions(p)]
    found.sort(key=lambda f: -f[3])
    for n, p, line, length in found[: a.top]:
        print(f"{length:5d} lines  {p}:{line}  {n}")
    over = [f for f in found if f[3] > a.max]
    if over:
        print(f"{len(over)} function(s) longer than {a.max} lines", file=sys.stderr)
        return 1
    print(f"longest function: {found[0][3] if found else 0} lines (limit {a.max})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
