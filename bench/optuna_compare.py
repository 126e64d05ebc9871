#!/usr/bin/env python3
"""Our coordinator against Optuna's storages, side by side, in one call (issue 19).

A manual bench (it needs PyPI and minutes; CI does not run it). It makes or
reuses a virtual environment with bench/optuna/requirements.txt (pinned optuna),
builds the release `rotor-bench-service` (or takes --bin), then alternates, R
rounds (default 3), with the same worker count (default 2) and the same count:

  ours     rotor-bench-service --workers W --jobs N --repeat 1 --json
  journal  bench/optuna/trials.py --storage journal (JournalFileBackend)
  sqlite   bench/optuna/trials.py --storage sqlite  (RDBStorage, a SQLite file)

The unit compared: one of our jobs (a lease, a no-op answer, its completion; the
bench's designs are one-job designs, so one job is one design evaluated, with the
optimizer's call after it) against one Optuna trial (ask, three suggest_float, a
no-op objective, tell). A case-1 design is 13 jobs, so these are not designs/s
of case 1. It prints each run with the load average before and after, then
medians, ranges and the ratio ours / Optuna per storage. Usage:

  bench/optuna_compare.py [--rounds 3] [--workers 2] [--count 2000]
                          [--venv target/optuna-venv] [--bin target/release]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import venv

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REQS = os.path.join(ROOT, "bench", "optuna", "requirements.txt")
TRIALS = os.path.join(ROOT, "bench", "optuna", "trials.py")


def fmt(x):
    return f"{x:.0f}" if x >= 100 else f"{x:.1f}"


def load():
    return "%.2f %.2f %.2f" % os.getloadavg()


def last_json(text):
    for line in reversed(text.splitlines()):
        if line.startswith("{"):
            return json.loads(line)
    raise SystemExit("no JSON line in:\n" + text)


def python_of(d):
    py = os.path.join(d, "bin", "python")
    stamp = os.path.join(d, "requirements.txt")
    want = open(REQS).read()
    if not os.path.exists(py):
        venv.create(d, with_pip=True)
    if not os.path.exists(stamp) or open(stamp).read() != want:
        subprocess.run([py, "-m", "pip", "install", "-q", "-r", REQS], check=True)
        with open(stamp, "w") as f:
            f.write(want)
    return py


def bench_bin(a):
    if a.bin:
        return os.path.join(a.bin, "rotor-bench-service")
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    subprocess.run(["cargo", "build", "--release", "-p", "rotor-e2e", "-p", "rotor-server",
                    "-p", "rotor-worker", "--bins"], cwd=ROOT, check=True)
    return os.path.join(target, "release", "rotor-bench-service")


def run(cmd, env=None):
    before = load()
    out = subprocess.run(cmd, cwd=ROOT, env=env, check=True, capture_output=True, text=True)
    return last_json(out.stdout), before, load()


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--count", type=int, default=2000, help="jobs / trials per run")
    p.add_argument("--venv", default=os.path.join(ROOT, "target", "optuna-venv"))
    p.add_argument("--bin", help="directory of a built release rotor-bench-service")
    a = p.parse_args()
    py = python_of(a.venv)
    binary = bench_bin(a)
    env = dict(os.environ, RUSTUP_TOOLCHAIN=os.environ.get("RUSTUP_TOOLCHAIN", "stable"))
    versions = subprocess.run([py, "-c", "import optuna, sqlalchemy, sys; print("
                               "'optuna', optuna.__version__, '/ SQLAlchemy', "
                               "sqlalchemy.__version__, '/ Python', sys.version.split()[0])"],
                              check=True, capture_output=True, text=True).stdout.strip()
    rustc = subprocess.run(["rustc", "--version"], capture_output=True, text=True).stdout.strip()
    print(f"{os.cpu_count()} cores; {versions}; {rustc}; load at start {load()}")
    print(f"unit: one job of ours (lease, no-op answer, completion; one-job designs) "
          f"= one Optuna trial (ask, 3 suggest_float, no-op objective, tell); "
          f"{a.count} per run, {a.workers} workers each; a case-1 design is 13 jobs")
    kinds = {
        "ours": [binary, "--workers", str(a.workers), "--jobs", str(a.count),
                 "--repeat", "1", "--json"],
        "journal": [py, TRIALS, "--storage", "journal", "--workers", str(a.workers),
                    "--trials", str(a.count)],
        "sqlite": [py, TRIALS, "--storage", "sqlite", "--workers", str(a.workers),
                   "--trials", str(a.count)],
    }
    rates = {k: [] for k in kinds}
    print(f"{'round':>5} {'what':>8} {'per s':>8} {'load before':>16} {'load after':>16}")
    for r in range(1, a.rounds + 1):
        for k, cmd in kinds.items():
            res, before, after = run(cmd, env)
            rate = res["rows"][0]["jobs_per_s"][0] if k == "ours" else res["trials_per_s"]
            rates[k].append(rate)
            print(f"{r:>5} {k:>8} {fmt(rate):>8} {before:>16} {after:>16}", flush=True)
    ours = statistics.median(rates["ours"])
    print(f"\n{'what':>8} {'median/s':>9} {'range':>12} {'ours / it':>10}")
    for k, v in rates.items():
        med = statistics.median(v)
        ratio = "" if k == "ours" else f"{ours / med:.1f}x"
        print(f"{k:>8} {fmt(med):>9} {fmt(min(v)) + '-' + fmt(max(v)):>12} {ratio:>10}")
    print(f"load at end {load()}")


if __name__ == "__main__":
    sys.exit(main())
