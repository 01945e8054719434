"""Runs as a user makes them: determinism, resume after SIGKILL, clear failures, I/O."""

import filecmp
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from proliferate.config import ConfigError, validate
from proliferate.engine import SimulationError
from proliferate.engine.simulation import Run
from proliferate.io import ragged_to_frames, read_trajectory, write_trajectory
from proliferate.config import markdown_table

SMALL = dict(shape="rod", aspect=2.0, geometry="disk", disk_radius=7.0, t_end=3.0, seed=1)


def _cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "proliferate.cli", *args], capture_output=True, text=True, **kw)


@pytest.mark.parametrize("shape", ["rod", "ellipse"])
def test_same_seed_same_bytes_and_thread_count_does_not_matter(tmp_path, shape):
    """One thread runs the serial engine (engine.serial), two the parallel kernels: the
    same bytes either way."""
    import numba
    small = dict(SMALL, shape=shape)
    a, b, c = (str(tmp_path / f"{k}.nc") for k in "abc")
    Run(dict(small, threads=1), a).run()
    Run(dict(small, threads=1), b).run()
    Run(dict(small, threads=2), c).run()
    assert filecmp.cmp(a, b, shallow=False)
    assert filecmp.cmp(a, c, shallow=False)
    t = read_trajectory(a)
    assert t.complete and t.n_particles[-1] > 20 and len(t) == 31
    d = str(tmp_path / "d.nc")
    Run(dict(small, seed=2), d).run()
    assert not filecmp.cmp(a, d, shallow=False)
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("one core: both runs were serial, the parallel kernels were not compared")


def test_a_shorter_t_end_makes_the_first_frames_of_the_longer_run(tmp_path):
    """``t_end`` only says where to stop: the long-run studies (``--t-end 30``) and
    tests/bench/window_choice.py (runs cut at an earlier t_end) rely on a run's frames
    not depending on it."""
    short, long_ = (str(tmp_path / f"{k}.nc") for k in ("short", "long"))
    Run(dict(SMALL, t_end=1.5, threads=1), short).run()
    Run(dict(SMALL, t_end=3.0, threads=1), long_).run()
    a, b = read_trajectory(short), read_trajectory(long_)
    assert len(a) == 16 and len(b) == 31
    np.testing.assert_array_equal(a.time, b.time[:16])
    np.testing.assert_array_equal(a.frame_variables["steps"], b.frame_variables["steps"][:16])
    for fa, fb in zip(a.frames, b.frames):
        for name in ("id", "x", "y", "theta", "g", "growth_rate", "sxx", "syy", "sxy"):
            np.testing.assert_array_equal(fa[name], fb[name])


@pytest.mark.parametrize("threads", [1, 2])
def test_the_engine_runs_on_the_configured_threads_and_restores_the_callers(monkeypatch, threads):
    """``Engine`` honours the ``threads`` key itself (before session 15 only ``Run`` did,
    so scripts driving ``Engine`` with threads = 1 ran on every core)."""
    import numba

    from proliferate.engine import Engine, initial_state
    from proliferate.engine import engine as engine_module

    seen = []

    def recording(kernels, kernel):
        def record(*args):
            seen.append((kernels, numba.get_num_threads()))
            return kernel(*args)
        return record

    # one thread runs the serial twins (cached, engine.serial), more the parallel kernels
    for kernels in (engine_module.D, engine_module.serial):
        monkeypatch.setattr(kernels, "advance", recording(kernels, kernels.advance))
    cap = numba.config.NUMBA_NUM_THREADS
    other = 1 if min(threads, cap) != 1 else cap  # the caller's count, different where the machine allows
    numba.set_num_threads(other)
    try:
        eng = Engine(dict(SMALL, threads=threads))
        st = initial_state(eng.cfg)
        eng.advance(st, 0.05)
        expected = engine_module.serial if min(threads, cap) == 1 else engine_module.D
        assert seen and set(seen) == {(expected, min(threads, cap))}
        assert numba.get_num_threads() == other
    finally:
        numba.set_num_threads(cap)


def test_killed_run_resumes_to_the_identical_file(tmp_path):
    ref = str(tmp_path / "ref.nc")
    out = str(tmp_path / "out.nc")
    args = ["simulate", "--shape", "ellipse", "--aspect", "1.5", "--geometry", "disk", "--seed", "4",
            "--t-end", "3.5", "--out", out, "--set", "disk_radius=7", "--set", "checkpoint_interval=0"]
    p = subprocess.Popen([sys.executable, "-m", "proliferate.cli", "-q", *args])
    parts = out + ".parts"
    deadline = time.time() + 120
    while time.time() < deadline:
        if os.path.isdir(parts) and len([f for f in os.listdir(parts) if f.startswith("segment_")]) >= 3:
            break
        time.sleep(0.05)
    os.kill(p.pid, signal.SIGKILL)
    p.wait()
    assert not os.path.exists(out) and os.path.exists(os.path.join(parts, "checkpoint.npz"))
    r = _cli("-q", *args)
    assert r.returncode == 0, r.stderr
    ref_args = [a if a != out else ref for a in args]
    r = _cli("-q", *ref_args)
    assert r.returncode == 0, r.stderr
    assert filecmp.cmp(out, ref, shallow=False)
    assert not os.path.exists(parts)
    # an unchanged re-run has nothing to do
    r = _cli(*args)
    assert r.returncode == 0 and "nothing to do" in r.stderr


def test_a_signal_checkpoints_at_the_next_frame_and_the_run_resumes_identically(tmp_path, monkeypatch):
    """SIGTERM (a batch system's time limit) and SIGINT (Ctrl-C) lose nothing: with no
    periodic checkpoint at all, the run writes one at the frame after the signal and
    stops; run again, it resumes, and the file it finishes is byte-identical.  The
    signals are real (sent to this process at a chosen frame), the runs in-process."""
    from proliferate.engine import RunInterrupted

    plan = {}  # frame -> signal to send once it is reached
    progress = Run._progress

    def progress_then_signal(self, st, k, *rest):
        progress(self, st, k, *rest)
        if k in plan:
            os.kill(os.getpid(), plan.pop(k))

    monkeypatch.setattr(Run, "_progress", progress_then_signal)
    cfg = dict(SMALL, t_end=2.5, checkpoint_interval=1e9, progress_interval=0.0)
    out = str(tmp_path / "out.nc")
    handlers = [signal.getsignal(s) for s in (signal.SIGTERM, signal.SIGINT)]
    for sig, frame in ((signal.SIGTERM, 5), (signal.SIGINT, 12)):
        plan[frame] = sig
        with pytest.raises(RunInterrupted, match=f"interrupted by {signal.Signals(sig).name}.*same command resumes") as err:
            Run(dict(cfg), out).run()
        assert err.value.signum == sig and not os.path.exists(out)
        with np.load(os.path.join(out + ".parts", "checkpoint.npz")) as ck:
            assert int(ck["frame"]) == frame  # the frame the signal arrived in, not the last periodic one
        assert [signal.getsignal(s) for s in (signal.SIGTERM, signal.SIGINT)] == handlers  # put back
    Run(dict(cfg), out).run()
    ref = str(tmp_path / "ref.nc")
    Run(dict(cfg), ref).run()  # uninterrupted
    assert filecmp.cmp(out, ref, shallow=False)


def test_a_stopped_run_writes_its_checkpointed_frames_as_a_partial_trajectory(tmp_path, monkeypatch, capsys):
    """``simulate --partial-to`` (``Run.write_partial``): the frames up to the checkpoint,
    equal to an uninterrupted run's first frames, marked incomplete; the run itself is
    untouched and still resumes to the identical file; another config is refused."""
    from proliferate import cli
    from proliferate.engine import RunInterrupted

    progress = Run._progress

    def progress_then_stop(self, st, k, *rest):
        progress(self, st, k, *rest)
        if k == 9:
            os.kill(os.getpid(), signal.SIGTERM)

    cfg = dict(SMALL, t_end=2.5, checkpoint_interval=1e9, progress_interval=0.0)
    out, part, ref = (str(tmp_path / f"{k}.nc") for k in ("out", "part", "ref"))
    assert Run(dict(cfg), out).write_partial(part) == 0 and not os.path.exists(part)  # nothing yet
    monkeypatch.setattr(Run, "_progress", progress_then_stop)
    with pytest.raises(RunInterrupted):
        Run(dict(cfg), out).run()
    monkeypatch.setattr(Run, "_progress", progress)
    args = ["-q", "simulate", "--shape", "rod", "--aspect", "2", "--geometry", "disk", "--seed", "1", "--t-end", "2.5",
            "--set", "disk_radius=7", "--out", out]
    assert cli.main([*args, "--partial-to", part]) == 0
    assert "10 frames" in capsys.readouterr().err
    Run(dict(cfg), ref).run()
    got, want = read_trajectory(part), read_trajectory(ref)
    assert not got.complete and got.config == want.config and len(got) == 10
    np.testing.assert_array_equal(got.time, want.time[:10])
    for a, b in zip(got.frames, want.frames):
        for name in ("id", "x", "y", "theta", "g", "sxx"):
            np.testing.assert_array_equal(a[name], b[name])
    with pytest.raises(SimulationError, match="different configuration"):
        Run(dict(cfg, seed=2), out).write_partial(part)
    Run(dict(cfg), out).run()  # resumes
    assert filecmp.cmp(out, ref, shallow=False)


def test_the_cli_exits_with_128_plus_the_signal_when_interrupted(tmp_path, monkeypatch, capsys):
    from proliferate import cli
    from proliferate.engine import RunInterrupted

    def interrupted(cfg, out, restart=False):
        raise RunInterrupted("interrupted by SIGTERM at t = 1 (frame 10/25); checkpoint written", signal.SIGTERM)

    monkeypatch.setattr("proliferate.engine.simulate", interrupted)
    assert cli.main(["-q", "simulate", "--out", str(tmp_path / "o.nc")]) == 128 + signal.SIGTERM
    assert "interrupted by SIGTERM" in capsys.readouterr().err


def test_existing_output_of_another_config_is_refused(tmp_path):
    out = str(tmp_path / "y.nc")
    Run(dict(SMALL, t_end=0.3), out).run()
    with pytest.raises(SimulationError, match="different configuration"):
        Run(dict(SMALL, t_end=0.3, seed=5), out).run()
    Run(dict(SMALL, t_end=0.3, seed=5), out).run(restart=True)
    assert read_trajectory(out).config["seed"] == 5


def test_checkpoint_of_another_config_is_refused(tmp_path):
    out = str(tmp_path / "x.nc")
    run = Run(dict(SMALL, t_end=0.5), out)
    run.run()
    os.makedirs(out + ".parts")
    st = __import__("proliferate.engine", fromlist=["initial_state"]).initial_state(run.cfg)
    run._checkpoint(st, 0)
    other = Run(dict(SMALL, t_end=0.5, seed=9), out)
    with pytest.raises(SimulationError, match="different configuration"):
        other.run()


def test_soft_contacts_stop_with_a_clear_error_and_an_incomplete_file(tmp_path):
    out = str(tmp_path / "soft.nc")
    r = _cli("simulate", "--shape", "rod", "--aspect", "2", "--geometry", "disk", "--t-end", "4",
             "--out", out, "--set", "disk_radius=8", "--set", "rod_stiffness=5")
    assert r.returncode == 3
    assert "max_overlap" in r.stderr and "rod_stiffness" in r.stderr and "particle id" in r.stderr
    t = read_trajectory(out)
    assert not t.complete and "max_overlap" in t.attrs["error"]
    assert len(t) >= 1


def test_step_floor_and_particle_cap_stop_the_run(tmp_path):
    with pytest.raises(SimulationError, match="dt_min"):
        Run(dict(SMALL, dx_max=1e-9, dt_min=1e-5, dt_max=1e-3), str(tmp_path / "a.nc")).run()
    with pytest.raises(SimulationError, match="max_particles"):
        Run(dict(SMALL, max_particles=10), str(tmp_path / "b.nc")).run()
    assert not read_trajectory(str(tmp_path / "b.nc")).complete


def test_nonfinite_state_is_caught():
    from engine_helpers import advance, model_for, state
    from proliferate.engine import dynamics as D

    cfg, model, grid = model_for(dict(shape="rod", aspect=2.0, geometry="disk"))
    st = state([0.0, np.nan], [0.0, 0.5], [0.0, 0.0], [0.2, 0.2])
    status, *_ = advance(st, 0.1, model, grid)
    assert status == D.ERR_NONFINITE


@pytest.mark.parametrize("cfg,match", [
    (dict(shape="disk"), "'shape'.*allowed values: rod, ellipse"),
    (dict(geometry="box"), "'geometry'"),
    (dict(aspect=-1.0), "'aspect'.*out of range"),
    (dict(aspect="four"), "'aspect'.*expected a number"),
    (dict(seed=1.5), "'seed'.*integer"),
    (dict(channel_walls="maybe"), "'channel_walls'"),
    (dict(stiffness=3.0), "unknown config key.*stiffness"),
    (dict(dt_min=1.0, dt_max=0.1), "dt_min"),
])
def test_bad_config_names_the_key(cfg, match):
    with pytest.raises(ConfigError, match=match):
        validate(cfg)


def test_cli_rejects_bad_values_with_exit_code_2(tmp_path):
    r = _cli("simulate", "--shape", "rod", "--out", str(tmp_path / "x.nc"), "--set", "aspect=0")
    assert r.returncode == 2 and "'aspect'" in r.stderr
    r = _cli("simulate", "--out", str(tmp_path / "x.nc"), "--set", "nonsense=1")
    assert r.returncode == 2 and "unknown config key 'nonsense'" in r.stderr
    r = _cli("simulate", "--help")
    assert r.returncode == 0 and "rod_stiffness" in r.stdout and "dx_max" in r.stdout


def test_too_narrow_channel_is_refused():
    """A config error (exit 2 from the CLI, before the workflow starts any job)."""
    with pytest.raises(ConfigError, match="'channel_width': 6 is too narrow"):
        Run(dict(shape="rod", aspect=8.0, geometry="channel", channel_width=6.0), "unused.nc")


def test_ragged_round_trip(tmp_path):
    rng = np.random.default_rng(0)
    counts = np.array([3, 0, 5, 2])
    total = counts.sum()
    particles = {name: rng.normal(size=total).astype(np.float32) for name in
                 ("x", "y", "theta", "g", "length", "growth_rate", "sxx", "syy", "sxy")}
    particles["id"] = np.arange(total)
    path = str(tmp_path / "r.nc")
    write_trajectory(path, [0.0, 0.1, 0.2, 0.3], counts, particles, attrs={"config": "{}", "complete": True})
    t = read_trajectory(path)
    assert list(t.n_particles) == list(counts) and t.complete
    frames = ragged_to_frames(counts, particles)
    for a, b in zip(t.frames, frames):
        for k in particles:
            assert np.array_equal(a[k], b[k])
    assert len(t.frames[1]["x"]) == 0
    with pytest.raises(ValueError, match="counts sum"):
        ragged_to_frames([1, 2], {"x": np.zeros(4)})


def test_readme_lists_every_config_key_as_generated():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    with open(os.path.join(root, "README.md")) as fh:
        assert markdown_table() in fh.read(), "regenerate with: proliferate params --markdown"
