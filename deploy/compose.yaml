# softloop on docker-compose: one service per process of softloop-run's default scenario
# (deploy/scenarios/default.pbtxt: babble 70 s and train, then track three paths closed loop), with the same
# command lines softloop-run starts (checked by tests/multiprocess/orchestrate_compose: `softloop-run --print-commands`),
# in one image built by deploy/Dockerfile. Results land in ../runs (mounted at /results).
#
#   docker-compose -f deploy/compose.yaml --profile host up     # host network + host IPC
#   docker-compose -f deploy/compose.yaml --profile bridge up   # bridge network, discovery server, UDP only
#
# host:   network_mode: host and ipc: host, so the containers share the host's loopback and /dev/shm and Fast DDS
#         can use shared memory between them (both are needed: host network alone makes the participants believe
#         they share a host while their /dev/shm differ).
# bridge: a private bridge network; multicast discovery is replaced by a Fast DDS discovery server (service
#         `discovery`, found by its DNS name) and the participants use the UDP-only profile of
#         deploy/dds/softloop-profiles.xml.
# The tracking services start once the trainer has written the models (service_completed_successfully).
# Each phase's recorder (softloop-record) keeps every sample in /results/PHASE/recording.db; stop it with SIGTERM
# when the phase is over (softloop-run does so itself).
version: "3.9"

x-softloop: &softloop
  image: softloop:latest
  build:
    context: ..
    dockerfile: deploy/Dockerfile
  volumes:
    - ../results:/results
  stop_signal: SIGTERM
  stop_grace_period: 10s

x-host: &host
  <<: *softloop
  profiles: [host]
  network_mode: host
  ipc: host

x-bridge: &bridge
  <<: *softloop
  profiles: [bridge]
  networks: [softloop]
  environment:
    FASTRTPS_DEFAULT_PROFILES_FILE: /softloop/deploy/dds/softloop-profiles.xml
    ROS_DISCOVERY_SERVER: discovery:11811

# The command lines, once for both profiles.
x-commands:
  training-physics: &training-physics
    ["/softloop/build/bin/softloop-physics", "--domain", "0", "--log-level", "info", "--timeout", "30", "--model", "/softloop/deploy/configs/octopus-1section.pbtxt", "--dynamics", "second", "--state-rate", "100", "--step", "0.01", "--duration", "70", "--participants", "sensing,trainer", "--out", "/results/training/robot_state.csv", "--report", "/results/training/physics.report.json"]
  training-sensing: &training-sensing
    ["/softloop/build/bin/softloop-sensing", "--domain", "0", "--log-level", "info", "--timeout", "30", "--rate", "100", "--latency", "0", "--jitter", "0", "--noise-sigma", "0", "--drop", "0", "--seed", "6046679381703208637", "--report", "/results/training/sensing.report.json"]
  training-trainer: &training-trainer
    ["/softloop/build/bin/softloop-trainer", "--domain", "0", "--log-level", "info", "--timeout", "30", "--robot-model", "/softloop/deploy/configs/octopus-1section.pbtxt", "--rate", "100", "--latency", "0", "--duration", "70", "--epochs", "100", "--hidden-forward", "40", "--hidden-inverse", "30", "--divide", "random", "--seed", "4014835398188139893", "--out", "/results/training/models", "--report", "/results/training/trainer.report.json", "--progress", "/results/training/progress"]
  closed_loop-physics: &closed_loop-physics
    ["/softloop/build/bin/softloop-physics", "--domain", "0", "--log-level", "info", "--timeout", "30", "--model", "/softloop/deploy/configs/octopus-1section.pbtxt", "--dynamics", "second", "--state-rate", "100", "--step", "0.01", "--duration", "20.01", "--participants", "sensing,planner,controller", "--out", "/results/closed_loop/robot_state.csv", "--report", "/results/closed_loop/physics.report.json"]
  closed_loop-sensing: &closed_loop-sensing
    ["/softloop/build/bin/softloop-sensing", "--domain", "0", "--log-level", "info", "--timeout", "30", "--rate", "100", "--latency", "0", "--jitter", "0", "--noise-sigma", "0", "--drop", "0", "--seed", "6046679381703208637", "--report", "/results/closed_loop/sensing.report.json"]
  closed_loop-planner: &closed_loop-planner
    ["/softloop/build/bin/softloop-planner", "--domain", "0", "--log-level", "info", "--timeout", "30", "--workspace", "/results/training/models/dataset.pb", "--rate", "100", "--latency", "0", "--paths", "3", "--segment", "1.5", "--dwell", "0.5", "--max-step", "5e-04", "--min-segment", "0.01", "--snap", "true", "--seed", "5248220402964568564", "--tracking-csv", "/results/closed_loop/tracking.csv", "--report", "/results/closed_loop/planner.report.json", "--progress", "/results/closed_loop/progress"]
  closed_loop-controller: &closed_loop-controller
    ["/softloop/build/bin/softloop-controller", "--domain", "0", "--log-level", "info", "--timeout", "30", "--robot-model", "/softloop/deploy/configs/octopus-1section.pbtxt", "--law", "mpc", "--model", "/results/training/models/forward2.pb", "--rate", "100", "--latency", "0", "--mode", "closed", "--start-delay", "0", "--measurement-timeout", "0.05", "--on-loss", "hold", "--mpc-horizon", "10", "--mpc-moves", "3", "--mpc-rate-weight", "1", "--mpc-disturbance-gain", "0.1", "--mpc-iterations", "4", "--mpc-extrapolate", "true", "--commands-csv", "/results/closed_loop/commands.csv", "--report", "/results/closed_loop/controller.report.json"]
  training-recorder: &training-recorder
    ["/softloop/build/bin/softloop-record", "--domain", "0", "--log-level", "warn", "--out", "/results/training/recording.db"]
  closed_loop-recorder: &closed_loop-recorder
    ["/softloop/build/bin/softloop-record", "--domain", "0", "--log-level", "warn", "--out", "/results/closed_loop/recording.db"]

services:
  training-recorder:
    <<: *host
    command: *training-recorder
  training-physics:
    <<: *host
    command: *training-physics
  training-sensing:
    <<: *host
    command: *training-sensing
  training-trainer:
    <<: *host
    command: *training-trainer
  closed_loop-recorder:
    <<: *host
    command: *closed_loop-recorder
    depends_on:
      training-trainer:
        condition: service_completed_successfully
  closed_loop-physics:
    <<: *host
    command: *closed_loop-physics
    depends_on:
      training-trainer:
        condition: service_completed_successfully
  closed_loop-sensing:
    <<: *host
    command: *closed_loop-sensing
    depends_on:
      training-trainer:
        condition: service_completed_successfully
  closed_loop-planner:
    <<: *host
    command: *closed_loop-planner
    depends_on:
      training-trainer:
        condition: service_completed_successfully
  closed_loop-controller:
    <<: *host
    command: *closed_loop-controller
    depends_on:
      training-trainer:
        condition: service_completed_successfully

  discovery:
    <<: *softloop
    profiles: [bridge]
    networks: [softloop]
    command: ["fast-discovery-server", "-i", "0", "-l", "0.0.0.0", "-p", "11811"]
  bridge-training-recorder:
    <<: *bridge
    command: *training-recorder
    depends_on: [discovery]
  bridge-training-physics:
    <<: *bridge
    command: *training-physics
    depends_on: [discovery]
  bridge-training-sensing:
    <<: *bridge
    command: *training-sensing
    depends_on: [discovery]
  bridge-training-trainer:
    <<: *bridge
    command: *training-trainer
    depends_on: [discovery]
  bridge-closed_loop-recorder:
    <<: *bridge
    command: *closed_loop-recorder
    depends_on:
      bridge-training-trainer:
        condition: service_completed_successfully
  bridge-closed_loop-physics:
    <<: *bridge
    command: *closed_loop-physics
    depends_on:
      bridge-training-trainer:
        condition: service_completed_successfully
  bridge-closed_loop-sensing:
    <<: *bridge
    command: *closed_loop-sensing
    depends_on:
      bridge-training-trainer:
        condition: service_completed_successfully
  bridge-closed_loop-planner:
    <<: *bridge
    command: *closed_loop-planner
    depends_on:
      bridge-training-trainer:
        condition: service_completed_successfully
  bridge-closed_loop-controller:
    <<: *bridge
    command: *closed_loop-controller
    depends_on:
      bridge-training-trainer:
        condition: service_completed_successfully

networks:
  softloop:
    driver: bridge
