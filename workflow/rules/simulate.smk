rule compile_kernels:
    """Compile the numba kernels once before parallel jobs start (concurrent compiles
    into a cold cache are unsafe)."""
    output:
        touch("results/.kernels_compiled"),
    input:
        package_sources(ENGINE_SOURCES),
    log:
        "logs/compile_kernels.log",
    benchmark:
        "benchmarks/compile_kernels.tsv"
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
    threads: 1
    priority: simulation_priority
    log:
        "logs/simulate/{shape}_{geometry}_ad{aspect}_seed{seed}.log",
    conda:
        "../envs/proliferate.yaml"
    benchmark:
        "benchmarks/simulate/{shape}_{geometry}_ad{aspect}_seed{seed}.tsv"
    script:
        "../scripts/simulate.py"
