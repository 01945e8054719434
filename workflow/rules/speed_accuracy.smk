# The speed/accuracy study (issue 6): `snakemake speed_accuracy`.


rule speed_accuracy:
    input:
        expand(f"{SA_DIR}/{{name}}.{{ext}}", name=SA_FIGURES, ext=("png", "pdf")),


rule sa_integrators:
    output:
        f"{SA_DIR}/integrators_{{shape}}.nc",
    input:
        src=package_sources(ENGINE_SOURCES + ("analysis", "speed_accuracy")),
        compiled="results/.kernels_compiled",
    params:
        study=lambda wc: SA["integrators"],
    threads: 1
    log:
        "logs/speed_accuracy/integrators_{shape}.log",
    benchmark:
        "benchmarks/speed_accuracy/integrators_{shape}.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/sa_integrators.py"


rule sa_contacts:
    output:
        f"{SA_DIR}/contacts.nc",
    input:
        src=package_sources(("contacts",)),
        oracles=sorted(glob.glob(os.path.join(workflow.basedir, "tests", "oracles", "*.py"))),
    params:
        study=SA["contacts"],
    threads: 1
    log:
        "logs/speed_accuracy/contacts.log",
    benchmark:
        "benchmarks/speed_accuracy/contacts.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/sa_contacts.py"


rule sa_scaling:
    output:
        f"{SA_DIR}/scaling.nc",
    input:
        src=package_sources(ENGINE_SOURCES + ("bench.py", "speed_accuracy")),
        compiled="results/.kernels_compiled",
    params:
        study=SA["scaling"],
    threads: workflow.cores
    log:
        "logs/speed_accuracy/scaling.log",
    benchmark:
        "benchmarks/speed_accuracy/scaling.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/sa_scaling.py"


rule sa_scene_simulate:
    output:
        f"{SA_DIR}/scene/runs/{{shape}}_{{geometry}}{{size}}.nc",
    input:
        src=package_sources(ENGINE_SOURCES),
        compiled="results/.kernels_compiled",
    params:
        cfg=sa_scene_config,
    threads: 1
    log:
        "logs/speed_accuracy/scene_{shape}_{geometry}{size}.log",
    benchmark:
        "benchmarks/speed_accuracy/scene_{shape}_{geometry}{size}.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/simulate.py"


rule sa_scene_statistics:
    output:
        f"{SA_DIR}/scene/stats/{{shape}}_{{geometry}}{{size}}.nc",
    input:
        traj=f"{SA_DIR}/scene/runs/{{shape}}_{{geometry}}{{size}}.nc",
        src=package_sources(ANALYSIS_SOURCES + ("speed_accuracy",)),
    params:
        study=SA["scene"],
    log:
        "logs/speed_accuracy/scene_stats_{shape}_{geometry}{size}.log",
    benchmark:
        "benchmarks/speed_accuracy/scene_stats_{shape}_{geometry}{size}.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/sa_scene_statistics.py"


rule sa_scene:
    output:
        f"{SA_DIR}/scene.nc",
    input:
        stats=sa_scene_runs(),
        src=package_sources(("speed_accuracy",)),
    log:
        "logs/speed_accuracy/scene.log",
    benchmark:
        "benchmarks/speed_accuracy/scene.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/sa_aggregate_scene.py"


rule sa_figures:
    output:
        report(multiext(f"{SA_DIR}/integrators", ".png", ".pdf"), caption="../report/sa_integrators.rst", category="Speed and accuracy"),
        report(multiext(f"{SA_DIR}/stiffness", ".png", ".pdf"), caption="../report/sa_stiffness.rst", category="Speed and accuracy"),
        report(multiext(f"{SA_DIR}/contacts", ".png", ".pdf"), caption="../report/sa_contacts.rst", category="Speed and accuracy"),
        report(multiext(f"{SA_DIR}/scaling", ".png", ".pdf"), caption="../report/sa_scaling.rst", category="Speed and accuracy"),
        report(multiext(f"{SA_DIR}/scene", ".png", ".pdf"), caption="../report/sa_scene.rst", category="Speed and accuracy"),
    input:
        integrators=expand(f"{SA_DIR}/integrators_{{shape}}.nc", shape=list(SA["integrators"]["shapes"])),
        contacts=f"{SA_DIR}/contacts.nc",
        scaling=f"{SA_DIR}/scaling.nc",
        scene=f"{SA_DIR}/scene.nc",
        src=package_sources(PLOT_SOURCES + ("speed_accuracy",)),
    log:
        "logs/speed_accuracy/figures.log",
    benchmark:
        "benchmarks/speed_accuracy/figures.tsv"
    conda:
        "../envs/proliferate.yaml"
    script:
        "../scripts/sa_figures.py"
