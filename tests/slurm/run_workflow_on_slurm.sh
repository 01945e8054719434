#!/usr/bin/env bash
# The SLURM profile on a real scheduler: start a one-node SLURM here, run config/test.yaml
# once locally and once through --executor slurm (profiles/slurm), and require the same
# aggregates. Needs root (it installs and starts the daemons). Called by .ci/run.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
WORK=${1:-$(mktemp -d /tmp/proliferate-slurm-XXXX)}
LIMIT=${SLURM_TEST_TIMEOUT:-1500}   # seconds; a hang becomes a failure
mkdir -p "$WORK/local" "$WORK/slurm"
"$ROOT/tests/slurm/one_node_slurm.sh" start
trap '"$ROOT/tests/slurm/one_node_slurm.sh" stop' EXIT

snake() { python -m snakemake -s "$ROOT/Snakefile" --configfile "$ROOT/config/test.yaml" "$@"; }

echo "== dry run of config/test.yaml"
snake -d "$WORK/local" -n --quiet rules --cores 2
echo "== local run"
t0=$(date +%s)
timeout -s INT "$LIMIT" python -m snakemake -s "$ROOT/Snakefile" --configfile "$ROOT/config/test.yaml" \
    -d "$WORK/local" --profile "$ROOT/profiles/default" --cores 2 --quiet progress
echo "local run: $(( $(date +%s) - t0 )) s"
echo "== run through SLURM"
t0=$(date +%s)
timeout -s INT "$LIMIT" python -m snakemake -s "$ROOT/Snakefile" --configfile "$ROOT/config/test.yaml" \
    -d "$WORK/slurm" --profile "$ROOT/profiles/slurm" --jobs 4 \
    --slurm-init-seconds-before-status-checks 2 --quiet progress
echo "slurm run: $(( $(date +%s) - t0 )) s"
sacct_free_jobs=$(squeue -h -t all -o %i | wc -l)
echo "jobs seen by squeue: $sacct_free_jobs"
[ "$sacct_free_jobs" -gt 0 ] || { echo "no job went through SLURM" >&2; exit 1; }
python "$ROOT/tests/slurm/compare_aggregates.py" "$WORK/local" "$WORK/slurm"
echo "SLURM profile: same aggregates as the local run"
