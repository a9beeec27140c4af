#!/usr/bin/python3
"""No test vanishes silently: every test named in tests/registered.txt must be registered with ctest.

A test registers only when its tool or target is found (compose.* needs docker-compose, the multi-process
tests their services) or when GoogleTest discovers it in its binary; a test that stops registering is not a
failure to ctest, so this one compares the registered names (ctest --show-only=json-v1) with the checked-in list.
Usage: registered_check.py BUILD_DIR LIST [--write]   (--write: rewrite LIST from what is registered now)
Exit 1 naming every missing test; tests registered but not listed are printed (add them with --write).
"""
import json
import subprocess
import sys


def registered(build_dir):
    out = subprocess.run(["ctest", "--show-only=json-v1"], cwd=build_dir, check=True, capture_output=True, text=True)
    return sorted(t["name"] for t in json.loads(out.stdout)["tests"])


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    build_dir, path = sys.argv[1], sys.argv[2]
    now = registered(build_dir)
    if "--write" in sys.argv[3:]:
        with open(path, "w") as f:
            f.write("# Every test ctest must register (tests/registered_check.py); one name per line.\n")
            f.writelines(n + "\n" for n in now)
        print(f"{path}: {len(now)} tests")
        return 0
    with open(path) as f:
        listed = [line.strip() for line in f if line.strip() and not line.startswith("#")]
    missing = sorted(set(listed) - set(now))
    new = sorted(set(now) - set(listed))
    for n in new:
        print(f"registered but not in {path}: {n}")
    for n in missing:
        print(f"MISSING (listed in {path}, not registered): {n}")
    print(f"{len(now)} tests registered, {len(listed)} listed, {len(missing)} missing, {len(new)} new")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
