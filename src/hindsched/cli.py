"""The ``hindsched`` command line.

Every user mistake ends as one line on stderr and exit status 2; a schedule that
fails ``check`` exits 1.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NoReturn

from hindsched.core.errors import HindschedError, InputError
from hindsched.core.model import Problem
from hindsched.core.plugins import KINDS, get_plugin, registry
from hindsched.core.problem_file import read_problem, write_atomic
from hindsched.core.schedule import Schedule, check_schedule
from hindsched.core.scheduling import determinize
from hindsched.core.solver import Solver
from hindsched.core.state import State

__all__ = ["load_instance", "main"]


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    return value


def _count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {text}")
    return value


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text}")
    return value


def load_instance(path: str | Path) -> Problem:
    """A problem from a ``.fjs`` file or a problem file (``.yaml``, ``.yml``, ``.json``)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".fjs":
        from hindsched.domains.fjs import read_fjs

        return read_fjs(path)
    if suffix in (".yaml", ".yml", ".json"):
        return read_problem(path)
    raise InputError(f"{path}: unknown instance format (expected .fjs, .yaml, .yml or .json)")


def make_solver(name: str, **overrides: Any) -> Solver:
    """A solver plugin by name, with CLI overrides mapped onto its options."""
    cls = get_plugin("solver", name)
    cls.ensure_available()
    fields = cls.Options.model_fields
    options: dict[str, Any] = {}
    for key, value in overrides.items():
        if value is None:
            continue
        if key == "workers" and "workers" not in fields and "threads" in fields:
            key = "threads"
        if key not in fields:
            raise InputError(f"solver {name} has no option {key}")
        options[key] = value
    solver: Solver = cls(options)
    return solver


def _emit(text: str, output: str | None) -> None:
    if output:
        write_atomic(output, text)
    else:
        sys.stdout.write(text)


def cmd_solve(args: argparse.Namespace) -> int:
    problem = load_instance(args.instance)
    solver = make_solver(
        args.solver, time_limit_s=args.time_limit, workers=args.workers, seed=args.seed
    )
    schedule = solver.solve(determinize(State.initial(problem)))
    data = {"problem": problem.name, **schedule.to_json()}
    _emit(json.dumps(data, indent=2) + "\n", args.output)
    return 0


def cmd_check(args: argparse.Namespace) -> int:
    problem = load_instance(args.instance)
    schedule = Schedule.load(args.schedule)
    errors = check_schedule(determinize(State.initial(problem)), schedule)
    if not schedule.has_solution:
        print(f"{args.schedule}: status {schedule.status}: no schedule to check")
        return 1
    if errors:
        print(f"{args.schedule}: invalid, {len(errors)} violation(s):")
        for e in errors:
            print(f"  {e}")
        return 1
    print(
        f"{args.schedule}: valid, makespan {schedule.makespan}, {len(schedule.assignments)} tasks"
    )
    return 0


def cmd_plugins(args: argparse.Namespace) -> int:
    rows = [info.to_json() for kind in KINDS for info in registry()[kind].values()]
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    width = max((len(r["name"]) for r in rows), default=4)
    for r in rows:
        print(f"{r['kind']:<7} {r['name']:<{width}}  {r['source']:<24} {r['summary']}")
    return 0


def cmd_plan(args: argparse.Namespace) -> int:
    from hindsched import runs

    setup = runs.prepare(args.config, load_instance)
    state = runs.initial_state(setup, args.state)
    out: dict[str, Any] = {
        "problem": setup.problem.name,
        "time": state.time,
        "idle_agents": list(state.idle_agents),
        "searches": {},
    }
    for label in setup.searches:
        search = setup.search(label)
        try:
            out["searches"][label] = runs.decision_json(
                search.decide(state, setup.domain, setup.solver)
            )
        finally:
            runs.close([search])
    _emit(json.dumps(out, indent=2) + "\n", args.output)
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    from hindsched import runs
    from hindsched.core.simulator import simulate

    setup = runs.prepare(args.config, load_instance)
    if not setup.searches:
        raise InputError(f"{args.config}: name at least one search under 'searches'")
    sim = setup.config.config.simulation
    n_runs = args.runs or sim.runs
    seed = sim.seed if args.seed is None else args.seed
    scenarios = runs.scenarios(setup, n_runs, seed)
    out = Path(args.output)
    path = out / "runs.jsonl"
    if path.exists() and not args.force:
        raise InputError(f"{path} exists: choose another --output or pass --force")
    try:
        out.mkdir(parents=True, exist_ok=True)
        fh = path.open("w", encoding="utf-8")
    except OSError as err:
        raise InputError(f"{out}: cannot write: {err.strerror or err}") from None
    rows = []
    with fh:
        for label in setup.searches:
            search = setup.search(label)
            try:
                for i, scenario in enumerate(scenarios):
                    result = simulate(setup.problem, setup.domain, search, setup.solver, scenario)
                    row = runs.record(setup, label, i, scenario, result)
                    runs.write_json_line(fh, row)
                    rows.append(row)
                    if not args.quiet:
                        print(
                            f"{label} run {i}: makespan {result.makespan}, "
                            f"{len(result.failures)} failure(s), {result.decisions} decisions, "
                            f"{row['planning_time_mean_s']:.3f} s/decision",
                            flush=True,
                        )
            finally:
                runs.close([search])
    summary = runs.summarize(rows)
    write_atomic(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    for label, s in summary.items():
        print(f"{label}: mean makespan {s['mean']:.1f} +/- {s['stderr']:.1f} (n={s['n']})")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    parser = _Parser(prog="hindsched", description=__doc__.splitlines()[0] if __doc__ else None)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("solve", help="schedule an instance with a low-level solver")
    p.add_argument("instance", help="a .fjs file or a problem file (.yaml/.yml/.json)")
    p.add_argument("--solver", default="cpsat", help="solver plugin (default: cpsat)")
    p.add_argument("--time-limit", type=_positive, help="seconds (default: the solver's)")
    p.add_argument("--workers", type=_count, help="solver threads")
    p.add_argument("--seed", type=_seed, help="solver random seed")
    p.add_argument("--output", help="write the schedule JSON here instead of stdout")
    p.set_defaults(run=cmd_solve)

    p = sub.add_parser("check", help="validate a schedule JSON against an instance")
    p.add_argument("instance")
    p.add_argument("schedule")
    p.set_defaults(run=cmd_check)

    p = sub.add_parser("plan", help="the next joint action of each configured search")
    p.add_argument("config", help="a run configuration (YAML)")
    p.add_argument("--state", help="the cell's current state (YAML); default: the start")
    p.add_argument("--output", help="write the JSON here instead of stdout")
    p.set_defaults(run=cmd_plan)

    p = sub.add_parser("simulate", help="simulate every configured search on common scenarios")
    p.add_argument("config", help="a run configuration (YAML)")
    p.add_argument("--runs", type=_count, help="runs per search (default: the config's)")
    p.add_argument("--seed", type=_seed, help="first scenario seed (default: the config's)")
    p.add_argument("--output", required=True, help="directory for runs.jsonl and summary.json")
    p.add_argument("--force", action="store_true", help="overwrite an existing runs.jsonl")
    p.add_argument("--quiet", action="store_true", help="no line per run")
    p.set_defaults(run=cmd_simulate)

    p = sub.add_parser("plugins", help="list registered domains, solvers and searches")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=cmd_plugins)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; return the exit status."""
    args = build_parser().parse_args(argv)
    try:
        status: int = args.run(args)
        return status
    except HindschedError as err:
        sys.stderr.write(f"hindsched: error: {err}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("hindsched: interrupted\n")
        return 130
