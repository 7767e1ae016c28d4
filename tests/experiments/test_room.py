"""Room accounting: bounds.jsonl beside the runs, the room and captured shares in summaries."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from hindsched.core.errors import InputError
from hindsched.experiments import executors
from hindsched.experiments.config import load_experiment
from hindsched.experiments.room import room_of
from hindsched.experiments.runner import run_experiment
from hindsched.experiments.summary import _room_markdown

from conftest import DATA, interrupt_when

CONFIG = DATA / "small-experiment.yaml"
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def lines(path: Path) -> list[dict]:
    return [json.loads(x) for x in path.read_text().splitlines() if x]


def settled(row: dict) -> dict:
    """A bound's record without its wall-clock time."""
    return {k: v for k, v in row.items() if k != "time_s"}


def config(tmp_path: Path, extra: str = "", case_extra: str = "") -> Path:
    path = tmp_path / "exp.yaml"
    text = CONFIG.read_text().replace("../../examples", str(EXAMPLES))
    text = text.replace("problem: " + str(EXAMPLES) + "/cell.yaml}", "problem: " + str(EXAMPLES)
                        + "/cell.yaml" + case_extra + "}", 1)  # fmt: skip
    path.write_text(text + extra)
    return path


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    out = tmp_path_factory.mktemp("room") / "full"
    run_experiment(load_experiment(CONFIG), out, quiet=True, figures=False)
    return out


def test_room_and_captured_share_by_hand():
    rows = [
        {"method": m, "run": i, "makespan": v}
        for m, vs in {
            "reactive": [100, 110, 90],
            "ho": [95, 100, 90],
            "mcts": [104, 112, 90],
        }.items()
        for i, v in enumerate(vs)
    ]
    bounds = [
        {"run": 0, "status": "ok", "bound": 90, "optimal": True, "failure_free": 80},
        {"run": 1, "status": "ok", "bound": 100, "optimal": True, "failure_free": 80},
        {"run": 2, "status": "ok", "bound": 90, "optimal": False, "failure_free": 80},
        {"run": 3, "status": "time_limit", "bound": None},
    ]
    r = room_of(rows, bounds, ["reactive", "ho", "mcts"])
    assert r["runs"] == 3 and r["time_limit_runs"] == [3] and r["bound_optimal"] == 2
    # reactive 100, bound 280 / 3; room (100 - 93.33) / 100
    assert r["bound"]["mean"] == pytest.approx(93.333, abs=1e-3)
    assert r["room"] == pytest.approx(0.0667, abs=1e-4)
    assert r["failure_free"] == 80
    # ho gains 5 + 10 + 0 of the room 10 + 10 + 0; mcts loses 4 + 2
    assert r["captured"]["ho"]["share"] == pytest.approx(0.75)
    assert r["captured"]["ho"]["diff_mean"] == 5.0
    assert r["captured"]["ho"]["diff_stderr"] == pytest.approx(5 / 3**0.5, abs=1e-3)
    assert r["captured"]["mcts"]["share"] == pytest.approx(-0.3)


@pytest.mark.parametrize("methods", [["reactive"], ["reactive", "ho", "mcts"]])
def test_the_room_table_has_as_many_cells_per_row_as_its_header(methods):
    """A room table with the baseline alone (a calibration run) or with methods: every
    row, the separator included, has the header's number of cells."""
    rows = [
        {"method": m, "run": i, "makespan": v}
        for m, vs in {"reactive": [100, 110], "ho": [95, 100], "mcts": [104, 112]}.items()
        if m in methods
        for i, v in enumerate(vs)
    ]
    bounds = [
        {"run": i, "status": "ok", "bound": 90, "optimal": True, "failure_free": 80}
        for i in range(2)
    ]
    summary = {"cases": {"c": {"room": room_of(rows, bounds, methods)}}}
    table = [x for x in _room_markdown(summary, methods) if x.startswith("|")]
    assert len(table) == 3  # header, separator, the case's row
    assert len({x.count("|") for x in table}) == 1
    assert table[0].count("|") == 6 + len(methods) - 1


def test_every_run_gets_a_bound_below_what_its_methods_executed(finished):
    bounds = lines(finished / "bounds.jsonl")
    runs = lines(finished / "runs.jsonl")
    assert sorted((b["case"], b["run"]) for b in bounds) == sorted(
        {(r["case"], r["run"]) for r in runs}
    )
    by = {(b["case"], b["run"]): b for b in bounds}
    for r in runs:
        b = by[(r["case"], r["run"])]
        assert b["status"] == "ok" and b["optimal"]
        assert b["failure_free"] <= b["bound"] <= r["makespan"]
    summary = json.loads((finished / "summary.json").read_text())
    room = summary["cases"]["cell"]["room"]
    assert room["runs"] == 3 and 0 <= room["room"] < 1
    assert "Room above reactive" in (finished / "summary.md").read_text()
    header = (finished / "summary.csv").read_text().splitlines()[0]
    assert "mean_bound" in header and "captured_share_pct" in header


def test_bounds_resume_after_an_interruption_and_summarise_the_same(
    finished, tmp_path, monkeypatch
):
    out = tmp_path / "resumed"
    real = executors.run
    seen: list[dict] = []

    def interrupted(specs, *args, **kwargs):
        for row in real(specs, *args, **kwargs):
            seen.append(row)
            yield row
            if sum(r.get("kind") == "bound" for r in seen) == 2:
                raise KeyboardInterrupt

    monkeypatch.setattr(executors, "run", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run_experiment(load_experiment(CONFIG), out, quiet=True, figures=False)
    assert len(lines(out / "bounds.jsonl")) == 2
    monkeypatch.setattr(executors, "run", real)
    redone: list[dict] = []

    def counted(specs, *args, **kwargs):
        redone.extend(specs)
        yield from real(specs, *args, **kwargs)

    monkeypatch.setattr(executors, "run", counted)
    # a half-written last bound (killed while writing) is cut and solved again
    with (out / "bounds.jsonl").open("a") as f:
        f.write('{"kind":"bound","case":"ce')
    run_experiment(load_experiment(CONFIG), out, resume=True, quiet=True, figures=False)
    bounds = lines(out / "bounds.jsonl")
    assert len(bounds) == 5 and len(redone) == 3  # the 3 bounds not stored, no run again
    assert sorted(map(settled, bounds), key=lambda b: (b["case"], b["run"])) == sorted(
        map(settled, lines(finished / "bounds.jsonl")), key=lambda b: (b["case"], b["run"])
    )
    assert (out / "summary.md").read_text() == (finished / "summary.md").read_text()
    assert (out / "summary.csv").read_text() == (finished / "summary.csv").read_text()


def test_a_bounds_file_is_not_overwritten_without_resume(finished, tmp_path):
    out = tmp_path / "again"
    out.mkdir()
    (out / "bounds.jsonl").write_text((finished / "bounds.jsonl").read_text())
    with pytest.raises(InputError, match="pass --resume"):
        run_experiment(load_experiment(CONFIG), out, quiet=True, figures=False)
    assert not (out / "runs.jsonl").exists()  # nothing written


def test_the_process_executor_gives_the_same_bounds(finished, tmp_path):
    out = tmp_path / "processes"
    exp = load_experiment(CONFIG)
    run_experiment(exp, out, executor="process", workers=2, quiet=True, figures=False)
    key = lambda b: (b["case"], b["run"])  # noqa: E731
    assert sorted(map(settled, lines(out / "bounds.jsonl")), key=key) == sorted(
        map(settled, lines(finished / "bounds.jsonl")), key=key
    )


def test_bound_false_turns_room_accounting_off_for_a_case(tmp_path):
    path = config(tmp_path, case_extra=", bound: false")
    out = tmp_path / "out"
    run_experiment(load_experiment(path, runs=1), out, quiet=True, figures=False)
    assert {b["case"] for b in lines(out / "bounds.jsonl")} == {"cell-fails-more"}
    summary = json.loads((out / "summary.json").read_text())
    assert "room" not in summary["cases"]["cell"] and "room" in summary["cases"]["cell-fails-more"]
    off = tmp_path / "off"
    run_experiment(load_experiment(path, {"bound": False}, runs=1), off, quiet=True, figures=False)
    assert not (off / "bounds.jsonl").exists()
    assert "Room above" not in (off / "summary.md").read_text()


def test_a_bound_over_its_time_limit_is_reported_not_waited_for(tmp_path):
    path = config(tmp_path, "bound_time_limit_s: 0.000001\n")
    out = tmp_path / "out"
    run_experiment(load_experiment(path, runs=2), out, quiet=True, figures=False)
    bounds = lines(out / "bounds.jsonl")
    assert len(bounds) == 4 and all(b["status"] == "time_limit" for b in bounds)
    md = (out / "summary.md").read_text()
    assert "exceeded bound_time_limit_s" in md
    summary = json.loads((out / "summary.json").read_text())
    assert summary["cases"]["cell"]["room"]["runs"] == 0
    # room settings change no run: the same runs resume under a longer limit
    longer = config(tmp_path, "bound_time_limit_s: 60\n")
    run_experiment(load_experiment(longer, runs=2), out, resume=True, quiet=True, figures=False)
    fresh = [b for b in lines(out / "bounds.jsonl") if b["status"] == "ok"]
    assert len(fresh) == 4


def test_the_paper_s_printed_improvements_are_shown_with_a_footnote(tmp_path):
    path = config(tmp_path)
    text = path.read_text().replace(
        "paper: {cell: {reactive: 100, ho: 90}}",
        "paper: {cell: {makespan: {reactive: 100, ho: 90}, improvement: {reactive: 13.4}}}",
    )
    path.write_text(text + "bound: false\n")
    out = tmp_path / "out"
    run_experiment(load_experiment(path, runs=1), out, quiet=True, figures=False)
    summary = json.loads((out / "summary.json").read_text())
    cell = summary["cases"]["cell"]
    assert cell["paper"] == {"reactive": 100, "ho": 90}
    assert cell["paper_improvement"] == {"reactive": 13.4}
    assert cell["paper_improvement_from_makespans"] == {"reactive": 10.0}
    md = (out / "summary.md").read_text()
    assert "(paper 13.4%[^1])" in md and "its own mean makespans give 10.0%" in md


@pytest.mark.parametrize("how", [signal.SIGINT, signal.SIGKILL])
def test_killing_the_command_while_bounding_then_resuming_loses_nothing(tmp_path, how):
    path = tmp_path / "many.yaml"
    path.write_text(
        "name: many\n"
        "solver: {name: cpsat, time_limit_s: 10, workers: 1, max_deterministic_time: 0.5}\n"
        f"cases: [{{label: cell, problem: {EXAMPLES / 'cell.yaml'}}}]\n"
        "searches: [{name: reactive}]\n"
        "runs: 30\n"
        "executor: {name: local}\n"
    )
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "hindsched", "experiment", str(path), "--output", str(out),
           "--no-figures"]  # fmt: skip
    bounds = out / "bounds.jsonl"

    def three_bounds() -> bool:
        return bounds.exists() and len(bounds.read_text().splitlines()) >= 3

    code, err = interrupt_when(cmd, three_bounds, how, wait_s=180)
    assert code == (130 if how == signal.SIGINT else -signal.SIGKILL), err
    kept = len(lines(bounds))
    assert 3 <= kept < 30 and len(lines(out / "runs.jsonl")) == 30
    done = subprocess.run([*cmd, "--resume"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    stored = lines(bounds)
    assert len(stored) == 30 and len({b["run"] for b in stored}) == 30
    assert json.loads((out / "summary.json").read_text())["cases"]["cell"]["room"]["runs"] == 30


def test_the_committed_runs_behind_the_docs_are_read_gzipped(tmp_path):
    """docs/data keeps runs.jsonl.gz; the store's reader (and so every benchmark script)
    reads it like the plain file, a results folder holding only the gzipped one too."""
    import gzip

    from hindsched.experiments.store import read_runs

    rows = [{"case": "26", "method": "reactive", "run": i, "makespan": 200 + i} for i in range(3)]
    text = "\n".join(json.dumps(r) for r in rows) + "\n"
    (tmp_path / "runs.jsonl.gz").write_bytes(gzip.compress(text.encode()))
    assert read_runs(tmp_path / "runs.jsonl.gz") == rows
    assert read_runs(tmp_path) == rows
