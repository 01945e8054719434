rule channel_statistics:
    output:
        "results/stats/{shape}_channel_ad{aspect}_seed{seed}.nc",
    input:
        traj="results/runs/{shape}_channel_ad{aspect}_seed{seed}.nc",
        src=package_sources(ANALYSIS_SOURCES),
    params:
        analysis=analysis_params,
    log:
        "logs/channel_statistics/{shape}_ad{aspect}_seed{seed}.log",
    benchmark:
        "benchmarks/channel_statistics/{shape}_ad{aspect}_seed{seed}.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/channel_statistics.py"


rule aggregate_channel:
    output:
        "results/aggregates/channel.nc",
    input:
        stats=channel_stats(),
        src=package_sources(("studies",)),
    log:
        "logs/aggregate_channel.log",
    benchmark:
        "benchmarks/aggregate_channel.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/aggregate_channel.py"


rule disk_statistics:
    output:
        "results/stats/{shape}_disk_ad{aspect}_seed{seed}.nc",
    input:
        traj="results/runs/{shape}_disk_ad{aspect}_seed{seed}.nc",
        src=package_sources(ANALYSIS_SOURCES),
    params:
        analysis=analysis_params,
    log:
        "logs/disk_statistics/{shape}_ad{aspect}_seed{seed}.log",
    benchmark:
        "benchmarks/disk_statistics/{shape}_ad{aspect}_seed{seed}.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/disk_statistics.py"


rule aggregate_disk:
    output:
        "results/aggregates/disk.nc",
    input:
        stats=disk_stats(),
        src=package_sources(("studies",)),
    log:
        "logs/aggregate_disk.log",
    benchmark:
        "benchmarks/aggregate_disk.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/aggregate_disk.py"


rule aggregate_snapshots:
    output:
        "results/aggregates/snapshots.nc",
    input:
        runs=snapshot_trajectories(),
        src=package_sources(("studies", "io.py")),
    log:
        "logs/aggregate_snapshots.log",
    benchmark:
        "benchmarks/aggregate_snapshots.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/aggregate_snapshots.py"


rule packing_statistics:
    output:
        "results/stats/packing/{shape}_{geometry}_ad{aspect}_seed{seed}.nc",
    input:
        traj="results/runs/{shape}_{geometry}_ad{aspect}_seed{seed}.nc",
        src=package_sources(ANALYSIS_SOURCES),
    params:
        analysis=analysis_params,
    log:
        "logs/packing_statistics/{shape}_{geometry}_ad{aspect}_seed{seed}.log",
    benchmark:
        "benchmarks/packing_statistics/{shape}_{geometry}_ad{aspect}_seed{seed}.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/packing_statistics.py"


rule aggregate_packing:
    output:
        "results/aggregates/packing.nc",
    input:
        stats=packing_stats(),
        src=package_sources(("studies",)),
    log:
        "logs/aggregate_packing.log",
    benchmark:
        "benchmarks/aggregate_packing.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/aggregate_packing.py"


rule local_velocity_statistics:
    output:
        "results/stats/local_velocity/{shape}_{geometry}_ad{aspect}_seed{seed}.nc",
    input:
        traj="results/runs/{shape}_{geometry}_ad{aspect}_seed{seed}.nc",
        src=package_sources(ANALYSIS_SOURCES),
    params:
        analysis=analysis_params,
    log:
        "logs/local_velocity_statistics/{shape}_{geometry}_ad{aspect}_seed{seed}.log",
    benchmark:
        "benchmarks/local_velocity_statistics/{shape}_{geometry}_ad{aspect}_seed{seed}.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/local_velocity_statistics.py"


rule aggregate_local_velocity:
    output:
        "results/aggregates/local_velocity.nc",
    input:
        stats=local_velocity_stats(),
        src=package_sources(("studies", "analysis")),
    log:
        "logs/aggregate_local_velocity.log",
    benchmark:
        "benchmarks/aggregate_local_velocity.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/aggregate_local_velocity.py"


rule overlap_statistics:
    output:
        "results/stats/overlap/{shape}_{geometry}_ad{aspect}_seed{seed}.nc",
    input:
        traj="results/runs/{shape}_{geometry}_ad{aspect}_seed{seed}.nc",
        src=package_sources(ANALYSIS_SOURCES),
    params:
        analysis=analysis_params,
    log:
        "logs/overlap_statistics/{shape}_{geometry}_ad{aspect}_seed{seed}.log",
    benchmark:
        "benchmarks/overlap_statistics/{shape}_{geometry}_ad{aspect}_seed{seed}.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/overlap_statistics.py"


rule aggregate_overlap:
    output:
        "results/aggregates/overlap.nc",
    input:
        stats=overlap_stats(),
        src=package_sources(("studies",)),
    log:
        "logs/aggregate_overlap.log",
    benchmark:
        "benchmarks/aggregate_overlap.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/aggregate_overlap.py"
