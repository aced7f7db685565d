#!/usr/bin/env bash
# Lists the functions in src/ longer than 80 lines (STYLE.md: "a function fits a screen"):
#
#   scripts/check-function-length.sh [ROOT] [--max N]
#
# prints FILE:LINE name length for each, and exits 1 if one is not on the allow-list below. A
# function is a brace block opened at namespace or class level after a parameter list; its length
# runs from the line of its name to the line of its closing brace. Comments, string and character
# literals and preprocessor lines are blanked before the braces are matched; lambdas and local
# classes count as part of the function around them.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [[ $# -gt 0 && "$1" != --* ]]; then
  root=$1
  shift
fi
exec /usr/bin/python3 - "$root" "$@" <<'PY'
import os
import re
import sys

# Kept whole on purpose, with a comment at the function saying why.
ALLOWED = {"src/material/jh2_point.hpp:jh2_point_update"}

root = sys.argv[1]
max_lines = 80
args = sys.argv[2:]
if args[:1] == ["--max"] and len(args) == 2:
    max_lines = int(args[1])
elif args:
    sys.exit("usage: check-function-length.sh [ROOT] [--max N]")


def blank_non_code(text):
    """Comments, literals and preprocessor lines as spaces; newlines kept, so lines still count."""
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c == "#":
            # A preprocessor directive, with its continuation lines.
            while i < n and text[i] != "\n":
                if text[i] == "\\" and text[i + 1 : i + 2] == "\n":
                    out.append(" \n")
                    i += 2
                    continue
                out.append(" ")
                i += 1
            continue
        if c == "\n":
            line_start = True
            out.append(c)
            i += 1
            continue
        if c not in " \t":
            line_start = False
        if text.startswith("//", i):
            while i < n and text[i] != "\n":
                out.append(" ")
                i += 1
            continue
        if text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            out.append(re.sub(r"[^\n]", " ", text[i:end]))
            i = end
            continue
        raw = re.match(r'(?:u8|[uUL])?R"([^ ()\\\t\n]{0,16})\(', text[i:i + 24])
        if raw and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            close = ")" + raw.group(1) + '"'
            end = text.find(close, i + raw.end())
            end = n if end < 0 else end + len(close)
            out.append(re.sub(r"[^\n]", " ", text[i:end]))
            i = end
            continue
        if c in "\"'":
            # A digit separator (1'000) is not a character literal.
            if c == "'" and i > 0 and text[i - 1].isalnum() and text[i + 1 : i + 2].isalnum():
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (min(j, n - 1) + 1 - i))
            i = j + 1
            continue
        out.append(c)
        i += 1
    return "".join(out)


def strip_template_prefix(header):
    """`template <...>` heads (nested angles matched) taken off the front."""
    while True:
        m = re.match(r"\s*template\s*<", header)
        if not m:
            return header
        depth, j = 1, m.end()
        while j < len(header) and depth:
            depth += {"<": 1, ">": -1}.get(header[j], 0)
            j += 1
        header = header[j:]


def top_level(header):
    """The header with everything inside (), [] and {} blanked, so only its top level is seen."""
    out, depth = [], 0
    for ch in header:
        if ch in "([{":
            depth += 1
            out.append(ch if depth == 1 else " ")
        elif ch in ")]}":
            depth -= 1
            out.append(ch if depth == 0 else " ")
        else:
            out.append(ch if depth == 0 else " ")
    return "".join(out)


QUALIFIERS = r"(?:\s*(?:const|volatile|noexcept|override|final|mutable|&&|&|throw|requires\b.*|->.*|\(\s*\)))*\s*"


def classify(header):
    """'namespace', 'class', 'function' (with its name), 'init' (inside a constructor's
    initialiser list) or 'other' (an initialiser, an enum, ...)."""
    h = strip_template_prefix(header)
    h = re.sub(r"\[\[.*?\]\]", " ", h)
    flat = re.sub(r"\boperator\s*(\(\s*\)|[^\s(]+)", "operator", h)
    top = top_level(flat)
    if re.match(r"\s*(inline\s+)?namespace\b", h) or re.match(r'\s*extern\s*"', header):
        return "namespace", None
    if re.match(r"\s*(typedef\s+)?(class|struct|union)\b", h):
        m = re.match(r"\s*(?:typedef\s+)?(?:class|struct|union)\s+(?:alignas\s*\([^)]*\)\s*)?(\w+)", h)
        return "class", m.group(1) if m else None
    if re.match(r"\s*(typedef\s+)?enum\b", h) or "=" in top:
        return "other", None
    if "(" not in top:
        return "other", None
    # The signature: the name before the first top-level parameter list.
    m = re.search(r"((?:~?\w+\s*::\s*)*(?:operator|~?\w+))\s*\(", top)
    if not m:
        return "other", None
    name = re.sub(r"\s+", "", m.group(1))
    if name == "operator":
        op = re.search(r"\boperator\s*(\(\s*\)|[^\s(]+)", h)
        name = "operator" + re.sub(r"\s+", "", op.group(1)) if op else name
    rest = top[m.end() - 1 :]
    after_params = re.sub(r"^\(\s*\)", "", rest.lstrip())  # the parameter list, blanked by top_level
    if re.fullmatch(QUALIFIERS, after_params):
        return "function", name
    if re.match(QUALIFIERS + r":(?!:)", after_params):
        # A constructor's initialiser list: a brace after a member's name initialises it.
        return ("function", name) if re.search(r"[)}]\s*$", top) else ("init", name)
    return "other", None


def find_long_functions(path, rel):
    text = blank_non_code(open(path, encoding="utf-8", errors="replace").read())
    found = []
    stack = []  # ('namespace'|'class', name) for the open scopes at which functions may start
    header_start = 0  # where the text since the last ; { } at this level begins
    i, n = 0, len(text)
    line_of = lambda pos: text.count("\n", 0, pos) + 1

    def skip_block(pos):
        """The index after the brace matching the one at pos."""
        depth = 0
        while pos < n:
            if text[pos] == "{":
                depth += 1
            elif text[pos] == "}":
                depth -= 1
                if depth == 0:
                    return pos + 1
            pos += 1
        return n

    while i < n:
        c = text[i]
        if c == ";":
            header_start = i + 1
        elif c == "}":
            if stack:
                stack.pop()
            header_start = i + 1
        elif c == "{":
            header = text[header_start:i]
            # Access labels (public:) belong to the class, not to the next declaration.
            header = re.sub(r"^\s*(public|private|protected)\s*:", "", header)
            kind, name = classify(header)
            if kind in ("namespace", "class"):
                stack.append((kind, name))
                header_start = i + 1
            elif kind == "init":
                i = skip_block(i)  # keep the header: the constructor's body is still to come
                continue
            else:
                end = skip_block(i)
                if kind == "function":
                    short = name.split("::")[-1]
                    word = "operator" if short.startswith("operator") else re.escape(short) + r"\s*\("
                    at = re.search(r"(?<![\w~])" + word, text[header_start:i])
                    first = line_of(header_start + at.start() if at else i)
                    last = line_of(end - 1)
                    classes = [s[1] for s in stack if s[0] == "class" and s[1]]
                    qualified = "::".join(classes + [name])
                    found.append((rel, first, qualified, name.split("::")[-1], last - first + 1))
                i = end
                header_start = i
                continue
        i += 1
    return found


failures = 0
for dirpath, dirnames, filenames in sorted(os.walk(os.path.join(root, "src"))):
    dirnames.sort()
    for f in sorted(filenames):
        if not f.endswith((".hpp", ".cpp", ".cu", ".cuh", ".inl", ".h", ".cc")):
            continue
        path = os.path.join(dirpath, f)
        rel = os.path.relpath(path, root)
        for rel, line, qualified, short, length in find_long_functions(path, rel):
            if length <= max_lines:
                continue
            allowed = f"{rel}:{short}" in ALLOWED
            print(f"{rel}:{line} {qualified} {length}" + (" (allowed)" if allowed else ""))
            failures += 0 if allowed else 1
if failures:
    print(f"{failures} function(s) longer than {max_lines} lines", file=sys.stderr)
    sys.exit(1)
PY
