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
