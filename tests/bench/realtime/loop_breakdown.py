#!/usr/bin/env python3
"""Where the real-time loop's time goes, from a phase's recording (softloop-record's recording.db).

Usage: tests/bench/realtime/loop_breakdown.py RUN/PHASE [--robot ID]

Every sample in a recording carries its DDS source timestamp (the wall time its writer wrote it, on the writer's
host) and its simulation time (RobotState and Clock: t_k; PoseMeasurement: the sample time; Setpoint and
TendonCommand: the time issued). Samples of one instant t_k are paired by that simulation time, so each stage's
time is the wall time between the writes it reacts to and the write it makes:

  physics     RobotState(t_k) -> Clock(k)             the second write of the physics after the first
  sensing     RobotState(t_k) -> PoseMeasurement(t_k) the state's delivery, sensing's wake-up and work
  planner     Clock(k)        -> Setpoint(t_k)
  controller  PoseMeasurement(t_k) -> TendonCommand(t_k)
  loop        RobotState(t_k) -> TendonCommand(t_k)   add the command's delivery for the physics' loop latency
  delivery    each topic: its write -> the recorder's reception (one more reader, on the same host)

The pairing assumes the controller acts on the pose of its own instant (no sensing latency, the real-time upstream
wait met); a step whose pose came late pairs a command with a pose it did not use, which shows in the tail.
Timestamps of different hosts differ by their clocks' offset: run it on single-host recordings.
Prints a table in microseconds (p10, p50, p90, p99 over the instants found) and, as its last line, JSON.
"""
import argparse
import json
import os
import sqlite3
import sys

STAGES = [
    ("physics", "RobotState", "Clock"),
    ("sensing", "RobotState", "PoseMeasurement"),
    ("planner", "Clock", "Setpoint"),
    ("controller", "PoseMeasurement", "TendonCommand"),
    ("loop", "RobotState", "TendonCommand"),
]


def quantiles(values):
    v = sorted(values)
    n = len(v)
    if n == 0:
        return None
    pick = lambda p: v[min(n - 1, int(p * n))]
    return {"n": n, "p10": pick(0.1), "p50": pick(0.5), "p90": pick(0.9), "p99": pick(0.99)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("phase", help="a phase folder holding recording.db (RUN/PHASE)")
    ap.add_argument("--robot", default=None, help="robot id (default: the only one recorded)")
    a = ap.parse_args()
    db = os.path.join(a.phase, "recording.db")
    if not os.path.isfile(db):
        sys.exit(f"loop_breakdown: {db}: no such recording (run the phase with record: true)")
    c = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    topics = {i: n.split("/")[-1] for i, n in c.execute("SELECT id, name FROM topics")}
    robots = [r for (r,) in c.execute("SELECT DISTINCT robot_id FROM messages WHERE robot_id IS NOT NULL")]
    robot = a.robot
    if robot is None:
        if len(robots) != 1:
            sys.exit(f"loop_breakdown: {db}: robots {robots}: name one with --robot")
        robot = robots[0]
    elif robot not in robots:
        sys.exit(f"loop_breakdown: {db}: --robot {robot}: not recorded (robots: {robots})")
    written = {}   # topic -> {sim_time: source timestamp [ns]}, the first sample of each instant
    delivery = {}  # topic -> [reception - source [us]]
    for tid, sim, src, rec in c.execute(
            "SELECT topic_id, sim_time, source_timestamp, reception_timestamp FROM messages "
            "WHERE robot_id = ? AND sim_time IS NOT NULL ORDER BY id", (robot,)):
        t = topics[tid]
        written.setdefault(t, {}).setdefault(sim, src)
        delivery.setdefault(t, []).append((rec - src) / 1e3)
    out = {"phase": a.phase, "robot": robot, "stages_us": {}, "delivery_us": {}}
    print(f"{'stage':<12}{'from':<17}{'to':<17}{'n':>7}{'p10':>8}{'p50':>8}{'p90':>8}{'p99':>8}   [us]")
    for name, a_topic, b_topic in STAGES:
        A, B = written.get(a_topic, {}), written.get(b_topic, {})
        q = quantiles([(B[t] - A[t]) / 1e3 for t in A if t in B])
        if q is None:
            continue
        out["stages_us"][name] = q
        print(f"{name:<12}{a_topic:<17}{b_topic:<17}{q['n']:>7}{q['p10']:>8.0f}{q['p50']:>8.0f}{q['p90']:>8.0f}"
              f"{q['p99']:>8.0f}")
    for t in ("RobotState", "Clock", "PoseMeasurement", "Setpoint", "TendonCommand"):
        q = quantiles(delivery.get(t, []))
        if q is None:
            continue
        out["delivery_us"][t] = q
        print(f"{'delivery':<12}{t:<17}{'recorder':<17}{q['n']:>7}{q['p10']:>8.0f}{q['p50']:>8.0f}{q['p90']:>8.0f}"
              f"{q['p99']:>8.0f}")
    print(json.dumps(out))


if __name__ == "__main__":
    main()
