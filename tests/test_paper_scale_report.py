"""tests/bench/paper_scale.py: a segment's start is read from its own log lines, and the
report keeps a scene's runs apart (a fresh start begins a new run) instead of summing
two runs of the same scene into one."""

import importlib.util
import json
import os

spec = importlib.util.spec_from_file_location(
    "paper_scale", os.path.join(os.path.dirname(__file__), "bench", "paper_scale.py"))
paper_scale = importlib.util.module_from_spec(spec)
spec.loader.exec_module(paper_scale)


def _progress(t, n):
    return f"2026-12-24 18:27:46,768 proliferate INFO t = {t:.3f} / 22.000  N = {n}  frame 99/220  800 steps/s"


def test_a_segment_resumed_from_a_checkpoint_says_from_when():
    log = ["2026-12-24 21:28:59,710 proliferate INFO resuming /x/rod_channel_ad2_seed0.nc from checkpoint "
           "at t = 9.9 (frame 99, 2941 particles)", _progress(10.0, 2946)]
    assert paper_scale.resumed_from(log) == 9.9
    assert paper_scale.resumed_from([_progress(0.1, 5)]) == 0.0


def test_the_report_keeps_two_runs_of_a_scene_apart(tmp_path, capsys):
    def row(commit, wall, t, n, start=None):
        r = {"scene": "channel", "shape": "rod", "aspect": 2.0, "commit": commit, "wall": wall, "cpu": wall,
             "exit": 143, "threads": 1, "complete": False, "last_progress": _progress(t, n)}
        if start is not None:
            r["resumed_from"] = start
        return r
    rows = [row("aaa", 1000, 10.0, 2946),             # a row from before the key: its own run
            row("bbb", 900, 9.9, 2941, start=0.0),    # started again from scratch
            row("bbb", 500, 10.7, 2947, start=9.9)]   # ... and resumed
    with open(tmp_path / "segments.jsonl", "w") as fh:
        fh.writelines(json.dumps(r) + "\n" for r in rows)
    paper_scale.report(str(tmp_path))
    table = [line for line in capsys.readouterr().out.splitlines() if line.startswith("| rod")]
    assert len(table) == 2
    cells = [[c.strip() for c in line.strip("|").split("|")] for line in table]
    # from t, segments, commits, wall, reached t
    assert [(c[3], c[4], c[5], c[7], c[9]) for c in cells] == [
        ("", "1", "aaa", "1000", "10.000"), ("0", "2", "bbb", "1400", "10.700")]


def test_the_report_marks_sums_that_include_a_segment_rebuilt_from_its_log(tmp_path, capsys):
    """A segment killed with its session writes no row; the row rebuilt from its log says
    ``estimated``, and the run's wall and CPU sums say that they include it."""
    rows = [{"scene": "channel", "shape": "ellipse", "aspect": 2.0, "commit": "ccc", "wall": 100.0, "cpu": 190.0,
             "exit": 143, "threads": 2, "complete": False, "resumed_from": 0.0, "last_progress": _progress(1.0, 50)},
            {"scene": "channel", "shape": "ellipse", "aspect": 2.0, "commit": "ccc", "wall": 480.0, "cpu": 960.0,
             "exit": None, "threads": 2, "complete": False, "resumed_from": 1.0, "last_progress": _progress(1.2, 60),
             "estimated": "rebuilt from the log: CPU taken as 2 x wall"}]
    with open(tmp_path / "segments.jsonl", "w") as fh:
        fh.writelines(json.dumps(r) + "\n" for r in rows)
    paper_scale.report(str(tmp_path))
    line = [x for x in capsys.readouterr().out.splitlines() if x.startswith("| ellipse")][0]
    cells = [c.strip() for c in line.strip("|").split("|")]
    assert (cells[7], cells[8]) == ("580 (incl. 1 estimated)", "1150 (incl. 1 estimated)")
