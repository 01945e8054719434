# Run the workflow on a SLURM cluster: snakemake --profile profiles/slurm [--configfile config/paper.yaml]
# Each job is one sbatch job; the short per-run statistics are grouped so the scheduler
# sees a few dozen jobs, not thousands. Cluster-specific settings (account, partition)
# go in default-resources below or on the command line, e.g.
#   --default-resources slurm_account=myproj slurm_partition=compute
executor: slurm
jobs: 200
latency-wait: 60
retries: 1
rerun-triggers: [mtime, params, input, code]
# a job killed with snakemake (node lost, SIGKILL) may leave an output marked
# incomplete: rerun it, so that the same command recovers (simulations resume from
# their checkpoints)
rerun-incomplete: true
printshellcmds: true
# Without accounting, the plugin's default status command (sacct) fails quietly and the
# workflow waits forever; squeue needs MinJobAge >= 120 s in slurm.conf.
slurm-status-command: squeue
default-resources:
  runtime: 30        # minutes
  mem_mb: 2000
set-resources:
  simulate:
    runtime: 1440    # paper-sized runs: up to a day each
    mem_mb: 4000
set-threads:
  simulate: 1        # numba threads per simulation (= cpus_per_task)
# per-run statistics are minutes each: eight to a job
groups:
  channel_statistics: stats
  disk_statistics: stats
  packing_statistics: stats
  local_velocity_statistics: stats
group-components:
  stats: 8
