# The reproducible softloop image (deploy/compose.yaml's default, softloop:latest): Debian 12, the dependencies from
# the same deploy/install-deps.sh as a bare machine, and a Release build of the executables (no tests, no
# benchmarks); about 11 min here. deploy/Dockerfile.runtime is the quick one, over a host build.
#   docker build -f deploy/Dockerfile -t softloop:latest .
FROM debian:12

ENV DEBIAN_FRONTEND=noninteractive
COPY deploy/install-deps.sh /softloop/deploy/install-deps.sh
RUN /softloop/deploy/install-deps.sh && rm -rf /var/lib/apt/lists/*

COPY . /softloop
WORKDIR /softloop
RUN rm -rf build \
 && cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSOFTLOOP_BUILD_TESTS=OFF -DSOFTLOOP_BUILD_BENCH=OFF \
 && cmake --build build -j "$(nproc)"

ENV PATH=/softloop/build/bin:$PATH
# softloop-run works inside the image too: docker run --rm -v $PWD/runs:/results softloop:latest \
#   softloop-run --scenario deploy/scenarios/default.pbtxt --results-dir /results/default
CMD ["softloop-run", "--help"]
