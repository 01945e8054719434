"""The speed/accuracy study (issue 6): each module runs one study and returns an
xarray Dataset; ``plots`` charts them. The workflow target ``speed_accuracy`` runs them
all into ``results/speed_accuracy/``.

- ``integrators``: time stepping (fixed, adaptive, Euler, Heun, Runge-Kutta-Chebyshev, linearly implicit Euler) and stiffness, as error
  against wall time per simulated lifetime on one shared colony state;
- ``tests/oracles/solver_study.py`` (with the oracles it judges by): ellipse intersection solvers, failure rate per adversarial category
  against time per pair;
- ``scaling``: cost per particle-step against N (neighbour search and forces);
- ``scene``: how each figure's quantities depend on domain size and run length.
"""

# Defaults of the workflow's `speed_accuracy` config section (each study's keys can be
# overridden one by one; see README "Speed and accuracy").
DEFAULTS = {
    "integrators": {
        "shapes": {"rod": 2.0, "ellipse": 2.0},  # shape: a_d of the study's colony
        "channel_width": 12.0, "channel_length": 16.0, "seed": 0,
        "t_start": 5.0,      # grow the colony to this time (reference stepping) ...
        "duration": 0.5,     # ... then evolve it this long with every method
        "band": 3.0,         # centre band of the observables
        "dt_max": 0.02,      # loose cap, so dx_max alone sets the adaptive step
        "dx_max": [0.02, 0.01, 0.005, 0.0025],
        "dt_fixed": [2.5e-4, 5e-5, 2.5e-5, 1.25e-5],
        "rkc_dt_fixed": [5e-3, 2e-3, 1e-3, 5e-4],  # Runge-Kutta-Chebyshev, fixed steps
        "linear_implicit_step_error": [1e-2, 3e-3, 1e-3],  # linearly implicit Euler, adaptive
        "reference_dx_max": 0.0005,  # Heun, adaptive
        "stiffness_factors": [0.25, 0.5, 1.0, 2.0, 4.0],
    },
    "contacts": {"cases": 40, "seed": 11},
    "scaling": {"sizes": [1000, 3000, 10000, 30000, 100000], "a_d": 4.0},
    "scene": {"shapes": {"rod": 4.0, "ellipse": 4.0}, "widths": [10.0, 15.0, 20.0], "disk_radii": [10.0, 15.0, 20.0],
              "t_end": 14.0, "window_ends": [8.0, 11.0, 14.0], "span": 3.0, "band": 3.0},
}


def settings(config_section):
    """DEFAULTS updated key by key from the config's ``speed_accuracy`` section; an
    unknown study or key is refused by name."""
    out = {study: dict(keys) for study, keys in DEFAULTS.items()}
    for study, keys in (config_section or {}).items():
        if study not in out:
            raise ValueError(f"config 'speed_accuracy': unknown study '{study}'; allowed: {', '.join(out)}")
        for key, value in (keys or {}).items():
            if key not in out[study]:
                raise ValueError(f"config 'speed_accuracy.{study}': unknown key '{key}'; allowed: {', '.join(out[study])}")
            out[study][key] = value
    return out
