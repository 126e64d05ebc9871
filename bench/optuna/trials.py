#!/usr/bin/env python3
"""Optuna's throughput with a no-op objective, for bench/optuna_compare.py.

N worker processes (default 2) share one study in one storage and run a fixed
number of trials between them. A trial is what one of our jobs is to the
coordinator: `study.ask()`, three `suggest_float` (our three design variables),
a no-op objective (their sum of squares), `study.tell()`. The sampler is
`RandomSampler` (the cheapest; our bench's designs are a given starting set).
The time is from the first worker's start (after every worker has opened the
storage and loaded the study) to the last one's finish; it prints one JSON line:

  {"storage": ..., "workers": N, "trials": T, "seconds": s, "trials_per_s": r, ...}

Usage: trials.py --storage journal|sqlite [--workers 2] [--trials 2000] [--dir D]
"""
import argparse
import json
import multiprocessing as mp
import os
import sys
import tempfile
import time

import optuna
from optuna.storages import JournalStorage, RDBStorage
from optuna.storages.journal import JournalFileBackend

STUDY = "noop"


def storage(kind, path):
    if kind == "journal":
        return JournalStorage(JournalFileBackend(path))
    return RDBStorage(f"sqlite:///{path}")


def objective(trial):
    return sum(trial.suggest_float(f"x{i}", -2.0, 2.0) ** 2 for i in range(1, 4))


def worker(kind, path, n, barrier, out):
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.load_study(study_name=STUDY, storage=storage(kind, path),
                              sampler=optuna.samplers.RandomSampler())
    barrier.wait()
    start = time.time()
    for _ in range(n):
        trial = study.ask()
        study.tell(trial, objective(trial))
    out.put((start, time.time(), n))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--storage", choices=["journal", "sqlite"], required=True)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--trials", type=int, default=2000, help="in all, split among workers")
    p.add_argument("--dir", help="for the storage file (default: a temporary directory)")
    a = p.parse_args()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    with tempfile.TemporaryDirectory(dir=a.dir) as d:
        path = os.path.join(d, "optuna.log" if a.storage == "journal" else "optuna.db")
        optuna.create_study(study_name=STUDY, storage=storage(a.storage, path))
        ctx = mp.get_context("spawn")
        barrier, out = ctx.Barrier(a.workers), ctx.Queue()
        shares = [a.trials // a.workers + (i < a.trials % a.workers) for i in range(a.workers)]
        procs = [ctx.Process(target=worker, args=(a.storage, path, n, barrier, out))
                 for n in shares]
        for pr in procs:
            pr.start()
        got = [out.get() for _ in procs]
        for pr in procs:
            pr.join()
        if any(pr.exitcode != 0 for pr in procs):
            sys.exit("a worker failed")
        done = len(optuna.load_study(study_name=STUDY, storage=storage(a.storage, path))
                   .get_trials(deepcopy=False, states=[optuna.trial.TrialState.COMPLETE]))
        assert done == a.trials, (done, a.trials)
    secs = max(g[1] for g in got) - min(g[0] for g in got)
    print(json.dumps({
        "storage": a.storage, "workers": a.workers, "trials": a.trials,
        "seconds": secs, "trials_per_s": a.trials / secs,
        "optuna": optuna.__version__, "python": sys.version.split()[0],
        "backend": "JournalStorage(JournalFileBackend)" if a.storage == "journal"
        else "RDBStorage(sqlite file)",
    }))


if __name__ == "__main__":
    main()
