#!/usr/bin/python3
"""The image's Debian packages stay in step with deploy/install-deps.sh. The Dockerfile's build
stage installs with the script itself; its runtime stage names the run-time libraries by hand,
and those must be the ones the build links:

1. the build stage runs `deploy/install-deps.sh --build-only`;
2. every package the runtime stage installs (but tini, the image's init) is installed on this
   machine as a dependency, direct or not, of a package `install-deps.sh --build-only --list`
   names: the library version the -dev packages bring (libgrpc++1.51 for libgrpc++-dev), not a
   stale or misspelt one;
3. every shared library that the built lcplan-server and lcplan load here belongs to a runtime
   package of the Dockerfile or one of its dependencies, or to a package every Debian image has
   (Priority: required), so the image starts (the image build's `ldd` check, without an image).

Usage: image_packages_test.py SOURCE_DIR BIN_DIR [DOCKERFILE]   (offline: dpkg, ldd)
"""
import os
import re
import subprocess
import sys

RUNTIME_ONLY = {"tini": "the image's init (PID 1), no build needs it"}


def sh(cmd):
    return subprocess.run(cmd, capture_output=True, text=True, check=False)


def runtime_packages(dockerfile):
    """The packages of the apt-get install in the Dockerfile's last stage."""
    text = open(dockerfile, encoding="utf-8").read().replace("\\\n", " ")
    stages = re.split(r"^FROM\s", text, flags=re.M)
    if len(stages) < 3:
        sys.exit("%s: want a build stage and a runtime stage" % dockerfile)
    if "deploy/install-deps.sh --build-only" not in stages[-2]:
        sys.exit("%s: the build stage does not install with deploy/install-deps.sh --build-only"
                 % dockerfile)
    m = re.search(r"apt-get install[^&]*?--no-install-recommends([^&]*)&&", stages[-1])
    if not m:
        sys.exit("%s: no 'apt-get install ... --no-install-recommends PACKAGES &&' in the runtime "
                 "stage" % dockerfile)
    return m.group(1).split()


def package_database():
    """{package: (depends, priority)} of every installed package, from one dpkg-query: depends is
    the set of package names of Depends and Pre-Depends (every alternative)."""
    fmt = "${Package}\\t${Status}\\t${Depends}, ${Pre-Depends}\\t${Priority}\\n"
    r = sh(["dpkg-query", "-W", "-f=" + fmt])
    db = {}
    for line in r.stdout.splitlines():
        name, status, deps, priority = (line.split("\t") + ["", "", ""])[:4]
        if "install ok installed" not in status:
            continue
        names = {item.strip().split(" ")[0].split(":")[0] for item in re.split(r"[,|]", deps)}
        db[name] = ({n for n in names if n}, priority)
    return db


def closure(db, roots):
    seen, todo = set(), [r for r in roots if r in db]
    while todo:
        p = todo.pop()
        if p in seen:
            continue
        seen.add(p)
        todo.extend(d for d in db[p][0] if d in db and d not in seen)
    return seen


def library_packages(binary):
    """{library path: package or None} for every shared library `binary` loads here."""
    r = sh(["ldd", binary])
    if r.returncode != 0:
        sys.exit("ldd %s failed: %s" % (binary, r.stderr))
    variants = {}
    for lib in re.findall(r"=> (/\S+) \(0x", r.stdout):
        v = {lib, os.path.realpath(lib)}
        v |= {"/usr" + c for c in v if not c.startswith("/usr/")}
        v |= {c[4:] for c in v if c.startswith("/usr/")}
        variants[lib] = v
    # One dpkg -S for all of them (merged /usr: dpkg may know a file under either path).
    q = sh(["dpkg", "-S"] + sorted(set().union(*variants.values())))
    owner_of = {}
    for line in q.stdout.splitlines():
        pkgs, _, path = line.partition(": ")
        owner_of[path.strip()] = pkgs.split(",")[0].split(":")[0].strip()
    return {lib: next((owner_of[c] for c in sorted(v) if c in owner_of), None)
            for lib, v in variants.items()}


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    source_dir, bin_dir = sys.argv[1], sys.argv[2]
    dockerfile = sys.argv[3] if len(sys.argv) == 4 else os.path.join(source_dir, "Dockerfile")
    runtime = runtime_packages(dockerfile)
    listing = sh(["bash", os.path.join(source_dir, "deploy", "install-deps.sh"), "--build-only",
                  "--list"])
    if listing.returncode != 0 or not listing.stdout.split():
        sys.exit("install-deps.sh --build-only --list failed: " + listing.stderr)
    db = package_database()
    build_closure = closure(db, listing.stdout.split())
    problems = []
    for p in runtime:
        if p in RUNTIME_ONLY:
            continue
        if p not in db:
            problems.append("Dockerfile runtime package %s is not installed here: no -dev package "
                            "of install-deps.sh brings it (stale version or misspelt?)" % p)
        elif p not in build_closure:
            problems.append("Dockerfile runtime package %s is no dependency of install-deps.sh "
                            "--build-only's packages" % p)
    required = {p for p, (_, priority) in db.items() if priority == "required"}
    image = closure(db, runtime) | required
    libraries = 0
    for program in ("lcplan-server", "lcplan"):
        binary = os.path.join(bin_dir, program)
        if not os.access(binary, os.X_OK):
            sys.exit("%s is missing: build it first" % binary)
        for lib, owner in library_packages(binary).items():
            libraries += 1
            if owner is None:
                problems.append("%s loads %s, which no Debian package owns" % (program, lib))
            elif owner not in image:
                problems.append("%s loads %s from %s, which the Dockerfile's runtime stage does "
                                "not install (nor any of its dependencies)" % (program, lib, owner))
    if problems:
        sys.exit("%d problem(s):\n  %s" % (len(problems), "\n  ".join(problems)))
    print("%d runtime packages of the Dockerfile in step with install-deps.sh's %d build "
          "packages; %d libraries of lcplan-server and lcplan covered" %
          (len(runtime), len(listing.stdout.split()), libraries))


if __name__ == "__main__":
    main()
