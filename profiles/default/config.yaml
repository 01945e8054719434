cores: all
rerun-triggers: [mtime, params, input, code]
# a job killed with snakemake (node lost, SIGKILL) may leave an output marked
# incomplete: rerun it, so that the same command recovers (simulations resume from
# their checkpoints)
rerun-incomplete: true
printshellcmds: true
