"""Prove that the mended tests can fail (issue 13): each mutant breaks the code a test
guards (a sign, a min/max, a removal bound, ...) in a scratch copy of src/ and runs that
test there; the mutant must be caught (the test fails).

Run: python tests/mutants/run_mutants.py [NAME ...]   (about a minute per mutant: each
copy compiles its own kernels). Prints one JSON line per mutant and exits 1 if any
survives. The list below is the table in docs/testing.md.
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# name: (file under src/proliferate, text, replacement, test node ids)
MUTANTS = {
    "ellipse root search stops a Halley step early": (
        "contacts/ellipse.py", "k * a * a * a <= 0.25 * tol", "k * a * a * a <= 1e6 * tol",
        ["tests/test_contacts_ellipse.py::test_counts_and_points_match_reference"]),
    "ellipse dip start's cubic correction on the wrong side": (
        "contacts/ellipse.py", "before = u0 / np.sqrt(1.0 - c) if c < 1.0 else u0",
        "before = u0 / np.sqrt(1.0 + c) if c > -1.0 else u0",
        ["tests/test_root_search.py::test_the_dip_start_from_the_cubic_taylor_model"]),
    "ellipse dip filter ignores the Hermite error": (
        "contacts/ellipse.py", "return low > bound", "return low > 0.0",
        ["tests/test_contacts_ellipse.py::test_counts_and_points_match_reference",
         "tests/test_root_search.py::test_the_hermite_bound_never_rules_out_a_real_dip"]),
    "rod torque sign on particle 2": (
        "contacts/forces.py", "    tau2 = -((cx - x2) * fy - (cy - y2) * fx)", "    tau2 = ((cx - x2) * fy - (cy - y2) * fx)",
        ["tests/test_contacts_rounded_rect.py::test_parallel_flat_sides_use_the_midpoint_of_the_overlap"]),
    "load centroid weighted to the wrong end": (
        "contacts/rounded_rect.py", "(wlo + 2.0 * whi) / (3.0 * (wlo + whi))", "(2.0 * wlo + whi) / (3.0 * (wlo + whi))",
        ["tests/test_contacts_rounded_rect.py::test_load_centroid_is_the_centroid_of_the_overlap_depth"]),
    "viscous flux takes the max": (
        "analysis/local_velocity.py", "return float(min(np.sqrt(v_par_sq / a_e)", "return float(max(np.sqrt(v_par_sq / a_e)",
        ["tests/test_analysis.py::test_viscous_flux_takes_the_smaller_rescaled_component"]),
    "touching-pair cell list too small": (
        "analysis/pairs.py", "point_grid(x, y, 2 * w.rb.max(), period_x)", "point_grid(x, y, 1.2 * w.rb.max(), period_x)",
        ["tests/test_analysis.py::test_touching_pairs_match_polygon_outlines"]),
    "chord force pulls instead of pushing": (
        "contacts/forces.py", "        Fx = -stiffness * chy\n        Fy = stiffness * chx",
        "        Fx = stiffness * chy\n        Fy = -stiffness * chx",
        ["tests/test_contacts_ellipse.py::test_chord_midpoint_and_direction"]),
    "reference evolved for half the window": (
        "speed_accuracy/integrators.py", "ref_rate, _steps, ref, msg = _measure(ref_cfg, st0, duration, band)",
        "ref_rate, _steps, ref, msg = _measure(ref_cfg, st0, 0.5 * duration, band)",
        ["tests/test_speed_accuracy.py::test_integrator_study_compares_against_the_reference_and_records_failures"]),
    "daughters placed at L/3": (
        "engine/dynamics.py", "        p.x[k] = p.x[i] - 0.25 * Li * cx", "        p.x[k] = p.x[i] - 0.33 * Li * cx",
        ["tests/test_engine_physics.py::test_division_places_daughters_inside_the_mother"]),
    "outlets remove half a unit late": (
        "domains/kernels.py", "return abs(y) <= size", "return abs(y) <= size + 0.5",
        ["tests/test_engine_physics.py::test_particles_leaving_the_domain_are_removed_at_that_step_and_never_return"]),
    "perimeter removes 10% late": (
        "domains/kernels.py", "return x * x + y * y <= size * size", "return x * x + y * y <= 1.21 * size * size",
        ["tests/test_engine_physics.py::test_particles_leaving_the_domain_are_removed_at_that_step_and_never_return",
         "tests/test_engine_physics.py::test_removal_counter_counts_each_removed_particle_once"]),
    "walls 100x softer": (
        "engine/dynamics.py", "        fx = -side * f\n", "        fx = -side * f * 0.01\n",
        ["tests/test_engine_physics.py::test_hard_walls_let_no_particle_through"]),
    "half the yy virial": (
        "engine/dynamics.py", "            syy[i] += out[q, 5] * f1\n", "            syy[i] += 0.5 * out[q, 5] * f1\n",
        ["tests/test_statistics.py::test_channel_stress_profile_is_the_force_balance_parabola"]),
    "channel order measured along x": (
        "analysis/order.py", "nematic_tensor(np.asarray(theta)[sel])[1, 1]", "nematic_tensor(np.asarray(theta)[sel])[0, 0]",
        ["tests/test_statistics.py::test_channel_order_has_the_papers_sign_at_the_extreme_aspects"]),
    "radial gradient divided by r, not r^2": (
        "analysis/flow.py", "(tau * r[ok] ** 2)", "(tau * r[ok])",
        ["tests/test_statistics.py::test_disk_statistics_match_the_formulas_written_out"]),
    "walled channel analysed as periodic": (
        "domains/channel.py", 'return None if self.cfg.get("channel_walls") else self.width', "return self.width",
        ["tests/test_statistics.py::test_walled_channel_is_analysed_with_walls"]),
    "no refined dip test": (
        "contacts/ellipse.py", "if not (sg * fe < -err) and abs(fe) <= err:", "if False:",
        ["tests/test_contacts_ellipse.py::test_a_small_ellipse_poking_out_of_a_large_one_is_found_in_either_order"]),
    "ellipse separating axes with a and b swapped": (
        "contacts/ellipse.py", "return np.sqrt(a * a * along * along + b * b * across * across)",
        "return np.sqrt(b * b * along * along + a * a * across * across)",
        ["tests/test_contacts_ellipse.py::test_the_separating_axis_shortcut_changes_no_result"]),
    "rkc keeps a step that moved too far": (
        "engine/chebyshev.py", "MOTION_FACTOR = 2.0 ", "MOTION_FACTOR = 1e300 ",
        ["tests/test_rkc.py::test_no_rod_is_flung_out_of_a_small_colony_at_a_fixed_step"]),
}


def run(name):
    path, old, new, tests = MUTANTS[name]
    with tempfile.TemporaryDirectory(prefix="mutant-") as tmp:
        shutil.copytree(os.path.join(ROOT, "src"), os.path.join(tmp, "src"),
                        ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
        target = os.path.join(tmp, "src", "proliferate", path)
        text = open(target).read()
        if text.count(old) != 1:
            return {"mutant": name, "error": f"text to mutate found {text.count(old)} times in {path}"}
        open(target, "w").write(text.replace(old, new))
        env = dict(os.environ, PYTHONPATH=os.path.join(tmp, "src"), NUMBA_CACHE_DIR=os.path.join(tmp, "cache"))
        r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", *tests],
                           cwd=ROOT, env=env, capture_output=True, text=True)
        imported = "mutant-" in subprocess.run(
            [sys.executable, "-c", "import proliferate; print(proliferate.__file__)"], cwd=ROOT, env=env,
            capture_output=True, text=True).stdout
        last = (r.stdout.strip().splitlines() or [""])[-1]
        return {"mutant": name, "file": path, "tests": tests, "caught": r.returncode == 1 and imported,
                "pytest": last}


def main(names):
    caught = True
    for name in names or MUTANTS:
        res = run(name)
        print(json.dumps(res), flush=True)
        caught &= bool(res.get("caught"))
    return 0 if caught else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
