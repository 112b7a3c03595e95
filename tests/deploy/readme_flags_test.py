#!/usr/bin/python3
"""The README's server flags table equals `lcplan-server --help`: the same flags, each with the
help's default and environment variable, and no flag the program does not have.

Usage: readme_flags_test.py LCPLAN_SERVER README.md
"""
import re
import subprocess
import sys


def help_flags(binary):
    text = subprocess.run([binary, "--help"], check=True, capture_output=True, text=True).stdout
    flags = {}
    current = None
    for line in text.splitlines():
        m = re.match(r"^\s{2}(--[a-z0-9-]+)(\{[^}]*\})?(?:\s+[A-Z][A-Z:]*(?: in \[[^]]*\])?(?:=(\S*))?)?", line)
        if m and m.group(1) != "--help":
            current = m.group(1)
            flags[current] = {"default": m.group(3) or "", "env": "", "flag": m.group(2) is not None}
        elif re.match(r"^\s{2}\S", line):
            current = None
        if current:
            env = re.search(r"\(Env:(\w+)\)", line)
            if env:
                flags[current]["env"] = env.group(1)
    return flags


def readme_flags(path):
    text = open(path).read()
    m = re.search(r"<!-- flags-table:begin -->\n(.*?)<!-- flags-table:end -->", text, re.S)
    if not m:
        sys.exit("FAIL: %s has no flags-table:begin/end markers" % path)
    rows = {}
    for line in m.group(1).splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 4 or not cells[0].startswith("`--"):
            continue
        rows[cells[0].strip("`")] = {"env": cells[1].strip("`"), "default": cells[2]}
    return rows


def main():
    binary, readme = sys.argv[1], sys.argv[2]
    have = help_flags(binary)
    table = readme_flags(readme)
    errors = []
    if len(have) < 10:
        errors.append("parsed only %d flags from --help: %s" % (len(have), sorted(have)))
    for flag, h in have.items():
        row = table.get(flag)
        if row is None:
            errors.append("%s is in --help but not in the README table" % flag)
            continue
        if row["env"] != h["env"]:
            errors.append("%s: README says environment %r, --help says %r" % (flag, row["env"], h["env"]))
        if h["flag"]:
            continue
        if h["default"]:
            if row["default"] != "`%s`" % h["default"]:
                errors.append("%s: README default %s, --help default %s" % (flag, row["default"], h["default"]))
        elif not row["default"].startswith("(empty"):
            errors.append("%s: --help has no default, README says %s" % (flag, row["default"]))
    for flag in table:
        if flag not in have:
            errors.append("%s is in the README table but lcplan-server has no such flag" % flag)
    for e in errors:
        print("FAIL: " + e, file=sys.stderr)
    if errors:
        sys.exit(1)
    print("readme_flags_test: %d flags agree" % len(have))


if __name__ == "__main__":
    main()
