"""The imaging domain: the contract every domain keeps (hindsched.testing), what T and F do on
a failed insertion, recovery/mitigation/prevention being possible, and the command line."""

from __future__ import annotations

import json
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest
from hindsched import (
    FAILURE,
    SUCCESS,
    ConfigError,
    Outcome,
    Scenario,
    State,
    apply_action,
    check_schedule,
    determinize,
    get_plugin,
    make_action,
    random_scenarios,
    read_problem,
    registry,
    transitions,
)
from hindsched.testing import check_domain, check_run, expected_draw_failure, run_checked

from hindsched_imaging import ImagingDomain

HERE = Path(__file__).resolve().parent.parent
SMALL = {"assemblies": 2, "subassembly_tasks": 3, "external_tasks": 2, "insertions": 3, "scans": 1}


def domain(**options) -> ImagingDomain:
    return ImagingDomain({"seed": 7, **options})


def insertions(problem):
    return [t for t in problem.tasks if t.kind == "insertion"]


def failed(d, state, task, agent):
    """Start ``task`` alone on ``agent`` now and let it fail: the next state (T, then F)."""
    started = apply_action(state, make_action([(task, agent)]), check=False)
    (step,) = [
        tr for tr in transitions(started, d) if any(not e.outcome.nominal for e in tr.events)
    ]
    return step.state


# -- the contract ---------------------------------------------------------------------------------
@pytest.mark.parametrize("options", [SMALL, {}], ids=["small", "default"])
def test_the_domain_keeps_the_contract(options):
    assert check_domain(domain(**options), scenarios=2) == []


def test_it_is_registered_through_its_entry_point():
    info = registry()["domain"]["imaging"]
    assert info.cls is ImagingDomain
    assert info.source.startswith("hindsched-imaging ")


# -- the instances --------------------------------------------------------------------------------
def test_the_cell_has_robots_a_shared_mobile_agent_and_a_station():
    problem = domain().generate()
    kinds = Counter(a.kind for a in problem.agents)
    assert kinds == {"robot": 3, "mobile": 1, "station": 1}
    assert len(problem.tasks) == 52
    per_assembly = Counter(t.attrs["assembly"] for t in insertions(problem))
    assert per_assembly == {"A1": 4, "A2": 4}
    for t in insertions(problem):
        ((robot, p),) = t.failure.items()
        assert problem.agent(robot).kind == "robot" and 0.10 <= p <= 0.20
        assert t.durations["C1"] == int(t.durations[robot] * 1.5 + 0.5)  # slower, never fails
        assert t.failure_prob("C1") == 0.0 and t.attrs["imaging"] >= 10
    mobile_work = [t for t in problem.tasks if set(t.durations) == {"M1"}]
    assert Counter(t.kind for t in mobile_work) == {"test": 4, "scan": 4}


def test_the_same_seed_gives_the_same_problem_and_another_seed_another():
    assert domain().generate() == domain().generate()
    assert domain().generate() != domain(seed=8).generate()


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"failure_range": (0.3, 0.2)}, r"failure_range \[0.3, 0.2\] is empty"),
        ({"failure_range": (0.1, 1.2)}, r"failure_range\.1"),
        ({"insertions": 20, "scans": 5}, "fewer than 25 insertions and scans"),
        ({"station_factor": 0}, "station_factor"),
        ({"imaging_range": (5, 2)}, "imaging_range"),
        ({"colour": "red"}, "colour: unknown key"),
    ],
)
def test_bad_options_are_refused_in_one_line(options, message):
    with pytest.raises(ConfigError, match=message):
        ImagingDomain(options)


# -- T and F --------------------------------------------------------------------------------------
def test_an_insertion_fails_halfway_with_its_robot_and_never_at_the_station():
    d = domain(**SMALL)
    problem = d.generate()
    t = insertions(problem)[0]
    ((robot, p),) = t.failure.items()
    state = State.initial(problem)
    d_robot = t.durations[robot]
    assert d.outcomes(state, t.id, robot) == (
        Outcome(SUCCESS, 1.0 - p, d_robot),
        Outcome(FAILURE, p, int(d_robot / 2 + 0.5)),
    )
    assert d.outcomes(state, t.id, "C1") == (Outcome(SUCCESS, 1.0, t.durations["C1"]),)
    unlucky = Scenario(0, {t.id: p / 2})
    assert d.realize(state, t.id, robot, unlucky).label == FAILURE
    assert d.realize(state, t.id, "C1", unlucky).label == SUCCESS


def test_a_failure_adds_an_image_then_a_retry_and_the_robot_waits_for_the_image():
    d = domain(**SMALL)
    problem = d.generate()
    t = next(t for t in insertions(problem) if problem.predecessors[t.id] == ())
    ((robot, _),) = t.failure.items()
    after = failed(d, State.initial(problem), t.id, robot)
    grown = after.problem
    image, retry = grown.task(f"{t.id}/image"), grown.task(f"{t.id}/retry")
    assert image.kind == "imaging" and dict(image.durations) == {"M1": t.attrs["imaging"]}
    assert retry.kind == "retry" and dict(retry.durations) == {robot: t.durations[robot]}
    assert not retry.failure, "the image removed the slot uncertainty"
    assert (t.id, image.id) in grown.edges and (image.id, retry.id) in grown.edges
    for succ in problem.successors[t.id]:
        assert succ in grown.successors[retry.id]
    assert grown.releases == ((robot, image.id),)
    assert image.id in after.ready and robot not in after.idle_agents
    free = failed(domain(**SMALL, robot_waits=False), State.initial(problem), t.id, robot)
    assert free.problem.releases == ()


def test_retries_can_be_made_to_fail_and_then_nest():
    d = domain(**SMALL, retry_can_fail=True)
    problem = d.generate()
    t = insertions(problem)[0]
    ((robot, p),) = t.failure.items()
    grown = d.anticipate(State.initial(problem), {(t.id, robot)})
    assert grown.task(f"{t.id}/retry").failure == {robot: p}
    again = d.anticipate(State.initial(grown), {(f"{t.id}/retry", robot)})
    assert f"{t.id}/retry/image" in again.task_index


def test_mitigation_knows_the_failure_ahead_and_keeps_the_robot_down_from_its_attempt():
    d = domain(**SMALL)
    problem = d.generate()
    root = State.initial(problem)
    first = sorted(insertions(problem), key=lambda t: len(problem.predecessors[t.id]))[:2]
    assert problem.predecessors[first[0].id] == ()
    attempts = frozenset((t.id, next(iter(t.failure))) for t in first)
    anticipated = d.anticipate(root, attempts)
    assert len(anticipated.tasks) == len(problem.tasks) + 4
    assert set(anticipated.releases) == {(a, f"{t}/image", t) for t, a in attempts}
    sp = determinize(root, d, attempts)
    assert len(sp.blocks) == 2 and not sp.releases
    schedule = get_plugin("solver", "cpsat")({"time_limit_s": 2, "workers": 1}).solve(sp)
    assert schedule.has_solution and check_schedule(sp, schedule) == []
    # the failure happening later turns the foreseen triple into the pair
    t, robot = first[0].id, next(iter(first[0].failure))
    after = failed(d, State.initial(anticipated), t, robot)
    assert (robot, f"{t}/image") in after.problem.releases
    assert (robot, f"{t}/image", t) not in after.problem.releases
    assert len(after.problem.tasks) == len(anticipated.tasks)


def test_prevention_gives_the_insertion_to_the_station():
    d = domain(**SMALL)
    problem = d.generate()
    t = insertions(problem)[0]
    ((robot, _),) = t.failure.items()
    sp = determinize(State.initial(problem), d, forbidden={(t.id, robot)})
    schedule = get_plugin("solver", "cpsat")({"time_limit_s": 2, "workers": 1}).solve(sp)
    assert schedule.has_solution and check_schedule(sp, schedule) == []
    (a,) = [a for a in schedule.assignments if a.task == t.id]
    assert a.agent == "C1"


# -- execution ------------------------------------------------------------------------------------
def test_runs_fail_exactly_by_the_draws_and_recover():
    d = domain(**SMALL)
    problem = d.generate()
    failures = 0
    for scenario in (*random_scenarios(0, 6), *d.predefined_scenarios(problem)):
        result, errors = run_checked(problem, d, scenario)
        assert errors == []
        final = result.final_problem
        expected = set()
        for e in result.schedule:
            fails = expected_draw_failure(scenario, final.task(e.task), e.agent)
            assert (e.outcome == FAILURE) == fails, e
            if fails:
                expected |= {f"{e.task}/image", f"{e.task}/retry"}
        assert set(result.contingency_tasks) == expected
        failures += len(result.failures)
        if scenario.name == "none":
            assert result.failures == []
    assert failures > 0


def test_hindsight_optimization_runs_on_the_domain():
    d = domain(**SMALL)
    problem = d.generate()
    scenario = d.predefined_scenarios(problem)[3]
    ho = get_plugin("search", "ho")({"exploration_calls": 2, "exploitation_calls": 4})
    solver = get_plugin("solver", "cpsat")({"time_limit_s": 1, "workers": 1})
    result, errors = run_checked(problem, d, scenario, ho, solver)
    assert errors == [] and check_run(result, d) == []
    assert result.failures or result.schedule


# -- the command line -----------------------------------------------------------------------------
def cli(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "hindsched", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        check=False,
    )


def test_generated_problem_files_load_back_solve_check_and_run_under_the_domain(tmp_path):
    out = tmp_path / "im.yaml"
    r = cli("generate", "imaging", "--assemblies", "2", "--seed", "4", "-o", "scans=1",
            "--output", str(out))  # fmt: skip
    assert r.returncode == 0, r.stderr
    problem = read_problem(out)
    assert problem == ImagingDomain({"assemblies": 2, "seed": 4, "scans": 1}).generate()
    sched = tmp_path / "s.json"
    r = cli("solve", str(out), "--solver", "dispatch", "--output", str(sched))
    assert r.returncode == 0, r.stderr
    assert cli("check", str(out), str(sched)).returncode == 0
    config = tmp_path / "run.yaml"
    config.write_text(
        f"domain: {{name: imaging, assemblies: 2, seed: 4, scans: 1}}\nproblem: {out}\n"
        "solver: {name: dispatch}\nsearches: [{name: reactive}]\n"
        "simulation: {runs: 2, seed: 0}\nexecutor: {name: local}\n"
    )
    r = cli("plan", str(config))
    assert r.returncode == 0, r.stderr
    r = cli("simulate", str(config), "--output", str(tmp_path / "sim"))
    assert r.returncode == 0, r.stderr
    runs = [json.loads(x) for x in (tmp_path / "sim" / "runs.jsonl").read_text().splitlines()]
    assert len(runs) == 2 and all(x["makespan"] > 0 for x in runs)


def test_bad_domain_options_on_the_command_line_exit_2_in_one_line(tmp_path):
    r = cli("generate", "imaging", "-o", "insertions=30", "--output", str(tmp_path / "x.yaml"))
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not (tmp_path / "x.yaml").exists()


def test_the_study_config_is_valid_and_runs_one_case_quickly(tmp_path):
    r = cli("experiment", str(HERE / "configs" / "smoke.yaml"), "--output", str(tmp_path / "e"))
    assert r.returncode == 0, r.stderr
    summary = (tmp_path / "e" / "summary.md").read_text()
    assert "Room above reactive" in summary  # room accounting covers the plugin's domain
    bounds = [json.loads(x) for x in (tmp_path / "e" / "bounds.jsonl").read_text().splitlines()]
    runs = [json.loads(x) for x in (tmp_path / "e" / "runs.jsonl").read_text().splitlines()]
    assert len(bounds) == 2 and all(b["status"] == "ok" for b in bounds)
    for r in runs:  # no policy beats the clairvoyant bound of its scenario
        (b,) = [b for b in bounds if b["run"] == r["run"]]
        assert r["makespan"] >= b["bound"]


def test_assess_gives_the_room_of_the_imaging_cell(tmp_path):
    out = tmp_path / "assess.json"
    config = HERE / "configs" / "example.yaml"
    r = cli("assess", str(config), "--scenarios", "2", "--workers", "1", "--output", str(out))
    assert r.returncode == 0, r.stderr
    data = json.loads(out.read_text())
    assert data["scenarios"] == 2
    assert data["bound"]["mean"] <= data["reactive"]["mean"]
    assert data["failure_free"] <= data["bound"]["mean"]


def test_plan_answers_for_a_cell_where_an_insertion_has_failed(tmp_path):
    d = ImagingDomain({**SMALL, "seed": 1})
    problem = d.generate()
    t = next(t for t in insertions(problem) if problem.predecessors[t.id] == ())
    ((robot, _),) = t.failure.items()
    end = d.failure_duration(t.durations[robot])
    state = tmp_path / "now.yaml"
    state.write_text(
        f"time: {end}\ndone:\n  - {{task: {t.id}, agent: {robot}, start: 0, end: {end}, "
        "outcome: failure}\n"
    )
    config = tmp_path / "run.yaml"
    options = ", ".join(f"{k}: {v}" for k, v in {**SMALL, "seed": 1}.items())
    config.write_text(
        f"domain: {{name: imaging, {options}}}\nsolver: {{name: dispatch}}\n"
        "searches: [{name: reactive}]\n"
    )
    r = cli("plan", str(config), "--state", str(state))
    assert r.returncode == 0, r.stderr
    assert f"{t.id}/image" in r.stdout
    plan = json.loads(r.stdout)
    assert robot not in plan["idle_agents"], "the robot waits for the image"
    assert robot not in {a["agent"] for a in plan["searches"]["reactive"]["action"]}
