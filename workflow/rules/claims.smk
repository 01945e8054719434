def claims_inputs(wildcards=None):
    """The aggregates the grid makes (a grid without disks has no disk aggregate)."""
    out = {"packing": "results/aggregates/packing.nc", "local_velocity": "results/aggregates/local_velocity.nc",
           "overlap": "results/aggregates/overlap.nc"}
    if channel_stats():
        out["channel"] = "results/aggregates/channel.nc"
    if disk_stats():
        out["disk"] = "results/aggregates/disk.nc"
    return out


rule claims:
    """The paper's claims about Figures 2-5 tested on the aggregates (proliferate.claims)."""
    output:
        report("results/claims.md", caption="../report/claims.rst", category="Claims"),
    input:
        unpack(claims_inputs),
    params:
        grid={k: list(v) for k, v in config["grid"].items()},
    log:
        "logs/claims.log",
    benchmark:
        "benchmarks/claims.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/claims.py"
