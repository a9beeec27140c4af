#!/usr/bin/python3
"""Every shared library a softloop executable loads is installed in the runtime image (deploy/Dockerfile.runtime).

Usage: runtime_libraries.py BIN_DIR DOCKERFILE

For each shipped executable BIN_DIR/softloop-*, `ldd` names the libraries it loads, and `dpkg -S` the Debian package
of each. The image installs the packages its `apt-get install`
lists, what apt pulls in for them (their dependency closure, from `apt-cache depends --recurse` on this Debian 12
host, the image's release), and debian:12's own base (packages of priority required). A package outside all three
is missing from the image: the executable would not start there (deploy/compose-test.sh would find it only in its
long run). Exit 0 if none is missing, 1 naming each missing package with a library and an executable that needs it.
"""
import glob
import os
import re
import subprocess
import sys


def installed_packages(dockerfile):
    text = open(dockerfile).read().replace("\\\n", " ")
    listed = set()
    for m in re.finditer(r"apt-get install([^&]*)", text):
        listed.update(w for w in m.group(1).split() if not w.startswith("-"))
    if not listed:
        sys.exit(f"{dockerfile}: no apt-get install line")
    depends = subprocess.run(
        ["apt-cache", "depends", "--recurse", "--no-recommends", "--no-suggests", "--no-conflicts", "--no-breaks",
         "--no-replaces", "--no-enhances", *sorted(listed)],
        capture_output=True, text=True)
    if depends.returncode != 0:
        sys.exit(f"{dockerfile}: apt-cache cannot resolve the image's packages (no package lists? apt-get update): "
                 f"{depends.stderr.strip()}")
    closure = depends.stdout
    pulled = {line.strip() for line in closure.splitlines() if line and not line.startswith(" ")}
    pulled |= {line.split(":", 1)[1].strip() for line in closure.splitlines() if "Depends:" in line}
    base = subprocess.run(["dpkg-query", "-W", "-f", "${Package} ${Priority}\n"], capture_output=True, text=True,
                          check=True).stdout
    required = {p for p, prio in (line.split() for line in base.splitlines() if line.count(" ") == 1)
                if prio == "required"}
    strip_arch = lambda p: p.split(":")[0].strip("<>")
    return listed, {strip_arch(p) for p in pulled} | required


def main():
    bin_dir, dockerfile = sys.argv[1], sys.argv[2]
    listed, available = installed_packages(dockerfile)
    exes = sorted(p for p in glob.glob(os.path.join(bin_dir, "softloop-*")) if os.access(p, os.X_OK))
    if not exes:
        sys.exit(f"no softloop-* executable in {bin_dir}")
    # merged /usr: dpkg may know a library as /lib/... or /usr/lib/...
    unmerged = lambda path: path[4:] if path.startswith("/usr/") else path
    needed = {}  # each library's real path, without /usr -> (library, an executable that loads it)
    for exe in exes:
        out = subprocess.run(["ldd", exe], capture_output=True, text=True, check=True).stdout
        for lib in re.findall(r"=> (/\S+)", out):
            needed.setdefault(unmerged(os.path.realpath(lib)), (lib, exe))
    # one dpkg -S for all, by file name: "package[:arch]: /path" per file it knows of that name
    owners = subprocess.run(["dpkg", "-S", *sorted({os.path.basename(p) for p in needed})], capture_output=True,
                            text=True).stdout
    package_of = {}
    for line in owners.splitlines():
        package, _, path = line.partition(": ")
        if unmerged(path) in needed:
            package_of.setdefault(unmerged(path), package.split(":")[0].split(",")[0])
    missing = {}
    for name, (lib, exe) in needed.items():
        package = package_of.get(name)
        if package is None:
            missing.setdefault(f"(no package owns {lib})", (lib, exe))
        elif package not in available:
            missing.setdefault(package, (lib, exe))
    for package, (lib, exe) in sorted(missing.items()):
        print(f"{dockerfile}: {package} is not installed in the image ({os.path.basename(exe)} loads {lib})")
    print(f"runtime_libraries: {len(exes)} executables, {len(listed)} packages listed, "
          f"{len(missing)} missing")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
