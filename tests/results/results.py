#!/usr/bin/python3
"""The README's headline numbers as regression tests (tests/results/expected.json).

expected.json holds
  groups   NAME -> {command: what makes the group's results, dir: where it writes them, test: where it runs}
  results  ID -> {group, file (in the group's dir), path (dotted, into the file's JSON; "name=N" picks the
                  element of a list whose "name" is N, as in a Google Benchmark report), scale, unit,
                  value (expected, in unit), tolerance (absolute, in unit), digits (printed in the README)}
  checks   [{group, expr (Python over {ID} values), why}]: relations a finding rests on (closed < open loop)
  tables   NAME -> {header: [...], rows: [[cell, ...]]}: a cell's {ID} is the result's value to its digits

Usage:
  results.py compare GROUP DIR [--expected FILE]   every result of GROUP read from DIR against its value and
                                                   tolerance, then the group's checks; exit 1 on any miss
  results.py render README [--write]               the tables between <!-- results:NAME --> and
                                                   <!-- /results:NAME --> in README; exit 1 if README differs
                                                   (--write: rewrite README instead)
  results.py list [GROUP]                          every result with its command
Files: a JSON document, or a GoogleTest --gtest_output=json report: there the path is SUITE.TEST.PROPERTY, a
property recorded with RecordProperty; "*.json" lines are read as the file's last line when it is not JSON
(a tool's last stdout line).
"""
import argparse
import json
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_EXPECTED = os.path.join(HERE, "expected.json")
PLACEHOLDER = re.compile(r"\{([A-Za-z0-9_.\-]+)\}")


def load_expected(path):
    with open(path) as f:
        e = json.load(f)
    for rid, r in e["results"].items():
        for field in ("group", "file", "path", "value", "tolerance", "digits"):
            if field not in r:
                sys.exit(f"{path}: results.{rid}: no field '{field}'")
        if r["group"] not in e["groups"]:
            sys.exit(f"{path}: results.{rid}.group = \"{r['group']}\": no such group")
        if not r["tolerance"] >= 0:
            sys.exit(f"{path}: results.{rid}.tolerance = {r['tolerance']}: must be >= 0")
    return e


def read_document(path):
    with open(path) as f:
        text = f.read()
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        last = text.strip().splitlines()[-1] if text.strip() else ""
        try:
            return json.loads(last)
        except json.JSONDecodeError:
            raise ValueError(f"{path}: neither JSON nor a last line of JSON")


def gtest_property(doc, path):
    suite, test, prop = path.split(".", 2)
    for s in doc.get("testsuites", []):
        if s["name"] != suite:
            continue
        for t in s.get("testsuite", []):
            if t["name"] == test:
                if t.get("failures"):
                    raise ValueError(f"{suite}.{test} failed: {t['failures'][0].get('failure', '')[:300]}")
                if prop not in t:
                    raise ValueError(f"{suite}.{test} recorded no property '{prop}'")
                return float(t[prop])
    raise ValueError(f"no test {suite}.{test} in the report")


def lookup(doc, path):
    if isinstance(doc, dict) and "testsuites" in doc and isinstance(doc["testsuites"], list):
        return gtest_property(doc, path)
    node = doc
    for key in path.split("."):
        if isinstance(node, list) and key.startswith("name="):  # the element whose "name" is the rest
            found = [e for e in node if isinstance(e, dict) and e.get("name") == key[5:]]
            if not found:
                raise ValueError(f"no element named '{key[5:]}' (path {path})")
            node = found[0]
        elif isinstance(node, dict) and key in node:
            node = node[key]
        elif isinstance(node, list) and key.isdigit() and int(key) < len(node):
            node = node[int(key)]
        else:
            raise ValueError(f"no '{key}' (path {path})")
    return float(node)


def actual_value(r, directory, cache):
    path = os.path.join(directory, r["file"])
    if path not in cache:
        cache[path] = read_document(path)
    return lookup(cache[path], r["path"]) * r.get("scale", 1.0)


def fmt(value, digits):
    return f"{value:.{digits}f}"


def compare(args):
    e = load_expected(args.expected)
    if args.group not in e["groups"]:
        sys.exit(f"{args.expected}: no group '{args.group}' (groups: {', '.join(sorted(e['groups']))})")
    group = e["groups"][args.group]
    cache, values, misses = {}, {}, 0
    print(f"results {args.group}: {group['command']}")
    for rid, r in sorted(e["results"].items()):
        if r["group"] != args.group:
            continue
        unit = r.get("unit", "")
        try:
            v = actual_value(r, args.dir, cache)
        except (OSError, ValueError) as err:
            print(f"  MISS {rid}: {r['file']}: {err}")
            misses += 1
            continue
        values[rid] = v
        ok = math.isfinite(v) and abs(v - r["value"]) <= r["tolerance"]
        misses += not ok
        print(f"  {'ok  ' if ok else 'MISS'} {rid}: {v:.{r['digits'] + 2}f} {unit} "
              f"(expected {fmt(r['value'], r['digits'])} ± {r['tolerance']:g})")
    for c in e.get("checks", []):
        if c["group"] != args.group:
            continue
        names = PLACEHOLDER.findall(c["expr"])
        if any(n not in values for n in names):
            print(f"  MISS check {c['expr']}: a value is missing")
            misses += 1
            continue
        expr = PLACEHOLDER.sub(lambda m: repr(values[m.group(1)]), c["expr"])
        ok = bool(eval(expr, {"__builtins__": {}}, {}))
        misses += not ok
        print(f"  {'ok  ' if ok else 'MISS'} check {c['expr']} ({c['why']}): {expr}")
    if misses:
        print(f"results {args.group}: {misses} miss(es) against {args.expected}")
        return 1
    print(f"results {args.group}: all within tolerance")
    return 0


def render_table(e, name):
    t = e["tables"][name]

    def cell(text):
        def sub(m):
            rid = m.group(1)
            if rid not in e["results"]:
                sys.exit(f"tables.{name}: {{{rid}}} names no result")
            r = e["results"][rid]
            return fmt(r["value"], r["digits"])
        return PLACEHOLDER.sub(sub, text)

    lines = ["| " + " | ".join(t["header"]) + " |", "|" + "---|" * len(t["header"])]
    for row in t["rows"]:
        if len(row) != len(t["header"]):
            sys.exit(f"tables.{name}: a row of {len(row)} cells under {len(t['header'])} headers: {row}")
        lines.append("| " + " | ".join(cell(c) for c in row) + " |")
    return "\n".join(lines)


def render(args):
    e = load_expected(args.expected)
    with open(args.readme) as f:
        text = f.read()
    out, missing = text, []
    for name in e["tables"]:
        begin, end = f"<!-- results:{name} -->", f"<!-- /results:{name} -->"
        i, j = out.find(begin), out.find(end)
        if i < 0 or j < i:
            missing.append(name)
            continue
        out = out[:i + len(begin)] + "\n" + render_table(e, name) + "\n" + out[j:]
    if missing:
        print(f"{args.readme}: no markers for table(s) {', '.join(missing)}")
        return 1
    if args.write:
        if out != text:
            with open(args.readme, "w") as f:
                f.write(out)
        print(f"{args.readme}: {len(e['tables'])} tables rendered from {args.expected}")
        return 0
    if out != text:
        import difflib
        sys.stdout.writelines(difflib.unified_diff(text.splitlines(True), out.splitlines(True), args.readme,
                                                   "rendered from " + args.expected))
        print(f"{args.readme} differs from its tables rendered from {args.expected}: "
              f"run tests/results/results.py render README.md --write")
        return 1
    print(f"{args.readme}: {len(e['tables'])} tables match {args.expected}")
    return 0


def listing(args):
    e = load_expected(args.expected)
    for name, g in sorted(e["groups"].items()):
        if args.group and name != args.group:
            continue
        n = sum(1 for r in e["results"].values() if r["group"] == name)
        print(f"{name}: {n} results; command: {g['command']}; results in {g['dir']}; runs in {g['test']}")
    return 0


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--expected", default=DEFAULT_EXPECTED)
    sub = p.add_subparsers(dest="verb", required=True)
    c = sub.add_parser("compare")
    c.add_argument("group")
    c.add_argument("dir")
    r = sub.add_parser("render")
    r.add_argument("readme")
    r.add_argument("--write", action="store_true")
    lst = sub.add_parser("list")
    lst.add_argument("group", nargs="?")
    args = p.parse_args()
    return {"compare": compare, "render": render, "list": listing}[args.verb](args)


if __name__ == "__main__":
    sys.exit(main())
