#!/usr/bin/env bash
# Workers on a Slurm cluster: one rotor-worker per allocated task, all pointed at
# one coordinator that runs elsewhere (on a service node; docs/deploy.md).
#
#   ROTOR_SERVER=http://coordinator:8750 sbatch --export=ALL deploy/slurm/rotor-workers.sbatch
#
# ROTOR_TOKEN comes from the environment (e.g. `set -a; . /etc/rotor/rotor.env`),
# never the command line. Each worker exits once the coordinator has had no job
# for ROTOR_IDLE_EXIT_S seconds (default 60), so a finished study frees the
# allocation; a cancelled allocation (scancel) loses nothing: its leases expire and
# the jobs go to the next workers. Resubmit to go on.
#SBATCH --job-name=rotor-workers
#SBATCH --ntasks=16
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
set -euo pipefail
: "${ROTOR_SERVER:?set ROTOR_SERVER=http://host:8750}"
: "${ROTOR_TOKEN:?set ROTOR_TOKEN (in the environment, not on the command line)}"
export ROTOR_SERVER ROTOR_TOKEN
srun --kill-on-bad-exit=0 rotor-worker --concurrency 1 --idle-exit-s "${ROTOR_IDLE_EXIT_S:-60}"
