"""``hindsched compare``: runs of several outputs paired by scenario, checked, tabulated."""

from __future__ import annotations

import gzip
import json
import math
from pathlib import Path

import pytest

from hindsched.cli import main
from hindsched.core.errors import InputError
from hindsched.experiments.compare import compare, markdown, pool
from hindsched.experiments.config import load_experiment
from hindsched.experiments.runner import run_experiment

from conftest import DATA

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _run(method: str, seed: int, makespan: int, fails: int = 0, problem: str = "p0") -> dict:
    return {
        "case": "c",
        "method": method,
        "seed": seed,
        "run": seed,
        "problem": problem,
        "makespan": makespan,
        "n_failures": fails,
        "planning_time_median_s": 0.1 * (seed + 1),
        "planning_time_max_s": 1.0 * (seed + 1),
    }


def _bound(seed: int, bound: int, optimal: bool = True, problem: str = "p0") -> dict:
    return {
        "kind": "bound",
        "case": "c",
        "run": seed,
        "seed": seed,
        "problem": problem,
        "status": "ok",
        "bound": bound,
        "makespan": bound + (0 if optimal else 7),
        "optimal": optimal,
    }


def _write(directory: Path, name: str, rows: list[dict], gz: bool = False) -> Path:
    directory.mkdir(parents=True, exist_ok=True)
    text = "".join(json.dumps(r) + "\n" for r in rows)
    if gz:
        with gzip.open(directory / f"{name}.gz", "wt", encoding="utf-8") as f:
            f.write(text)
    else:
        (directory / name).write_text(text)
    return directory


REACTIVE = [100, 120, 110, 130]
HO = [90, 125, 100, 120]
FAILS = [1, 0, 2, 3]


@pytest.fixture
def chunks(tmp_path):
    """One study in two chunks (seeds 0-1, 2-3), the bounds in a third directory."""

    def runs(seeds):
        return [
            _run(m, i, v[i], FAILS[i])
            for m, v in (("reactive", REACTIVE), ("ho", HO))
            for i in seeds
        ]

    a = _write(tmp_path / "a", "runs.jsonl", runs((0, 1)))
    b = _write(tmp_path / "b", "runs.jsonl", runs((2, 3)), gz=True)
    bounds = [_bound(0, 80), _bound(1, 100), _bound(2, 95, optimal=False)]
    c = _write(tmp_path / "c", "bounds.jsonl", [*bounds, {**_bound(3, 0), "status": "time_limit"}])
    return [a, b, c]


def test_pooled_chunks_give_the_paired_figures_worked_out_by_hand(chunks):
    (row,) = compare(pool(chunks))
    # reactive - ho: 10, -5, 10, 10
    assert (row.runs, row.mean, row.diff_mean) == (4, 108.75, 6.25)
    assert row.diff_stderr == pytest.approx(7.5 / 2)  # sd of (10, -5, 10, 10) is 7.5
    assert (row.better, row.same, row.worse) == (3, 0, 1)
    assert row.p == pytest.approx(0.1942, abs=1e-4)  # t = 6.25 / 3.75 on 3 d.f., two-sided
    # proven bounds of seeds 0 and 1 only: excess 20 + 20, gain 10 - 5
    assert row.bounded == 2 and row.captured == pytest.approx(5 / 40)
    # its interval: residuals of gain - share * excess are 10 - 2.5 and -5 - 2.5, whose sd is
    # 7.5 * sqrt(2); over sqrt(2) runs and the mean excess 20: a standard error of 0.375
    lo, hi = row.captured_ci95
    assert (lo, hi) == (pytest.approx(0.125 - 1.96 * 0.375), pytest.approx(0.125 + 1.96 * 0.375))
    assert row.room == pytest.approx(40 / 2 / 110)
    # ho's own gap on those runs: (90 - 80) + (125 - 100) over 90 + 125
    assert row.gap == pytest.approx(35 / 215)
    assert row.failures == 1.5  # ho failed 1, 0, 2 and 3 times
    assert (row.decision_s_median, row.decision_s_max) == (pytest.approx(0.25), 4.0)
    # the unproven bound of seed 2 at its lower bound (95) or its best schedule (102)
    (lower,) = compare(pool(chunks, "lower"))
    assert lower.bounded == 3 and lower.captured == pytest.approx(15 / 55)
    assert lower.gap == pytest.approx((35 + 5) / 315)
    (best,) = compare(pool(chunks, "best"))
    assert best.captured == pytest.approx(15 / 48)


def test_rows_split_by_the_baselines_failures_and_by_instance(chunks):
    rows = compare(pool(chunks), by="failures")
    assert [(r.group, r.runs, r.diff_mean) for r in rows] == [
        ("0 failure(s) of the baseline", 1, -5.0),
        ("1 failure(s) of the baseline", 1, 10.0),
        ("2 failure(s) of the baseline", 1, 10.0),
        ("3+ failures of the baseline", 1, 10.0),
    ]
    (only,) = compare(pool(chunks), by="instance")
    assert only.group == "p0" and only.runs == 4
    text = markdown(rows)
    assert text.count("\n") == 2 + len(rows)
    assert all(line.count("|") == 16 for line in text.splitlines())


def test_the_p_value_over_instances_takes_each_problems_mean_as_one_observation(tmp_path):
    # seeds 0 and 2 on problem p0, 1 and 3 on p1 (instance = seed mod 2)
    runs = [
        _run(m, i, v[i], FAILS[i], problem=f"p{i % 2}")
        for m, v in (("reactive", REACTIVE), ("ho", HO))
        for i in range(4)
    ]
    (row,) = compare(pool([_write(tmp_path / "two", "runs.jsonl", runs)]))
    # reactive - ho: 10, -5, 10, 10; p0's mean 10, p1's 2.5: t = 6.25 / 3.75 on 1 d.f.,
    # whose two-sided p-value is 1 - (2 / pi) atan(t) (Student's t with 1 d.f. is Cauchy)
    assert row.instances == 2
    assert row.instance_p == pytest.approx(1 - 2 / math.pi * math.atan(6.25 / 3.75))
    assert f"| {row.instance_p:.2g} (2) |" in markdown([row])
    (one,) = compare(pool([_write(tmp_path / "one", "runs.jsonl", runs[:1] + runs[4:5])]))
    assert (one.instances, one.instance_p) == (1, None)  # one problem: nothing to test
    assert "| nan (1) |" in markdown([one])


def test_times_over_every_decision_when_every_run_recorded_them(chunks, tmp_path):
    (row,) = compare(pool(chunks))
    assert row.decision_s_every_p95 is None  # runs with their median and maximum only
    times = {0: [0.0, 1.0], 1: [2.0], 2: [3.0, 4.0, 5.0], 3: [0.5]}
    runs = [
        {**_run(m, i, v[i], FAILS[i]), "planning_times_s": times[i] if m == "ho" else [0.0]}
        for m, v in (("reactive", REACTIVE), ("ho", HO))
        for i in range(4)
    ]
    (row,) = compare(pool([_write(tmp_path / "timed", "runs.jsonl", runs)]))
    # ho's 7 decisions, sorted 0, 0.5, 1, 2, 3, 4, 5: median 2; p95 at rank 5.7: 4 + 0.7
    assert row.decision_s_every_median == 2.0
    assert row.decision_s_every_p95 == pytest.approx(4.7)
    assert "| 2.00, 4.70 |" in markdown([row])
    bad = _write(tmp_path / "bad", "runs.jsonl", [{**runs[0], "planning_times_s": ["x"]}])
    with pytest.raises(InputError, match="'planning_times_s' is not a list of numbers"):
        pool([bad])


def test_a_run_recorded_twice_must_have_one_makespan(chunks, tmp_path):
    again = _write(tmp_path / "again", "runs.jsonl", [_run("reactive", 1, 120)])
    assert compare(pool([*chunks, again]))[0].runs == 4  # the same run: pooled once
    other = _write(tmp_path / "other", "runs.jsonl", [_run("reactive", 1, 121)])
    with pytest.raises(InputError, match="seed 1: makespans differ"):
        pool([*chunks, other])


def test_pick_pools_some_methods_of_a_directory_that_reused_a_label(chunks, tmp_path, capsys):
    """Another experiment's "ho" had other options: only its lookahead runs are pooled."""
    other = [_run("ho", 1, 300), _run("lookahead", 0, 95), _run("lookahead", 1, 118)]
    d = _write(tmp_path / "other", "runs.jsonl", other)
    with pytest.raises(InputError, match="ho seed 1: makespans differ"):
        pool([*chunks, d])
    rows = compare(pool([*chunks, d], methods={d: ["lookahead"]}))
    assert [(r.method, r.runs, r.diff_mean) for r in rows] == [
        ("ho", 4, 6.25),
        ("lookahead", 2, 3.5),
    ]
    assert main(["compare", *map(str, chunks), "--pick", f"{d}:lookahead,nothing"]) == 0
    assert "| c | lookahead | 2 |" in capsys.readouterr().out
    for bad in (f"{d}", f"{d}:", ":ho"):
        assert main(["compare", *map(str, chunks), "--pick", bad]) == 2
        assert "expected DIR:METHOD" in capsys.readouterr().err
    assert main(["compare"]) == 2
    assert "at least one DIR" in capsys.readouterr().err


def test_pick_with_a_label_pairs_an_older_commits_runs_with_todays(chunks, tmp_path, capsys):
    """ho=ho-old: the same label from other code, pooled under another one and paired
    with today's ho on the same scenarios (seed by seed, whatever the run index)."""
    older = [_run("ho", 0, 95), _run("ho", 1, 125), _run("ho", 3, 110)]
    d = _write(tmp_path / "older", "runs.jsonl", [{**r, "run": 9} for r in older])
    rows = compare(pool([*chunks, d], methods={d: {"ho": "ho-old"}}), baseline="ho")
    # ho - ho-old on seeds 0, 1, 3: (90 - 95, 125 - 125, 120 - 110); reactive on all four
    old = next(r for r in rows if r.method == "ho-old")
    assert (old.runs, old.diff_mean) == (3, pytest.approx((-5 + 0 + 10) / 3))
    assert {r.method for r in rows} == {"ho-old", "reactive"}
    assert main(["compare", *map(str, chunks), "--pick", f"{d}:ho=ho-old", "--baseline", "ho"]) == 0
    assert "| c | ho-old | 3 |" in capsys.readouterr().out
    with pytest.raises(
        InputError, match="reactive seed 0: makespans differ"
    ):  # a label still pairs
        pool([*chunks, d], methods={d: {"ho": "reactive"}})
    assert main(["compare", *map(str, chunks), "--pick", f"{d}:ho="]) == 2
    assert "expected DIR:METHOD[=LABEL]" in capsys.readouterr().err


def test_runs_of_another_problem_under_a_seed_are_refused(chunks, tmp_path):
    shifted = _write(tmp_path / "s", "runs.jsonl", [_run("mcts", 2, 99, problem="p1")])
    with pytest.raises(InputError, match="seed 2: runs or bounds of p1 and of p0"):
        pool([*chunks, shifted])


def test_a_study_in_two_chunks_compares_as_in_one_piece(tmp_path):
    """A real experiment: chunk seeds 5-6 and 7 pool to the runs of seeds 5-7 in one go,
    and the captured share agrees with the experiment's own room accounting."""
    text = (DATA / "small-experiment.yaml").read_text().replace("../../examples", str(EXAMPLES))
    text = text.replace(
        "\n  - {label: cell-fails-more, problem: " + str(EXAMPLES) + "/cell.yaml, runs: 2}", ""
    )
    outs = {}
    for name, seed, runs in (("whole", 5, 3), ("first", 5, 2), ("second", 7, 1)):
        path = tmp_path / f"{name}.yaml"
        path.write_text(text.replace("runs: 3\nseed: 5", f"runs: {runs}\nseed: {seed}"))
        outs[name] = tmp_path / name
        run_experiment(load_experiment(path), outs[name], quiet=True, figures=False)
    whole = compare(pool([outs["whole"]]))
    pooled = compare(pool([outs["first"], outs["second"]]))
    key = [(r.method, r.runs, r.mean, r.diff_mean, r.bounded, r.captured) for r in whole]
    assert key == [(r.method, r.runs, r.mean, r.diff_mean, r.bounded, r.captured) for r in pooled]
    assert whole[0].runs == 3 and whole[0].bounded == 3
    summary = json.loads((outs["whole"] / "summary.json").read_text())
    share = summary["cases"]["cell"]["room"]["captured"]["ho"]["share"]
    assert whole[0].captured == pytest.approx(share, abs=1e-4)


def test_the_command_prints_markdown_or_json_and_writes_output(chunks, tmp_path, capsys):
    assert main(["compare", *map(str, chunks), "--by", "failures"]) == 0
    assert capsys.readouterr().out.count("| c | ho [") == 4
    out = tmp_path / "t.json"
    assert main(["compare", *map(str, chunks), "--json", "--output", str(out)]) == 0
    (row,) = json.loads(out.read_text())
    assert row["captured"] == pytest.approx(0.125) and row["method"] == "ho"


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda t: t / "missing", "not a directory"),
        (lambda t: _write(t / "empty", "other.txt", []), "no runs.jsonl or bounds.jsonl"),
        (
            lambda t: _write(t / "junk", "runs.jsonl", [{"x": 1}, {"y": 2}]),
            "a record without 'seed'",
        ),
        (
            lambda t: _write(
                t / "nocase",
                "runs.jsonl",
                [{k: v for k, v in _run("ho", 0, 9).items() if k != "case"}],
            ),
            "a record without 'case'",
        ),
        (
            lambda t: _write(t / "only-ho", "runs.jsonl", [_run("ho", 0, 90)]),
            "no runs of the baseline",
        ),
        (
            lambda t: _write(t / "text", "runs.jsonl", [{**_run("ho", 0, 90), "makespan": "90"}]),
            "a record's 'makespan' is '90', not a number",
        ),
        (lambda t: _write(t / "list", "runs.jsonl", [[1, 2]]), "a record without 'seed'"),
        (
            lambda t: _write(t / "b", "bounds.jsonl", [{**_bound(0, 80), "seed": None}]),
            "a record's 'seed' is None, not a number",
        ),
    ],
)
def test_bad_input_is_one_line_and_status_2_with_nothing_written(tmp_path, capsys, make, message):
    directory = make(tmp_path)
    out = tmp_path / "table.md"
    assert main(["compare", str(directory), "--output", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and not out.exists()


def test_a_corrupt_middle_line_is_refused_and_a_half_written_last_line_skipped(tmp_path):
    d = tmp_path / "d"
    _write(d, "runs.jsonl", [_run("reactive", 0, 100), _run("ho", 0, 90)])
    (d / "runs.jsonl").write_text((d / "runs.jsonl").read_text() + '{"case": "c", "meth')
    assert compare(pool([d]))[0].runs == 1  # a killed run's last line
    lines = (d / "runs.jsonl").read_text().splitlines()
    (d / "runs.jsonl").write_text("\n".join([lines[0], "not json", lines[1]]) + "\n")
    with pytest.raises(InputError, match=r"runs.jsonl:2: not a JSON line"):
        pool([d])
