rule channel_statistics:
    output:
        "results/stats/{shape}_channel_ad{aspect}_seed{seed}.nc",
    input:
        traj="results/runs/{shape}_channel_ad{aspect}_seed{seed}.nc",
        src=package_sources(ANALYSIS_SOURCES),
    params:
        analysis=analysis_params,
    wildcard_constraints:
        shape="rod|ellipse",
        seed=r"\d+",
    log:
        "logs/channel_statistics/{shape}_ad{aspect}_seed{seed}.log",
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/channel_statistics.py"


rule aggregate_channel:
    output:
        "results/aggregates/channel.nc",
    input:
        stats=channel_stats(),
        src=package_sources(("statistics.py",)),
    log:
        "logs/aggregate_channel.log",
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
    wildcard_constraints:
        shape="rod|ellipse",
        seed=r"\d+",
    log:
        "logs/disk_statistics/{shape}_ad{aspect}_seed{seed}.log",
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/disk_statistics.py"


rule aggregate_disk:
    output:
        "results/aggregates/disk.nc",
    input:
        stats=disk_stats(),
        src=package_sources(("statistics.py",)),
    log:
        "logs/aggregate_disk.log",
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/aggregate_disk.py"


rule aggregate_snapshots:
    output:
        "results/aggregates/snapshots.nc",
    input:
        runs=snapshot_trajectories(),
        src=package_sources(("statistics.py", "io.py")),
    log:
        "logs/aggregate_snapshots.log",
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
    wildcard_constraints:
        shape="rod|ellipse",
        geometry="channel|disk",
        seed=r"\d+",
    log:
        "logs/packing_statistics/{shape}_{geometry}_ad{aspect}_seed{seed}.log",
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/packing_statistics.py"


rule aggregate_packing:
    output:
        "results/aggregates/packing.nc",
    input:
        stats=packing_stats(),
        src=package_sources(("statistics.py",)),
    log:
        "logs/aggregate_packing.log",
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
    wildcard_constraints:
        shape="rod|ellipse",
        geometry="channel|disk",
        seed=r"\d+",
    log:
        "logs/local_velocity_statistics/{shape}_{geometry}_ad{aspect}_seed{seed}.log",
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/local_velocity_statistics.py"


rule aggregate_local_velocity:
    output:
        "results/aggregates/local_velocity.nc",
    input:
        stats=local_velocity_stats(),
        src=package_sources(("statistics.py", "analysis")),
    log:
        "logs/aggregate_local_velocity.log",
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/aggregate_local_velocity.py"
