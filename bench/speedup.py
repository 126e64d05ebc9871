#!/usr/bin/env python3
"""Case 1 (or any study) with 1 and 2 workers, alternately, in one call (issue 19).

For each run: the wall time of `rotor run STUDY --workers N --new`, and from the
jobs and designs the run stored (SQLite, read with Python's sqlite3):

  work W      the sum of every done job's time: its run time on the worker
              (run_us, as the worker reports it), else finished_ms - leased_ms
              (a worker that leases ahead holds a lease before it starts it);
  path P      the critical path of the job graph: for each optimizer step, the
              longest trim -> (stability | perturbation) -> assembly chain of the designs it
              proposed, summed over the steps (designs of one step are
              independent; each step waits for the previous one's evaluation);
  gaps G      the coordinator's time between a step's last job and the next
              step's first lease (optimizer, storing, leasing);
  bound B(n)  the least time n workers could take with these job times: per
              step of one design, each level of its graph in max(longest job,
              level work / n); per step of several, max(longest chain, step
              work / n); summed, plus G and the time before the first lease.

It prints each run (the process's wall time, and the study's: from its creation
to its last job's end, which the ratio and the bound use), the medians, the ratio
of the 1-worker to the 2-worker study time, and how far each run is from its
bound. Usage:

  bench/speedup.py [--study studies/case1-soft-inplane.toml] [--rounds 3]
                   [--bin target/release] [--prefetch 0,1] [--granularity auto,stages]

A variant is printed as PREFETCH/GRANULARITY ('-': the worker's default).
"""
import argparse
import json
import os
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import time


def analyse(db):
    c = sqlite3.connect(db)
    (study_id, created) = c.execute(
        "SELECT id, created_ms FROM studies ORDER BY seq DESC LIMIT 1").fetchone()
    jobs = c.execute(
        "SELECT design_idx, node, kind, parents, leased_ms, finished_ms, run_us FROM jobs "
        "WHERE study_id = ? AND state = 'done'", (study_id,)).fetchall()
    steps = dict(c.execute(
        "SELECT idx, step_seq FROM designs WHERE study_id = ?", (study_id,)).fetchall())
    by_design = {}
    for d, node, kind, parents, leased, finished, run_us in jobs:
        ran = run_us / 1e3 if run_us is not None else finished - leased
        by_design.setdefault(d, {})[node] = (json.loads(parents), leased, finished, ran)
    groups = {}
    for d, nodes in by_design.items():
        # Longest chain through the design's graph (parents before children).
        finish = {}
        depth = {}
        for node in sorted(nodes):
            parents, _, _, ran = nodes[node]
            finish[node] = ran + max((finish[p] for p in parents), default=0)
            depth[node] = 1 + max((depth[p] for p in parents), default=-1)
        g = groups.setdefault(steps[d], {"path": 0, "work": 0, "first": None, "last": 0,
                                         "levels": []})
        levels = {}
        for node, (_, _, _, ran) in nodes.items():
            levels.setdefault(depth[node], []).append(ran)
        g["levels"].append([levels[k] for k in sorted(levels)])
        g["path"] = max(g["path"], max(finish.values()))
        g["work"] += sum(ran for _, _, _, ran in nodes.values())
        first = min(leased for _, leased, _, _ in nodes.values())
        g["first"] = first if g["first"] is None else min(g["first"], first)
        g["last"] = max(g["last"], max(done for _, _, done, _ in nodes.values()))
    order = sorted(groups)
    gaps = groups[order[0]]["first"] - created
    for a, b in zip(order, order[1:]):
        gaps += max(0, groups[b]["first"] - groups[a]["last"])
    work = sum(g["work"] for g in groups.values())
    path = sum(g["path"] for g in groups.values())

    def bound(n):
        # A step of one design: its levels (trim; the jobs that need only the
        # trim; the assembly) run one after another, each in at least
        # max(its longest job, its work / n). A step of several designs:
        # max(longest chain, work / n).
        total = gaps
        for g in groups.values():
            if len(g["levels"]) == 1:
                total += sum(max(max(lv), sum(lv) / n) for lv in g["levels"][0])
            else:
                total += max(g["path"], g["work"] / n)
        return total

    designs = len(by_design)
    study_s = (max(g["last"] for g in groups.values()) - created) / 1e3
    return {"designs": designs, "study_s": study_s, "jobs": len(jobs), "work_s": work / 1e3,
            "path_s": path / 1e3, "gaps_s": gaps / 1e3,
            "bound1_s": bound(1) / 1e3, "bound2_s": bound(2) / 1e3}


def run(bin_dir, study, workers, db, prefetch, granularity):
    env = dict(os.environ)
    if prefetch is not None:
        # `rotor run`'s workers read it (rotor-worker --prefetch).
        env["ROTOR_WORKER_PREFETCH"] = str(prefetch)
    t0 = time.monotonic()
    cmd = [os.path.join(bin_dir, "rotor"), "run", study, "--workers", str(workers),
           "--db", db, "--new", "--json"]
    if granularity is not None:
        cmd += ["--job-granularity", granularity]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    return time.monotonic() - t0


def label_of(variant):
    p, g = variant
    return f"{'-' if p is None else p}/{g or 'auto'}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--study", default="studies/case1-soft-inplane.toml")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--bin", default="target/release")
    ap.add_argument("--prefetch", default=None,
                    help="the workers' --prefetch, or several (e.g. 0,1) to compare them "
                         "side by side in each round (default: the worker's own default)")
    ap.add_argument("--granularity", default=None,
                    help="rotor run --job-granularity, or several (e.g. auto,stages) to compare "
                         "them side by side in each round (default: auto)")
    a = ap.parse_args()
    prefetches = [None] if a.prefetch is None else [int(p) for p in a.prefetch.split(",")]
    cuts = [None] if a.granularity is None else a.granularity.split(",")
    # Each variant: (prefetch, granularity).
    variants = [(p, g) for p in prefetches for g in cuts]
    tmp = tempfile.mkdtemp(prefix="rotor-speedup-")
    walls = {(p, n): [] for p in variants for n in (1, 2)}
    try:
        load = open("/proc/loadavg").read().split()[:3]
    except OSError:
        load = ["?"]
    print(f"# {a.study}, {a.rounds} rounds of 1 then 2 workers; {os.cpu_count()} cores, "
          f"load {' '.join(load)} at start")
    print("variant         workers  process_s  study_s  designs  jobs  work_s  path_s  gaps_s  bound_s  "
          "study/bound")
    for r in range(a.rounds):
        for p in variants:
            for n in (1, 2):
                db = os.path.join(tmp, f"run-{r}-{p[0]}-{p[1]}-{n}.db")
                wall = run(a.bin, a.study, n, db, *p)
                s = analyse(db)
                b = s[f"bound{n}_s"]
                walls[(p, n)].append((s["study_s"], b))
                print(f"{label_of(p):>14}  {n:7d}  {wall:9.2f}  "
                      f"{s['study_s']:7.2f}  {s['designs']:7d}  {s['jobs']:4d}  "
                      f"{s['work_s']:6.2f}  {s['path_s']:6.2f}  {s['gaps_s']:6.2f}  {b:7.2f}  "
                      f"{s['study_s'] / b:11.3f}")
                sys.stdout.flush()
    for p in variants:
        label = "" if p == (None, None) else f"{label_of(p)}: "
        m1 = statistics.median(w for w, _ in walls[(p, 1)])
        m2 = statistics.median(w for w, _ in walls[(p, 2)])
        b2 = statistics.median(b for _, b in walls[(p, 2)])
        b1 = statistics.median(b for _, b in walls[(p, 1)])
        # Paired: each round's 1-worker run against the 2-worker run right after
        # it, so a slow drift of the machine's load falls on both.
        paired = statistics.median(w1 / w2 for (w1, _), (w2, _) in
                                   zip(walls[(p, 1)], walls[(p, 2)]))
        print(f"{label}median study time: 1 worker {m1:.2f} s, 2 workers {m2:.2f} s; "
              f"ratio {m1 / m2:.2f}x; median of the rounds' ratios {paired:.2f}x")
        print(f"{label}median bound: 1 worker {b1:.2f} s, 2 workers {b2:.2f} s; "
              f"2-worker run at {m2 / b2:.2f}x its bound; bound ratio {m1 / b2:.2f}x")
    try:
        load = open("/proc/loadavg").read().split()[:3]
    except OSError:
        load = ["?"]
    print(f"# load {' '.join(load)} at the end")


if __name__ == "__main__":
    main()
