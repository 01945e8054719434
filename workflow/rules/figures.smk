rule fig2_channel_order_stress:
    output:
        report(
            multiext("results/figures/fig2_channel_order_stress", ".png", ".pdf"),
            caption="../report/fig2.rst",
            category="Figures",
        ),
    input:
        channel="results/aggregates/channel.nc",
        src=package_sources(PLOT_SOURCES),
    log:
        "logs/figures/fig2.log",
    benchmark:
        "benchmarks/figures/fig2.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/fig2.py"


rule fig3_disk_statistics:
    output:
        report(
            multiext("results/figures/fig3_disk_statistics", ".png", ".pdf"),
            caption="../report/fig3.rst",
            category="Figures",
        ),
    input:
        disk="results/aggregates/disk.nc",
        snapshots="results/aggregates/snapshots.nc",
        src=package_sources(PLOT_SOURCES + ("analysis",)),
    log:
        "logs/figures/fig3.log",
    benchmark:
        "benchmarks/figures/fig3.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/fig3.py"


rule fig1_channel_snapshots:
    output:
        report(
            multiext("results/figures/fig1_channel_snapshots", ".png", ".pdf"),
            caption="../report/fig1.rst",
            category="Figures",
        ),
    input:
        snapshots="results/aggregates/snapshots.nc",
        src=package_sources(PLOT_SOURCES),
    log:
        "logs/figures/fig1.log",
    benchmark:
        "benchmarks/figures/fig1.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/fig1.py"


rule fig4_packing:
    output:
        report(
            multiext("results/figures/fig4_packing", ".png", ".pdf"),
            caption="../report/fig4.rst",
            category="Figures",
        ),
    input:
        packing="results/aggregates/packing.nc",
        channel="results/aggregates/channel.nc",
        src=package_sources(PLOT_SOURCES),
    log:
        "logs/figures/fig4.log",
    benchmark:
        "benchmarks/figures/fig4.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/fig4.py"


rule fig5_local_velocity:
    output:
        report(
            multiext("results/figures/fig5_local_velocity", ".png", ".pdf"),
            caption="../report/fig5.rst",
            category="Figures",
        ),
    input:
        local_velocity="results/aggregates/local_velocity.nc",
        src=package_sources(PLOT_SOURCES),
    log:
        "logs/figures/fig5.log",
    benchmark:
        "benchmarks/figures/fig5.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/fig5.py"


rule animation:
    output:
        report("results/animations/{run}.gif", caption="../report/animation.rst", category="Animations"),
    input:
        traj="results/runs/{run}.nc",
        src=package_sources(PLOT_SOURCES + ("io.py",)),
    params:
        every=ANIMATION["every"],
        fps=ANIMATION["fps"],
    log:
        "logs/animation/{run}.log",
    benchmark:
        "benchmarks/animation/{run}.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/animation.py"


rule diag_overlap:
    output:
        report(
            multiext("results/figures/diag_overlap", ".png", ".pdf"),
            caption="../report/diag_overlap.rst",
            category="Diagnostics",
        ),
    input:
        overlap="results/aggregates/overlap.nc",
        src=package_sources(PLOT_SOURCES),
    log:
        "logs/figures/diag_overlap.log",
    benchmark:
        "benchmarks/figures/diag_overlap.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/diag_overlap.py"
