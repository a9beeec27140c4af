#!/usr/bin/env bash
# Installs every build and run dependency of softloop from Debian 12 packages.
# Idempotent and non-interactive: packages already present are skipped; run as root or with sudo.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools   # Fast DDS 2.9, Fast CDR 1.0, fastddsgen 2.3
  libeigen3-dev                                             # Eigen 3.4
  libsundials-dev                                           # SUNDIALS 6.4 (ARKODE, CVODE, KINSOL)
  libprotobuf-dev protobuf-compiler                         # Protobuf 3.21
  libspdlog-dev libcli11-dev                                # logging, command lines
  libssl-dev openssl                                        # OpenSSL 3.0: SHA-256 of datasets; DDS Security files
  libsqlite3-dev                                            # SQLite 3.40: softloop-record's files
  cyclonedds-dev cyclonedds-tools                           # Cyclone DDS 0.10 + idlc: the interoperability test
  libgtest-dev libgmock-dev libbenchmark-dev                # tests and benchmarks
  clang libclang-rt-14-dev                                  # deploy/fuzz.sh: libFuzzer, ASan, UBSan (clang 14)
  python3 python3-matplotlib                                # run plots
  docker-compose                                            # validates deploy/compose.yaml (no engine needed)
  docker.io debootstrap                                     # deploy/compose-test.sh: the engine; the base image debian:12
  procps                                                    # pgrep/pkill used by tests
  iproute2                                                  # ip netns: the two-host test
  parallel                                                  # GNU parallel: runs softloop-experiment plan job lists
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

sudo=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: not root and no sudo; cannot install: ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
