#!/usr/bin/env python3
"""The shape of the C++ code: the largest source files and the longest functions.

    scripts/code-shape.py [--top N] [--files-over L] [--functions-over L] [DIR ...]

DIR defaults to the library and tool folders (solver postproc studies geometry core reports tools
bench; tests/ is left out). A file is any *.cpp, *.hpp, *.h or *.inc under them; its size is its
line count. A function is a brace block whose header (the text since the previous ';', '{' or
'}') ends in a parameter list, optionally followed by qualifiers, a trailing return type or a
constructor's initialiser list, and that is not inside another function (a lambda counts
towards the function around it). Its length runs from the first line of its header
(a template<...> line included) to its closing brace. Comments, string and character literals
(raw strings included) and preprocessor lines are blanked before the braces are matched.

The heuristic is good enough for this code base, not a C++ parser: a macro that opens a brace
it does not close would confuse it.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
from dataclasses import dataclass

DEFAULT_DIRS = ["solver", "postproc", "studies", "geometry", "core", "reports", "tools", "bench"]
EXTENSIONS = (".cpp", ".hpp", ".h", ".inc")
CONTROL = {"if", "for", "while", "switch", "catch", "do", "else", "try", "return", "sizeof",
           "alignof", "decltype", "noexcept", "static_assert", "requires"}
NON_FUNCTION_HEADS = re.compile(r"\b(namespace|struct|class|union|enum)\b")
QUALIFIERS = re.compile(
    r"^(\s|const\b|volatile\b|noexcept(\s*\([^()]*\))?|override\b|final\b|mutable\b|&&|&|"
    r"->[^{;]*|requires\b[^{;]*)*$")


@dataclass
class Function:
    path: str
    first_line: int
    last_line: int
    name: str

    @property
    def lines(self) -> int:
        return self.last_line - self.first_line + 1


def blank_non_code(text: str) -> str:
    """Replaces comments, literals and preprocessor lines by spaces, newlines kept."""
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c == "#":
            # a preprocessor line, with its continuations
            j = i
            while j < n and text[j] != "\n":
                if text[j] == "\\" and j + 1 < n and text[j + 1] == "\n":
                    j += 2
                    out.append("\n")
                    continue
                j += 1
            out.append(" " * 0)
            i = j
            continue
        if c == "\n":
            out.append(c)
            line_start = True
            i += 1
            continue
        if c in " \t":
            out.append(c)
            i += 1
            continue
        line_start = False
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            i = j
            continue
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:j]))
            i = j
            continue
        m = re.match(r'(?:u8|u|U|L)?R"([^()\\ ]{0,16})\(', text[i:i + 24])
        if m and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            end = text.find(")" + m.group(1) + '"', i + m.end())
            end = n if end < 0 else end + len(m.group(1)) + 2
            out.append('""' + "".join(ch for ch in text[i:end] if ch == "\n"))
            i = end
            continue
        if c in "\"'":
            # a character literal, unless it is a digit separator (1'000)
            if c == "'" and i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum():
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
            continue
        out.append(c)
        i += 1
    return "".join(out)


def strip_balanced(text: str, open_c: str, close_c: str) -> str:
    """Removes every balanced open_c ... close_c group (innermost first)."""
    pattern = re.compile(re.escape(open_c) + r"[^" + re.escape(open_c + close_c) + r"]*" +
                         re.escape(close_c))
    previous = None
    while previous != text:
        previous = text
        text = pattern.sub(" ", text)
    return text


def function_name(header: str) -> str | None:
    """The function's name when the header is a function definition's, else None."""
    h = " ".join(header.split())
    if not h or NON_FUNCTION_HEADS.search(strip_balanced(h, "(", ")")):
        return None
    h = re.sub(r"\btemplate\s*<.*?>\s*(?=[A-Za-z_])", "", h) if h.startswith("template") else h
    h = re.sub(r"\[\[.*?\]\]", " ", h)
    # operator names may hold parentheses or '=': give them a plain name
    h = re.sub(r"\boperator\s*(\(\)|\[\]|[^\s(]+)\s*\(", "operator_op(", h)
    # the parameter list: the first top-level '(' ... matching ')'
    depth = 0
    start = end = -1
    angle_free = h
    for k, ch in enumerate(angle_free):
        if ch == "(":
            if depth == 0 and start < 0:
                start = k
            depth += 1
        elif ch == ")":
            depth -= 1
            if depth == 0 and start >= 0:
                end = k
                break
    if start < 0 or end < 0:
        return None
    before = h[:start].rstrip()
    after = h[end + 1:]
    macro = re.match(r"^\s*\(", after)
    if macro and re.search(r"[A-Z_][A-Z_0-9]*$", before):
        # a name made by a macro, NAME_MACRO(name)(parameters): the second group is the list
        depth = 0
        for k in range(end + 1 + macro.end() - 1, len(h)):
            depth += {"(": 1, ")": -1}.get(h[k], 0)
            if depth == 0:
                before = h[:end + 1].rstrip()
                after = h[k + 1:]
                break
    if "=" in strip_balanced(before, "<", ">") or before.startswith(","):
        return None  # a variable initialised by a lambda or a call
    # a constructor's initialiser list after ':'
    init = re.match(r"^\s*(noexcept\s*)?:(?!:)", after)
    if init:
        after = ""
    elif not QUALIFIERS.match(after):
        return None
    m = re.search(r"([A-Za-z_~][A-Za-z_0-9]*(?:::[A-Za-z_~][A-Za-z_0-9]*)*(?:\([^()]*\))?)"
                  r"\s*(<[^()]*>)?$", before)
    if not m:
        return None
    name = m.group(1)
    if name.split("::")[-1] in CONTROL or name in CONTROL:
        return None
    if before == name and name.isupper() and ("_" in name or len(name) > 3):
        return None  # a macro invocation such as TEST_CASE(...)
    return name.replace("operator_op", "operator")


def functions_of(path: str, text: str) -> list[Function]:
    code = blank_non_code(text)
    found: list[Function] = []
    # stack entries: "function" or "block"
    stack: list[str] = []
    header_start = 0  # offset where the current header begins
    line_of = [0] * (len(code) + 1)
    line = 1
    for k, ch in enumerate(code):
        line_of[k] = line
        if ch == "\n":
            line += 1
    line_of[len(code)] = line
    open_function: list[tuple[int, str]] = []  # (first line, name) of the open function
    k = 0
    n = len(code)
    while k < n:
        ch = code[k]
        if ch == ";":
            header_start = k + 1
        elif ch == "{":
            header = code[header_start:k]
            in_function = "function" in stack
            name = None if in_function else function_name(header)
            if name is not None and re.search(r"\)\s*(noexcept\s*)?:(?!:)", header):
                # constructor: a '{' right after a name or '>' opens a member's initialiser
                prev = header.rstrip()[-1:] if header.strip() else ""
                if prev and (prev.isalnum() or prev in "_>"):
                    depth = 1
                    k += 1
                    while k < n and depth:
                        depth += {"{": 1, "}": -1}.get(code[k], 0)
                        k += 1
                    continue
            if name is not None:
                stripped = header.lstrip()
                first = line_of[header_start + (len(header) - len(stripped))]
                open_function.append((first, name))
                stack.append("function")
            else:
                stack.append("block")
            header_start = k + 1
        elif ch == "}":
            kind = stack.pop() if stack else "block"
            if kind == "function":
                first, name = open_function.pop()
                found.append(Function(path, first, line_of[k], name))
            header_start = k + 1
        k += 1
    return found


def source_files(dirs: list[str]) -> list[str]:
    files = []
    for d in dirs:
        if os.path.isfile(d):
            files.append(d)
            continue
        for root, subdirs, names in os.walk(d):
            subdirs[:] = sorted(s for s in subdirs if not s.startswith("build"))
            files.extend(os.path.join(root, f) for f in sorted(names) if f.endswith(EXTENSIONS))
    return files


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dirs", nargs="*", help="folders or files (default: %(default)s)",
                        default=[d for d in DEFAULT_DIRS if os.path.isdir(d)])
    parser.add_argument("--top", type=int, default=25, help="rows of each list (default 25)")
    parser.add_argument("--files-over", type=int, default=600,
                        help="also count the files over this many lines (default 600)")
    parser.add_argument("--functions-over", type=int, default=100,
                        help="also list every function over this many lines (default 100)")
    args = parser.parse_args()

    files = source_files(args.dirs)
    sizes = []
    functions: list[Function] = []
    for f in files:
        with open(f, encoding="utf-8", errors="replace") as fh:
            text = fh.read()
        sizes.append((text.count("\n") + (0 if text.endswith("\n") or not text else 1), f))
        functions.extend(functions_of(f, text))
    sizes.sort(key=lambda s: (-s[0], s[1]))
    functions.sort(key=lambda fn: (-fn.lines, fn.path, fn.first_line))

    total = sum(s for s, _ in sizes)
    print(f"# code shape of {' '.join(args.dirs)}: {len(files)} files, {total} lines, "
          f"{len(functions)} functions")
    over_files = [s for s in sizes if s[0] > args.files_over]
    over_functions = [fn for fn in functions if fn.lines > args.functions_over]
    print(f"# files over {args.files_over} lines: {len(over_files)}; "
          f"functions over {args.functions_over} lines: {len(over_functions)}")
    print(f"\n## largest files (lines)")
    for lines, f in sizes[:max(args.top, len(over_files))]:
        print(f"{lines:6d}  {f}")
    print(f"\n## longest functions (lines, file:first line, name)")
    for fn in functions[:max(args.top, len(over_functions))]:
        print(f"{fn.lines:6d}  {fn.path}:{fn.first_line}  {fn.name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
