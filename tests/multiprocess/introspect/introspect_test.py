#!/usr/bin/env python3
"""softloop-topic and softloop-record against probe_publisher (probe.idl, a type the tools are not compiled with).

usage: introspect_test.py CASE BIN_DIR PROBE_PUBLISHER
Every case runs on its own DDS domain (derived from the pid), checks exact values against the publisher's
formulas (probe.idl), and checks that no process it started is left running.
"""
import csv
import json
import os
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time

CASE, BIN, PROBE = sys.argv[1], sys.argv[2], sys.argv[3]
# a free domain, reserved for this process while it runs
DOMAIN = int(subprocess.run([os.path.join(BIN, "softloop-run"), "--reserve-domain-for", str(os.getpid())],
                            check=True, capture_output=True, text=True).stdout)
TOPIC_BIN = os.path.join(BIN, "softloop-topic")
RECORD_BIN = os.path.join(BIN, "softloop-record")
started = []
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what, flush=True)


def start(argv):
    p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    started.append(p)
    return p


def probe(*args):
    return start([PROBE, "--domain", str(DOMAIN), *args])


def run(argv, timeout=30):
    r = subprocess.run(argv, capture_output=True, text=True, timeout=timeout)
    sys.stderr.write(r.stderr)
    return r


def last_json(text):
    lines = [l for l in text.splitlines() if l.strip()]
    assert lines, "no output"
    return json.loads(lines[-1])


def expected(i):
    """probe.idl's values of sample i."""
    return {
        "sensor": "s1", "index": i, "value": i / 3.0 + 0.1, "vector": [float(i), -float(i), 1e-300 * i],
        "history": list(range(max(0, i - 7), i + 1)), "ok": i % 2 == 0,
        "label": 'reading %d, with a comma and "quotes"' % i,
    }


def check_sample(s, i, what):
    e = expected(i)
    check(s["index"] == i, "%s: index %s != %d" % (what, s["index"], i))
    for k in ("sensor", "value", "vector", "history", "ok", "label"):
        check(s[k] == e[k], "%s: %s = %r, expected %r" % (what, k, s[k], e[k]))
    # float32: the publisher's i * 0.25f + 0.1f, printed with 9 digits
    import struct
    g = struct.unpack("f", struct.pack("f", struct.unpack("f", struct.pack("f", i * 0.25))[0] + struct.unpack("f", struct.pack("f", 0.1))[0]))[0]
    check(abs(s["gain"] - g) <= abs(g) * 1e-7, "%s: gain %r != %r" % (what, s["gain"], g))


def case_list_info():
    probe("--rate", "50", "--count", "0")
    r = run([TOPIC_BIN, "list", "--domain", str(DOMAIN), "--duration", "3"])
    print(r.stdout)
    check("probe/Reading" in r.stdout and "probe::Reading" in r.stdout and "1 writers" in r.stdout, "list shows probe/Reading, its type and its writer")
    s = last_json(r.stdout)
    check(s["verb"] == "list" and int(s["topics"]) >= 1 and int(s["writers"]) >= 1, "list summary: %s" % s)
    r = run([TOPIC_BIN, "info", "probe/Reading", "--domain", str(DOMAIN), "--duration", "3"])
    print(r.stdout)
    for line in ("struct probe::Reading {", "@key string<16> sensor;", "uint64 index;", "float64 value;", "float32 gain;",
                 "float64 vector[3];", "sequence<int32, 8> history;", "boolean ok;", "string<255> label;",
                 "reader QoS: RELIABLE VOLATILE KEEP_ALL", "RELIABLE VOLATILE keyed"):
        check(line in r.stdout, "info prints %r" % line)
    check(last_json(r.stdout)["type_name"] == "probe::Reading", "info summary names the type")
    r = run([TOPIC_BIN, "info", "no/Such", "--domain", str(DOMAIN), "--duration", "1"])
    check(r.returncode == 1 and "no writer or reader of no/Such" in r.stderr, "info of an unknown topic fails clearly")


def case_echo_foreign_type():
    # transient local: the echo started after the publisher still gets every sample from the writer's history; the
    # writer stays (until terminated below) however long discovery takes each of the four echoes
    pub = probe("--rate", "200", "--count", "20", "--durability", "transient_local", "--linger", "60", "--wait", "0")
    time.sleep(1.0)
    r = run([TOPIC_BIN, "echo", "probe/Reading", "--domain", str(DOMAIN), "--count", "20", "--json"])
    lines = r.stdout.splitlines()
    check(len(lines) == 21, "20 JSON samples and the summary (got %d lines)" % len(lines))
    for i, line in enumerate(lines[:20]):
        check_sample(json.loads(line), i, "echo --json sample %d" % i)
    s = json.loads(lines[-1])
    check(s["samples"] == "20" and s["reader_qos"] == "RELIABLE TRANSIENT_LOCAL KEEP_ALL", "echo summary: %s" % s)
    r = run([TOPIC_BIN, "echo", "probe/Reading", "--domain", str(DOMAIN), "--count", "3", "--csv"])
    rows = list(csv.reader(r.stdout.splitlines()[:4]))
    check(rows[0] == ["sensor", "index", "stamp_ns", "value", "gain", "vector[0]", "vector[1]", "vector[2]", "history", "ok", "label"],
          "CSV header: %s" % rows[0])
    check(rows[3][1] == "2" and float(rows[3][3]) == 2 / 3.0 + 0.1 and rows[3][8] == "0 1 2" and rows[3][10] == expected(2)["label"],
          "CSV row 2: %s" % rows[3])
    r = run([TOPIC_BIN, "echo", "probe/Reading", "--domain", str(DOMAIN), "--count", "1"])
    check("value: 0.10000000000000001" in r.stdout and "vector[2]: 0" in r.stdout, "text echo names fields: %s" % r.stdout[:300])
    r = run([TOPIC_BIN, "echo", "probe/Reading", "--domain", str(DOMAIN), "--count", "2", "--robot-id", "nobody", "--duration", "1"])
    check(last_json(r.stdout)["samples"] == "0", "--robot-id filters on robot_id (none here)")
    pub.terminate()


def case_echo_best_effort():
    probe("--rate", "100", "--count", "0", "--reliability", "best_effort")
    r = run([TOPIC_BIN, "echo", "probe/Reading", "--domain", str(DOMAIN), "--count", "10", "--json"])
    s = last_json(r.stdout)
    check(s["samples"] == "10" and s["reader_qos"].startswith("BEST_EFFORT VOLATILE"), "best-effort writer matched: %s" % s)
    check("is BEST_EFFORT: reading best effort" in r.stderr, "the downgrade is explained")


def case_hz_1khz():
    probe("--rate", "1000", "--count", "0")
    r = run([TOPIC_BIN, "hz", "probe/Reading", "--domain", str(DOMAIN), "--duration", "5"])
    s = last_json(r.stdout)
    print(json.dumps(s))
    check(abs(s["rate_hz"] - 1000) <= 5, "hz within 0.5 %% of 1 kHz from source timestamps: %s" % s["rate_hz"])
    # reception times carry the host's scheduling: 1000.03-1000.11 Hz idle, 1010 Hz once beside a 2-job build
    check(abs(s["reception_rate_hz"] - 1000) <= 20, "hz within 2 %% of 1 kHz from reception: %s" % s["reception_rate_hz"])
    check(int(s["samples"]) >= 4500, "about 5000 samples in 5 s: %s" % s["samples"])
    # what it costs is a benchmark's (tests/bench/introspect/hz_cpu.sh), not a timed test's; here only that it is told
    check(0 < s["cpu_fraction"] < 1, "its CPU fraction is reported: %s" % s["cpu_fraction"])
    check(s["reader_qos"] == "BEST_EFFORT VOLATILE KEEP_ALL", "hz reads the live stream: %s" % s["reader_qos"])
    check(int(s["lost_samples"]) >= 0, "its lost samples are counted: %s" % s["lost_samples"])
    r = run([TOPIC_BIN, "hz", "probe/Reading", "--domain", str(DOMAIN), "--duration", "1", "--reliable"])
    s = last_json(r.stdout)
    check(s["reader_qos"] == "RELIABLE VOLATILE KEEP_ALL" and s["lost_samples"] == "0" and abs(s["rate_hz"] - 1000) <= 5,
          "hz --reliable reads with the writer's QoS and loses nothing: %s" % s)
    r = run([TOPIC_BIN, "bw", "probe/Reading", "--domain", str(DOMAIN), "--duration", "2"])
    s = last_json(r.stdout)
    check(s["bytes_per_message"] > 100 and abs(s["bytes_per_second"] / s["bytes_per_message"] - 1000) < 50, "bw: %s" % s)
    r = run([TOPIC_BIN, "delay", "probe/Reading", "--domain", str(DOMAIN), "--duration", "2"])
    s = last_json(r.stdout)
    check(0 < s["delay_p50_us"] <= s["delay_p90_us"] <= s["delay_p99_us"] <= s["delay_max_us"] < 1e6, "delay percentiles: %s" % s)


def record(db, *extra):
    return start([RECORD_BIN, "--domain", str(DOMAIN), "--out", db, *extra])


def stop(p, sig=signal.SIGINT, timeout=15):
    p.send_signal(sig)
    out, err = p.communicate(timeout=timeout)
    sys.stderr.write(err)
    return p.returncode, out, err


def wait_recording(p, topic="probe/Reading", timeout=10):
    """Waits until the recorder says it records the topic (stderr line)."""
    import selectors
    sel = selectors.DefaultSelector()
    sel.register(p.stderr, selectors.EVENT_READ)
    end = time.time() + timeout
    seen = ""
    while time.time() < end:
        if sel.select(timeout=0.2):
            line = p.stderr.readline()
            seen += line
            if line.startswith("recording " + topic):
                return seen
    raise AssertionError("the recorder never subscribed to %s: %s" % (topic, seen))


def case_record_export_roundtrip():
    with tempfile.TemporaryDirectory() as d:
        db = os.path.join(d, "r.db")
        pub = probe("--rate", "500", "--count", "0", "--wait", "0")  # the recorder subscribes once it sees the writer
        rec = record(db)
        wait_recording(rec)
        pub.send_signal(signal.SIGINT)
        pub.wait(timeout=15)
        pub2 = probe("--rate", "500", "--count", "300", "--sensor", "s2", "--wait", "5")
        out2, _ = pub2.communicate(timeout=30)
        check(out2.strip() == "published 300", "second publisher published 300")
        rc, out, err = stop(rec)
        check(rc == 0, "recorder exits 0 on SIGINT (rc %s)" % rc)
        s = json.loads(out.splitlines()[-1])
        print(json.dumps(s))
        check(s["gaps"] == "0", "no gaps: %s" % s)
        n = int(s["messages"]["probe/Reading"])
        check(n >= 300, "at least the 300 samples of s2: %d" % n)
        r = run([RECORD_BIN, "info", db])
        print(r.stdout)
        check("struct probe::Reading {" in r.stdout and last_json(r.stdout)["total_messages"] == str(n), "info lists the type and the count")
        r = run([RECORD_BIN, "export", db, "--csv", os.path.join(d, "csv")])
        rows = list(csv.DictReader(open(os.path.join(d, "csv", "probe_Reading.csv"))))
        check(len(rows) == n, "export has every message: %d of %d" % (len(rows), n))
        s2 = [r for r in rows if r["sensor"] == "s2"]
        check(len(s2) == 300, "300 rows of s2: %d" % len(s2))
        for i, row in enumerate(s2):
            e = expected(i)
            ok = (int(row["index"]) == i and float(row["value"]) == e["value"] and
                  [float(row["vector[%d]" % k]) for k in range(3)] == e["vector"] and
                  [int(x) for x in row["history"].split()] == e["history"] and row["ok"] == ("true" if e["ok"] else "false") and
                  row["label"] == e["label"] and int(row["sequence_number"]) == i + 1)
            check(ok, "exported row %d of s2 is exact: %s" % (i, row))
            if not ok:
                break
        con = sqlite3.connect(db)
        check(con.execute("PRAGMA journal_mode").fetchone()[0] == "wal", "the file is in WAL mode")
        cols = [c[1] for c in con.execute("PRAGMA table_info(messages)")]
        check(cols == ["id", "topic_id", "robot_id", "writer_guid", "sequence_number", "source_timestamp",
                       "reception_timestamp", "sim_time", "data"], "messages schema: %s" % cols)


def case_gap_detection():
    with tempfile.TemporaryDirectory() as d:
        db = os.path.join(d, "g.db")
        rec = record(db)
        # bursts of 5 writes every 200 ms, one sample per 50 ms let through: each burst keeps only its last
        pub = probe("--lossy", "--rate", "5", "--count", "50", "--wait", "10")
        out, _ = pub.communicate(timeout=30)
        time.sleep(0.5)
        rc, out, err = stop(rec)
        s = json.loads(out.splitlines()[-1])
        print(json.dumps(s))
        con = sqlite3.connect(db)
        seqs = [r[0] for r in con.execute("SELECT sequence_number FROM messages ORDER BY id")]
        gaps = con.execute("SELECT first_missing, last_missing FROM gaps ORDER BY id").fetchall()
        check(int(s["gaps"]) > 0 and int(s["lost"]) > 0, "the lossy writer's losses are detected: %s" % s)
        # The last sample of each burst arrives; a burst's first one can too, when the asynchronous sender takes it
        # before the second write replaces it (2 runs of 9 here); no other sample can.
        check(set(range(5, 51, 5)) <= set(seqs) and all(q % 5 in (0, 1) for q in seqs) and int(s["gaps"]) >= 9,
              "the last sample of each burst arrives (5, 10, ... 50), otherwise at most its first: %s" % seqs)
        check(len(gaps) == int(s["gaps"]), "every gap is stored")
        # the stored gaps are exactly the holes in the received sequence numbers
        holes = [(a + 1, b - 1) for a, b in zip(seqs, seqs[1:]) if b > a + 1]
        check(holes == [tuple(g) for g in gaps], "gaps table = holes in the sequence numbers: %s vs %s" % (holes, gaps))
        check(len(seqs) + int(s["lost"]) == seqs[-1] - seqs[0] + 1, "received + lost = the writer's span")
        check("gap: probe/Reading" in err, "the recorder reports gaps as they happen")
        r = run([RECORD_BIN, "info", db])
        check(r.stdout.count("gap: topic") == len(gaps), "info lists the gaps")


def case_sigint_during_recording():
    with tempfile.TemporaryDirectory() as d:
        db, ready = os.path.join(d, "s.db"), os.path.join(d, "recorder.ready")
        pub = probe("--rate", "1000", "--count", "0", "--wait", "0")
        rec = record(db, "--ready-file", ready)
        wait_recording(rec)
        check(os.path.exists(ready), "the ready file exists while it records")
        time.sleep(2.0)
        rc, out, err = stop(rec)  # SIGINT while samples keep arriving
        check(rc == 0, "recorder exits 0 (rc %s)" % rc)
        check(not os.path.exists(ready), "the ready file is removed when recording ends")
        s = json.loads(out.splitlines()[-1])
        n = int(s["messages"]["probe/Reading"])
        check(n >= 1500 and s["gaps"] == "0", "about 2 s at 1 kHz, no gaps: %s" % s)
        check(not os.path.exists(db + "-wal") or os.path.getsize(db + "-wal") == 0, "WAL checkpointed on a clean stop")
        con = sqlite3.connect(db)
        check(con.execute("PRAGMA integrity_check").fetchone()[0] == "ok", "integrity ok")
        seqs = [r[0] for r in con.execute("SELECT sequence_number FROM messages ORDER BY id")]
        check(len(seqs) == n and seqs == list(range(seqs[0], seqs[0] + n)), "every sample between the first and the last")
        check(con.execute("SELECT value FROM metadata WHERE key='end_ns'").fetchone() is not None, "end time stored")
        pub.terminate()


def case_sigkill_loses_at_most_a_transaction():
    with tempfile.TemporaryDirectory() as d:
        db = os.path.join(d, "k.db")
        pub = probe("--rate", "1000", "--count", "0", "--wait", "0")
        rec = record(db)
        wait_recording(rec)
        time.sleep(2.0)
        rec.kill()
        rec.wait()
        con = sqlite3.connect(db)
        check(con.execute("PRAGMA integrity_check").fetchone()[0] == "ok", "integrity ok after SIGKILL")
        seqs = [r[0] for r in con.execute("SELECT sequence_number FROM messages ORDER BY id")]
        # a transaction holds at most 100 ms of samples; 2 s at 1 kHz were offered (under load fewer arrive:
        # 1344 were kept in one run at load average 13), so at least half of them must have been committed
        check(len(seqs) >= 1000, "committed transactions survive: %d samples" % len(seqs))
        check(seqs == list(range(seqs[0], seqs[0] + len(seqs))), "what survives has no holes")
        r = run([RECORD_BIN, "info", db])
        check(r.returncode == 0 and last_json(r.stdout)["total_messages"] == str(len(seqs)), "info reads it")
        pub.terminate()


def case_replay_real_time():
    with tempfile.TemporaryDirectory() as d:
        db = os.path.join(d, "rt.db")
        rec = record(db)
        pub = probe("--rate", "100", "--count", "200", "--wait", "10")
        pub.communicate(timeout=30)
        time.sleep(0.5)
        stop(rec)
        # every sample: the reliable reader (hz's default, best effort, may miss the first ones while it matches)
        hz = start([TOPIC_BIN, "hz", "probe/Reading", "--domain", str(DOMAIN), "--duration", "2.5", "--reliable"])
        r = run([os.path.join(BIN, "softloop-replay"), db, "--domain", str(DOMAIN), "--topics", "probe/Reading",
                 "--rate", "2", "--wait", "10"])
        s = last_json(r.stdout)
        check(s["messages_sent"] == 200 and 0.9 < s["seconds"] < 1.2, "200 samples sent in ~1 s at x2: %s" % s)
        out, err = hz.communicate(timeout=30)
        sys.stderr.write(err)
        h = last_json(out)
        print(json.dumps(h))
        check(h["samples"] == "200", "the live consumer got every replayed sample: %s" % h["samples"])
        check(abs(h["rate_hz"] - 200) < 4, "replayed at 2 x 100 Hz: %s Hz" % h["rate_hz"])


try:
    globals()["case_" + CASE]()
finally:
    for p in started:
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                failures.append("process %s ignored SIGINT" % p.args[0])
    for p in started:
        check(p.poll() is not None, "process %s stopped" % p.args)
if failures:
    print("%d failures" % len(failures))
    sys.exit(1)
print("ok")
