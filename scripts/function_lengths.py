#!/usr/bin/env python3
"""Lists the C++ functions longer than LIMIT lines under the given folders; exit status 1 if any.

usage: function_lengths.py LIMIT DIR...

A function is a brace-matched body opened at namespace level (not a namespace, class, struct,
enum or union body); lambdas and local classes count towards the function that holds them.
Comments, string literals and preprocessor lines are ignored when matching braces.
"""
import os
import re
import sys

TYPE_BODY = re.compile(r'(struct|class|enum|union)\s+\w+[^()]*$')


def long_functions(path, limit):
    with open(path, encoding='utf-8', errors='replace') as f:
        lines = f.read().split('\n')
    found = []
    depth = 0
    scopes = []  # depths at which a namespace or type body opened
    start = None
    signature = ''
    for number, line in enumerate(lines):
        if line.lstrip().startswith('#'):
            continue  # preprocessor lines carry no braces here
        code = re.sub(r'//.*', '', line)
        code = re.sub(r'"(\\.|[^"\\])*"', '""', code)
        code = re.sub(r"'(\\.|[^'\\])*'", "''", code)
        for ch in code:
            if ch == '{':
                if start is None and depth == len(scopes):
                    text = signature + line
                    if re.match(r'\s*(namespace|extern)', line) or ('namespace' in signature and ')' not in signature) \
                            or TYPE_BODY.search(text):
                        scopes.append(depth)
                    else:
                        start, name = number, text.strip()[:100]
                depth += 1
            elif ch == '}':
                depth -= 1
                if start is not None and depth == len(scopes):
                    if number - start + 1 > limit:
                        found.append((number - start + 1, start + 1, name))
                    start = None
                elif scopes and depth == scopes[-1]:
                    scopes.pop()
        if start is None:
            signature = '' if code.strip().endswith((';', '}')) else (signature + ' ' + code)[-200:]
    return found


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    limit = int(sys.argv[1])
    found = []
    for folder in sys.argv[2:]:
        for root, _, files in os.walk(folder):
            for name in sorted(files):
                if name.endswith(('.cpp', '.hpp')):
                    path = os.path.join(root, name)
                    found += [(n, path, line, what) for n, line, what in long_functions(path, limit)]
    for n, path, line, what in sorted(found, reverse=True):
        print(f'{path}:{line}: {n} lines (limit {limit}): {what}')
    sys.exit(1 if found else 0)


if __name__ == '__main__':
    main()
