#!/usr/bin/env python3
"""Clang's thread-safety analysis over the sources that use lcplan/sync/mutex.h.

Compiles (syntax only) every translation unit of compile_commands.json that includes
lcplan/sync/mutex.h, itself or through a project header it includes, with clang++ and
-Wthread-safety -Werror=thread-safety, whatever compiler the build uses. First it compiles
thread_safety_negative.cc, which touches guarded state without its lock, and requires that to fail:
so the check cannot pass because the annotations expanded to nothing.

Usage: thread_safety_check.py BUILD_DIR [CLANGXX]   (CLANGXX default: clang++-14)
Exit status: 0 when every unit is clean, 1 on a thread-safety error, 2 on misuse.
"""
import json
import os
import re
import shlex
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
HEADER = "lcplan/sync/mutex.h"
FLAGS = ["-fsyntax-only", "-Wthread-safety", "-Werror=thread-safety"]
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def project_header(name):
    for base in (ROOT, os.path.join(ROOT, "core", "include")):
        path = os.path.join(base, name)
        if os.path.isfile(path):
            return path
    return None


def uses_mutex(path):
    """True if `path` or a project header it includes (one level) includes HEADER."""
    with open(path, encoding="utf-8", errors="replace") as f:
        names = INCLUDE.findall(f.read())
    if HEADER in names:
        return True
    for name in names:
        header = project_header(name)
        if header and HEADER in INCLUDE.findall(open(header, encoding="utf-8").read()):
            return True
    return False


def clang_args(entry, clangxx):
    """The entry's compile command for clang++, syntax only, thread-safety errors only."""
    args = entry["arguments"] if "arguments" in entry else shlex.split(entry["command"])
    while args and os.path.basename(args[0]) in ("ccache", "sccache"):
        args = args[1:]
    out, skip = [clangxx], False
    for a in args[1:]:
        if skip:
            skip = False
        elif a in ("-o", "-MF", "-MT", "-MQ"):
            skip = True
        elif a in ("-c", "-MD", "-MMD", "-Werror", "-Wall", "-Wextra") or a.startswith("-fsanitize"):
            continue
        else:
            out.append(a)
    return out + FLAGS


def run(args, cwd):
    r = subprocess.run(args, cwd=cwd, capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def main():
    if len(sys.argv) not in (2, 3):
        print(__doc__.strip().splitlines()[-2], file=sys.stderr)
        return 2
    build_dir = os.path.abspath(sys.argv[1])
    clangxx = sys.argv[2] if len(sys.argv) == 3 else "clang++-14"
    with open(os.path.join(build_dir, "compile_commands.json")) as f:
        entries = [e for e in json.load(f)
                   if e["file"].startswith(ROOT + os.sep)
                   and not e["file"].startswith(build_dir + os.sep)]
    units = [e for e in entries if uses_mutex(e["file"])]
    if not units:
        print("thread-safety: no source includes " + HEADER, file=sys.stderr)
        return 2
    # The negative case compiles with the flags of a unit that uses the header.
    negative = dict(units[0], file=os.path.join(HERE, "thread_safety_negative.cc"))
    args = [a for a in clang_args(units[0], clangxx) if a != units[0]["file"]]
    code, text = run(args + [negative["file"]], units[0]["directory"])
    if code == 0 or "-Wthread-safety" not in text:
        print("thread-safety: thread_safety_negative.cc compiled cleanly or failed for another "
              "reason; the check is broken:\n" + text, file=sys.stderr)
        return 1
    failed = []
    for e in units:
        code, text = run(clang_args(e, clangxx), e["directory"])
        if code != 0:
            failed.append(os.path.relpath(e["file"], ROOT))
            sys.stderr.write(text)
    print("thread-safety: %d of %d units clean (%s)" % (len(units) - len(failed), len(units),
                                                       clangxx))
    if failed:
        print("thread-safety: errors in " + ", ".join(failed), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
