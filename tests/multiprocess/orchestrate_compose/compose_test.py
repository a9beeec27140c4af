#!/usr/bin/python3
"""Usage: compose_test.py SOFTLOOP_RUN SOURCE_DIR DOCKER_COMPOSE

deploy/compose.yaml is deploy/compose-generate.py's output for softloop-run's default scenario, and its services
(both profiles, as docker-compose resolves them) start exactly the processes of that scenario with the same
command lines, in the image's layout (source at /softloop, binaries in /softloop/build/bin, results in /results,
domain 0). The secured file (compose-generate.py --security DIR) runs the same processes with their identities in
/security, mounted read-only from DIR, and has no bridge profile (Fast DDS 2.9's discovery server is unsecured)."""
import os
import shlex
import subprocess
import sys
import tempfile

import yaml

run, root, compose = sys.argv[1:4]
scenario = f"{root}/deploy/scenarios/default.pbtxt"


def commands(*extra, rename=()):
    """{PHASE-PROCESS: argv} as softloop-run --print-commands gives them in the image's layout."""
    printed = subprocess.run(
        [run, "--scenario", scenario, "--print-commands", "--bin-dir", "/softloop/build/bin", "--results-dir",
         "/results", "--domain", "0", *extra], check=True, capture_output=True, text=True).stdout
    out = {}
    for line in printed.splitlines():
        phase, process, command = line.split(" ", 2)
        for a, b in (*rename, (root, "/softloop")):
            command = command.replace(a, b)
        out[f"{phase}-{process}"] = shlex.split(command)
    return out


expected = commands()
if not expected:
    sys.exit("softloop-run --print-commands printed nothing")

failures = []
generated = subprocess.run(
    ["/usr/bin/python3", f"{root}/deploy/compose-generate.py", run, scenario],
    check=True, capture_output=True, text=True).stdout
with open(f"{root}/deploy/compose.yaml") as f:
    if f.read() != generated:
        failures.append("deploy/compose.yaml differs from `deploy/compose-generate.py build/bin/softloop-run "
                        "deploy/scenarios/default.pbtxt` (regenerate it)")
for profile, prefix in (("host", ""), ("bridge", "bridge-")):
    config = subprocess.run([compose, "-f", f"{root}/deploy/compose.yaml", "--profile", profile, "config"],
                            check=True, capture_output=True, text=True).stdout
    services = yaml.safe_load(config)["services"]
    ours = {name[len(prefix):]: s for name, s in services.items()
            if name.startswith(prefix) and profile in s.get("profiles", []) and name not in ("discovery", "results")}
    if set(ours) != set(expected):
        failures.append(f"{profile}: services {sorted(ours)} != processes {sorted(expected)}")
        continue
    for name, argv in expected.items():
        if ours[name]["command"] != argv:
            failures.append(f"{profile}: {prefix}{name}: compose runs\n  {ours[name]['command']}\nsoftloop-run runs\n  {argv}")
    for name, s in ours.items():
        if profile == "host" and (s.get("network_mode") != "host" or s.get("ipc") != "host"):
            failures.append(f"host: {name} lacks network_mode: host and ipc: host")
        if profile == "bridge" and "ROS_DISCOVERY_SERVER" not in s.get("environment", {}):
            failures.append(f"bridge: {prefix}{name} has no discovery server")
    if profile == "bridge" and "softloop-discovery" not in " ".join(services.get("discovery", {}).get("command", [])):
        failures.append("bridge: no softloop-discovery service")
    if "results" not in services:
        failures.append(f"{profile}: no results service (it makes the phase folders)")
with tempfile.TemporaryDirectory() as tmp:
    sec = os.path.join(tmp, "security")
    subprocess.run([f"{root}/deploy/security/make-security.sh", sec], check=True, capture_output=True)
    secured = commands("--security", sec, rename=((sec, "/security"),))
    path = os.path.join(tmp, "secured.yaml")
    subprocess.run(["/usr/bin/python3", f"{root}/deploy/compose-generate.py", run, scenario, path, "--security", sec],
                   check=True)
    config = subprocess.run([compose, "-f", path, "--profile", "host", "--profile", "bridge", "config"],
                            check=True, capture_output=True, text=True).stdout
    services = {n: s for n, s in yaml.safe_load(config)["services"].items() if n != "results"}
    if set(services) != set(secured):
        failures.append(f"secured: services {sorted(services)} != processes {sorted(secured)} (host profile only)")
    for name, argv in secured.items():
        if "--security" not in argv:
            failures.append(f"secured: softloop-run --print-commands gives {name} no --security")
        if name in services and services[name]["command"] != argv:
            failures.append(f"secured: {name}: compose runs\n  {services[name]['command']}\nsoftloop-run runs\n  {argv}")
        # docker-compose 1.29 prints SOURCE:TARGET:MODE
        mounts = [v for v in services.get(name, {}).get("volumes", []) if str(v).split(":")[1:2] == ["/security"]]
        if mounts != [f"{sec}:/security:ro"]:
            failures.append(f"secured: {name} does not mount {sec} read-only at /security: {mounts}")
# A scenario with time.real_time_priority: the services started with --rt-priority get the capability SCHED_FIFO
# needs inside a container, and only they.
fifo = f"{root}/deploy/scenarios/real-time-1khz-fifo.pbtxt"
with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "fifo.yaml")
    subprocess.run(["/usr/bin/python3", f"{root}/deploy/compose-generate.py", run, fifo, path], check=True)
    config = subprocess.run([compose, "-f", path, "--profile", "host", "config"],
                            check=True, capture_output=True, text=True).stdout
    for name, s in yaml.safe_load(config)["services"].items():
        prioritized = "--rt-priority" in s.get("command", [])
        if prioritized != ("SYS_NICE" in s.get("cap_add", [])):
            failures.append(f"real_time_priority: {name}: --rt-priority {prioritized}, cap_add {s.get('cap_add')}")
        if name.endswith(("-physics", "-sensing", "-planner", "-controller")) and not prioritized:
            failures.append(f"real_time_priority: {name} runs without --rt-priority")
if failures:
    sys.exit("\n".join(failures))
print(f"compose: {len(expected)} services per profile match softloop-run --print-commands; secured too; "
      "SYS_NICE exactly for the services with --rt-priority")
