#!/usr/bin/env python3
"""Crash stress test of the experience store: kills writers with SIGKILL at random moments.

Each trial starts one to three writing commands of the built `selfassess` program at once
against one database (`record` of one execution, `simulate` of one to three missions),
kills each with SIGKILL at a random moment of its usual run time (some finish first), then
makes one more write (a `record`, which must succeed) and checks:

  1. PRAGMA integrity_check is "ok" and PRAGMA foreign_key_check finds nothing;
  2. every acknowledged record is present: a `record` that printed "recorded execution N:
     SIGNATURE OUTCOME ..." and exited 0 left execution N with that signature and outcome
     (and one killed after printing the line too: the line follows the commit);
  3. no mission is left open after that write: the missions of a `simulate` that exited 0
     are completed; those of a killed one are completed or interrupted, and those begun
     but not finished are interrupted (the store's mission locks, data/mission_owner_locks.h).

Commands still to be added: `import` does not exist yet; when it does, add it to
make_command() (an import of a small JSONL file, acknowledged by its output line) so that
it is killed like the others.

Usage: crash_stress.py --binary build/cli/selfassess [--trials 1000] [--seed 1]
                       [--workdir DIR] [--quiet]
Exit status 0 when every check held, 1 when one failed (each failure is printed), 2 on
bad usage. The last line gives the figures: trials, processes, kills, time.
Needs python3 only (its sqlite3 module reads the database).
"""

import argparse
import os
import random
import re
import shutil
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time

RECORD_LINE = re.compile(r"^recorded execution (\d+): (\S+) (success|failure|timeout|canceled)")
SIGNATURES = ["raise(arms)", "lower(arms)", "look(left)", "look(right)", "dance", "wave(rightarm)"]
OUTCOMES = ["success", "failure", "timeout", "canceled"]
OUTCOME_CODES = {"success": 0, "failure": 1, "timeout": 2, "canceled": 3}


class Process:
    """One started command: what it is, and what became of it."""

    def __init__(self, kind, args, seeds):
        self.kind = kind        # "record" | "simulate"
        self.args = args
        self.seeds = seeds      # simulate: the seeds of its missions
        self.popen = None
        self.started = 0.0
        self.killed = False     # SIGKILLed while still running
        self.code = None
        self.out = ""
        self.err = ""


def run(binary, db, args):
    return subprocess.run([binary, "--db", db] + args, capture_output=True, text=True,
                          stdin=subprocess.DEVNULL)


def make_command(rng, trial, index):
    """A random writing command; simulate seeds unique over the whole run."""
    if rng.random() < 0.6:
        args = ["record", rng.choice(SIGNATURES), "--outcome", rng.choice(OUTCOMES)]
        if rng.random() < 0.7:
            args += ["--duration", "%.3f" % rng.uniform(0.1, 9.0)]
        if rng.random() < 0.3:
            args += ["--context", rng.choice(["clutter=low", "clutter=high", "light=dim"])]
        return Process("record", args, [])
    missions = rng.randint(1, 3)
    seed = 1000 * (trial + 1) + 10 * index
    args = ["simulate", "--missions", str(missions), "--seed", str(seed)]
    return Process("simulate", args, list(range(seed, seed + missions)))


def typical_runtime(binary, db, args, repeats=3):
    times = []
    for _ in range(repeats):
        start = time.monotonic()
        result = run(binary, db, args)
        times.append(time.monotonic() - start)
        if result.returncode != 0:
            sys.exit("warm-up command %s failed: %s" % (args, result.stderr.strip()))
    return sorted(times)[len(times) // 2]


def check(db, processes, acknowledged, failures, trial, full):
    conn = sqlite3.connect("file:%s?mode=ro" % db, uri=True, timeout=30)
    try:
        if full:
            integrity = [row[0] for row in conn.execute("PRAGMA integrity_check")]
            if integrity != ["ok"]:
                failures.append("trial %d: integrity_check: %s" % (trial, integrity[:5]))
            bad_keys = conn.execute("PRAGMA foreign_key_check").fetchall()
            if bad_keys:
                failures.append("trial %d: foreign_key_check: %s" % (trial, bad_keys[:5]))
        for execution_id, signature, outcome in acknowledged:
            row = conn.execute(
                "SELECT s.key, e.outcome FROM executions e JOIN signatures s "
                "ON s.id = e.signature_id WHERE e.id = ?", (execution_id,)).fetchone()
            if row != (signature, OUTCOME_CODES[outcome]):
                failures.append("trial %d: acknowledged execution %d (%s %s) is %s" %
                                (trial, execution_id, signature, outcome, row))
        still_open = conn.execute(
            "SELECT id, seed FROM missions WHERE ended_at IS NULL OR end_status IS NULL"
        ).fetchall()
        if still_open:
            failures.append("trial %d: missions left open after the next write: %s" %
                            (trial, still_open))
        interrupted = 0
        for process in processes:
            for seed in process.seeds:
                row = conn.execute("SELECT id, end_status FROM missions WHERE seed = ?",
                                   (seed,)).fetchone()
                if row is None:
                    if not process.killed:
                        failures.append("trial %d: %s exited %s but its mission of seed %d "
                                        "is missing" % (trial, process.args, process.code, seed))
                    continue
                if row[1] == "interrupted":
                    interrupted += 1
                    if not process.killed:
                        failures.append("trial %d: mission %d of %s, which exited %s, is "
                                        "interrupted" % (trial, row[0], process.args,
                                                         process.code))
                elif row[1] != "completed":
                    failures.append("trial %d: mission %d ended as %s" % (trial, row[0], row[1]))
        return interrupted
    finally:
        conn.close()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--binary", required=True, help="the selfassess program")
    parser.add_argument("--trials", type=int, default=int(os.environ.get("STRESS_TRIALS", 1000)))
    parser.add_argument("--seed", type=int, default=1, help="seed of the random schedule")
    parser.add_argument("--workdir", help="directory for the database (default: a temporary "
                        "one, removed unless a check failed)")
    parser.add_argument("--quiet", action="store_true", help="print the figures only")
    options = parser.parse_args()
    if options.trials < 1:
        parser.error("--trials must be at least 1")
    binary = os.path.abspath(options.binary)
    if not os.access(binary, os.X_OK):
        parser.error("%s is not an executable program" % binary)

    workdir = options.workdir or tempfile.mkdtemp(prefix="selfassess-stress-")
    os.makedirs(workdir, exist_ok=True)
    db = os.path.join(workdir, "stress.db")
    for suffix in ("", "-wal", "-shm", "-lock"):
        if os.path.exists(db + suffix):
            os.remove(db + suffix)
    rng = random.Random(options.seed)
    begin = time.monotonic()

    # How long each command usually runs, so that kills land anywhere in it.
    record_s = typical_runtime(binary, db, ["record", "dance", "--outcome", "success"])
    simulate_s = typical_runtime(binary, db, ["simulate", "--missions", "2", "--seed", "1"])
    if not options.quiet:
        print("typical run: record %.0f ms, simulate of 2 missions %.0f ms" %
              (1000 * record_s, 1000 * simulate_s))

    failures = []
    figures = {"processes": 0, "kills": 0, "killed_record": 0, "killed_simulate": 0,
               "acknowledged": 0, "interrupted": 0, "missions": 0}
    for trial in range(options.trials):
        processes = [make_command(rng, trial, i) for i in range(rng.randint(1, 3))]
        for process in processes:
            span = record_s if process.kind == "record" else simulate_s
            process.kill_after = rng.uniform(0.0, 1.3 * span)
            process.popen = subprocess.Popen([binary, "--db", db] + process.args,
                                             stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                             stdin=subprocess.DEVNULL, text=True)
            process.started = time.monotonic()
        figures["processes"] += len(processes)
        for process in sorted(processes, key=lambda p: p.started + p.kill_after):
            delay = process.started + process.kill_after - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            if process.popen.poll() is None:
                process.popen.send_signal(signal.SIGKILL)
                process.killed = True
        acknowledged = []
        for process in processes:
            process.out, process.err = process.popen.communicate()
            process.code = process.popen.returncode
            if process.killed:
                if process.code == -signal.SIGKILL:
                    figures["kills"] += 1
                    figures["killed_" + process.kind] += 1
                else:
                    process.killed = False  # it had exited between poll and kill
            if not process.killed and process.code != 0:
                failures.append("trial %d: %s exited %s: %s" %
                                (trial, process.args, process.code, process.err.strip()))
            if process.kind == "record":
                match = RECORD_LINE.match(process.out)
                if match:
                    acknowledged.append((int(match.group(1)), match.group(2), match.group(3)))
                elif process.code == 0:
                    failures.append("trial %d: %s exited 0 without its line: %r" %
                                    (trial, process.args, process.out))
        # The next write: closes what the killed processes left open.
        after = run(binary, db, ["record", "look(forward)", "--outcome", "success"])
        if after.returncode != 0:
            failures.append("trial %d: the write after the kills failed: %s" %
                            (trial, after.stderr.strip()))
        elif match := RECORD_LINE.match(after.stdout):
            acknowledged.append((int(match.group(1)), match.group(2), match.group(3)))
        figures["acknowledged"] += len(acknowledged)
        full = trial % 10 == 9 or trial == options.trials - 1
        figures["interrupted"] += check(db, processes, acknowledged, failures, trial, full)
        if failures and not options.quiet and len(failures) <= 20:
            for failure in failures[-5:]:
                print("FAIL " + failure, flush=True)
        if not options.quiet and (trial + 1) % 100 == 0:
            print("%d trials, %d kills, %d failures, %.1f s" %
                  (trial + 1, figures["kills"], len(failures), time.monotonic() - begin),
                  flush=True)

    conn = sqlite3.connect("file:%s?mode=ro" % db, uri=True)
    figures["missions"] = conn.execute("SELECT count(*) FROM missions").fetchone()[0]
    executions = conn.execute("SELECT count(*) FROM executions").fetchone()[0]
    conn.close()
    elapsed = time.monotonic() - begin
    print("crash stress: %d trials, %d processes, %d killed with SIGKILL (%d record, %d "
          "simulate), %d acknowledged records checked, %d missions (%d interrupted), "
          "%d executions, %d failures, %.1f s" %
          (options.trials, figures["processes"], figures["kills"], figures["killed_record"],
           figures["killed_simulate"], figures["acknowledged"], figures["missions"],
           figures["interrupted"], executions, len(failures), elapsed))
    if failures:
        for failure in failures[:20]:
            print("FAIL " + failure)
        print("database kept in %s" % workdir)
        return 1
    if not options.workdir:
        shutil.rmtree(workdir, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
