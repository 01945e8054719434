rule compile_kernels:
    """Compile the numba kernels once before parallel jobs start (concurrent compiles
    into a cold cache are unsafe)."""
    output:
        touch("results/.kernels_compiled"),
    input:
        package_sources(ENGINE_SOURCES),
    log:
        "logs/compile_kernels.log",
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/compile_kernels.py"


rule simulate:
    output:
        "results/runs/{shape}_{geometry}_ad{aspect}_seed{seed}.nc",
    input:
        src=package_sources(ENGINE_SOURCES),
        compiled="results/.kernels_compiled",
    params:
        cfg=run_config,
    wildcard_constraints:
        shape="rod|ellipse",
        geometry="channel|disk",
        seed=r"\d+",
    threads: 1
    log:
        "logs/simulate/{shape}_{geometry}_ad{aspect}_seed{seed}.log",
    conda:
        "../envs/proliferate.yaml"
    benchmark:
        "benchmarks/simulate/{shape}_{geometry}_ad{aspect}_seed{seed}.tsv"
    script:
        "../scripts/simulate.py"
