#!/usr/bin/env bash
# Fault tolerance of the workflow (issue 13): run config/test.yaml (lengthened to
# t_end = 6 and checkpointing after every frame, so that a simulation spends seconds
# past its numba start-up) to its aggregates once without interruption; then again in a fresh directory,
# SIGKILL snakemake and every job it started as soon as a simulation has written a
# checkpoint, and rerun the same command (after `snakemake --unlock`, which a killed
# snakemake needs). Requires: the killed simulations resumed from their checkpoints,
# and every trajectory and aggregate is byte-identical to the uninterrupted run's.
# Called by .ci/run; about 4 minutes on 2 cores.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
WORK=${1:-$(mktemp -d /tmp/proliferate-kill-XXXX)}
LIMIT=${KILL_TEST_TIMEOUT:-900}
mkdir -p "$WORK/clean" "$WORK/killed"
CFG="$WORK/kill.yaml"
python - "$ROOT/config/test.yaml" "$CFG" <<'PY'
import sys, yaml
cfg = yaml.safe_load(open(sys.argv[1]))
cfg["simulation"].update(t_end=6.0, checkpoint_interval=0.0)  # a checkpoint after every frame
cfg["analysis"]["steady_state_from"] = 4.0
yaml.safe_dump(cfg, open(sys.argv[2], "w"))
PY
TARGETS="results/aggregates/channel.nc results/aggregates/disk.nc results/aggregates/packing.nc \
results/aggregates/local_velocity.nc results/aggregates/snapshots.nc"
snake() { timeout -s INT "$LIMIT" python -m snakemake -s "$ROOT/Snakefile" --configfile "$CFG" \
    --profile "$ROOT/profiles/default" --cores 2 --quiet progress -d "$@"; }

echo "== uninterrupted run"
snake "$WORK/clean" $TARGETS

echo "== run to be killed"
setsid python -m snakemake -s "$ROOT/Snakefile" --configfile "$CFG" --profile "$ROOT/profiles/default" \
    --cores 2 --quiet progress -d "$WORK/killed" $TARGETS > "$WORK/killed.log" 2>&1 &
PID=$!
seen=0
for _ in $(seq 1 6000); do
    if compgen -G "$WORK/killed/results/runs/*.nc.parts/checkpoint.npz" > /dev/null; then seen=1; break; fi
    kill -0 "$PID" 2>/dev/null || { echo "the run ended before any checkpoint" >&2; exit 1; }
    sleep 0.02
done
[ "$seen" = 1 ] || { echo "no checkpoint within 120 s" >&2; exit 1; }
# the whole tree at once, as a dying node would (jobs may sit in sessions of their own)
tree() { local p; for p in $(ps -o pid= --ppid "$1"); do tree "$p"; done; echo "$1"; }
kill -STOP $(tree "$PID") 2>/dev/null || true
kill -KILL $(tree "$PID") 2>/dev/null || true
wait "$PID" 2>/dev/null || true
KILLED=$(cd "$WORK/killed/results/runs" && ls -d *.nc.parts 2>/dev/null | sed 's/.nc.parts$//' || true)
[ -n "$KILLED" ] || { echo "no simulation was running with a checkpoint at the kill" >&2; exit 1; }
echo "killed while checkpointed: $KILLED"

echo "== rerun of the same command"
python -m snakemake -s "$ROOT/Snakefile" --configfile "$CFG" -d "$WORK/killed" --unlock --quiet
snake "$WORK/killed" $TARGETS

for run in $KILLED; do
    grep -q "resuming" "$WORK/killed/logs/simulate/$run.log" \
        || { echo "$run did not resume from its checkpoint" >&2; exit 1; }
    echo "$run resumed from its checkpoint"
done
status=0
for f in $(cd "$WORK/clean" && ls results/runs/*.nc results/aggregates/*.nc); do
    if cmp -s "$WORK/clean/$f" "$WORK/killed/$f"; then echo "identical: $f"; else echo "DIFFERS: $f" >&2; status=1; fi
done
exit $status
