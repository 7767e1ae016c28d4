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

from hindsched.core import collection
from hindsched.core.errors import ConfigError, HindschedError, InputError
from hindsched.core.plugins import KINDS, get_plugin, registry
from hindsched.core.problem_file import write_atomic
from hindsched.core.schedule import Schedule, check_schedule
from hindsched.core.scheduling import determinize
from hindsched.core.solver import Solver
from hindsched.core.state import State
from hindsched.instances import load_instance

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

    setup = runs.prepare(args.config)
    state = runs.initial_state(setup, args.state)
    out: dict[str, Any] = {
        "problem": setup.problem.name,
        "time": state.time,
        "idle_agents": list(state.idle_agents),
        "searches": {},
    }
    if args.budget is not None:
        for label in setup.searches:
            _budgeted(setup, label, args.budget)  # every search can keep it, or none runs
    for label in setup.searches:
        search = _budgeted(setup, label, args.budget)
        try:
            with collection.held():  # the collection due runs after the decision
                decision = search.decide(state, setup.domain, setup.solver_for(label))
            out["searches"][label] = runs.decision_json(decision)
        finally:
            close = getattr(search, "close", None)
            if close is not None:
                close()
    _emit(json.dumps(out, indent=2) + "\n", args.output)
    return 0


def _budgeted(setup: Any, label: str, budget: float | None) -> Any:
    """A fresh search; with ``--budget``, its ``max_time_s`` set to the budget."""
    if budget is None:
        return setup.search(label)
    plugin = setup.searches[label]
    if "max_time_s" not in type(plugin.options).model_fields:
        raise InputError(f"search {label} has no max_time_s option: it cannot keep --budget")
    return plugin.cls(plugin.options.model_copy(update={"max_time_s": budget}))


def cmd_simulate(args: argparse.Namespace) -> int:
    from hindsched.core.config import load_run_config
    from hindsched.experiments.config import CaseConfig, ExperimentConfig, resolve_experiment
    from hindsched.experiments.runner import run_experiment

    loaded = load_run_config(args.config)
    cfg = loaded.config
    if not cfg.searches:
        raise InputError(f"{args.config}: name at least one search under 'searches'")
    if cfg.domain is None and cfg.problem is None:
        raise InputError(f"{args.config}: give a domain or a problem to simulate")
    case = CaseConfig(label="run", domain=cfg.domain, problem=cfg.problem, bound=False)
    experiment = ExperimentConfig(
        name=Path(args.config).stem,
        cases=[case],
        solver=cfg.solver,
        searches=cfg.searches,
        runs=args.runs or cfg.simulation.runs,
        seed=cfg.simulation.seed if args.seed is None else args.seed,
        scenarios=cfg.simulation.scenarios,
        executor=cfg.executor,
    )
    exp = resolve_experiment(experiment, Path(args.config))
    summary = run_experiment(
        exp,
        Path(args.output),
        args.resume,
        args.executor,
        args.workers,
        args.quiet,
        figures=False,
        flat=True,
    )
    for label, s in summary["cases"]["run"]["methods"].items():
        print(f"{label}: mean makespan {s['mean']:.1f} +/- {s['stderr']:.1f} (n={s['n']})")
    return 0


def cmd_experiment(args: argparse.Namespace) -> int:
    from hindsched.experiments.config import load_experiment
    from hindsched.experiments.runner import run_experiment
    from hindsched.experiments.scalability import is_scalability, run_scalability

    out = Path(args.output)
    try:
        if is_scalability(args.config):
            if args.case or args.runs is not None:
                raise ConfigError(f"{args.config}: --case and --runs are for simulation grids")
            run_scalability(Path(args.config), out, args.resume, args.quiet)
            print(f"results in {out}: runs.jsonl, summary.md, summary.csv, summary.json")
            return 0
        exp = load_experiment(args.config, cases=args.case, runs=args.runs)
        run_experiment(
            exp,
            out,
            args.resume,
            args.executor,
            args.workers,
            args.quiet,
            figures=not args.no_figures,
        )
    except KeyboardInterrupt:
        sys.stderr.write(
            f"hindsched: interrupted; finished runs are in {out / 'runs.jsonl'}, "
            f"continue with --resume\n"
        )
        return 130
    print(
        f"results in {out}: runs.jsonl, summary.md, summary.csv, summary.json, timing.md"
        + ("" if args.no_figures else ", makespans.png, gantt-*.png")
    )
    return 0


def cmd_assess(args: argparse.Namespace) -> int:
    from hindsched.experiments.assess import assess, work_path

    work = args.work or (work_path(args.output) if args.output else None)
    found = assess(
        args.input,
        args.scenarios,
        args.seed,
        args.time_limit,
        args.domain,
        args.workers,
        args.quiet,
        work,
        args.exact,
    )
    r = found.report
    lo, hi = r["room_ci95"]
    print(
        f"{args.input}: {r['scenarios']} scenarios\n"
        f"  reactive replanning  {r['reactive']['mean']:.1f} ± {r['reactive']['stderr']:.1f}\n"
        f"  clairvoyant bound    {r['bound']['mean']:.1f} ± {r['bound']['stderr']:.1f}\n"
        f"  failure-free optimum {r['failure_free']}\n"
        f"  room above reactive  {r['room']:.1%} (95% interval {lo:.1%} to {hi:.1%}): the most "
        f"any policy could gain over reactive replanning"
    )
    if "exact" in r:
        e = r["exact"]
        share = "n/a" if e["captures"] is None else f"{e['captures']:.0%}"
        print(
            f"  optimal policy       {e['mean']:.1f} ± {e['stderr']:.1f} (expected "
            f"{e['expected']:.1f}, exact): captures {share} of the room, the most any policy "
            f"can without knowing the draws"
        )
    if r["avoid"]:
        print("  attempts the clairvoyant avoids most often (where prevention would pay):")
        for a in r["avoid"][:10]:
            print(f"    {a['task']} by {a['agent']}: {a['share']:.0%} of scenarios")
    if found.over_time_limit:
        sys.stderr.write(
            f"hindsched: {found.over_time_limit} bound(s) exceeded --time-limit and are left out\n"
        )
    if args.output:
        write_atomic(args.output, json.dumps(r, indent=2) + "\n")
    if work is not None:
        Path(work).unlink(missing_ok=True)  # the report holds it all now
    return 0


def cmd_compare(args: argparse.Namespace) -> int:
    from hindsched.experiments.compare import as_json, compare, markdown, pool

    picked: dict[Path, dict[str, str]] = {}
    for text in args.pick:
        where, sep, names = text.rpartition(":")
        methods = [m.partition("=") for m in names.split(",") if m]
        bad = any(not name or (eq and not label) for name, eq, label in methods)
        if not sep or not where or not methods or bad:
            raise InputError(f"--pick {text}: expected DIR:METHOD[=LABEL][,METHOD...]")
        picked.setdefault(Path(where), {}).update({m: label or m for m, _, label in methods})
    if not args.dirs and not picked:
        raise InputError("compare: give at least one DIR (or --pick DIR:METHODS)")
    dirs = [*args.dirs, *(d for d in picked if d not in args.dirs)]
    rows = compare(pool(dirs, args.unproven, picked), args.baseline, args.by)
    text = json.dumps(as_json(rows), indent=2) + "\n" if args.json else markdown(rows)
    _emit(text, args.output)
    return 0


def cmd_serve(args: argparse.Namespace) -> int:
    from hindsched.service.server import serve

    return serve(args.config, args.host, args.port, args.db, args.log_level, args.synchronous)


def _option_pairs(pairs: Sequence[str]) -> dict[str, Any]:
    """``KEY=VALUE`` pairs, each value read as YAML (``3``, ``0.5``, ``[0.1, 0.2]``, ``true``)."""
    import yaml

    options: dict[str, Any] = {}
    for pair in pairs:
        key, sep, text = pair.partition("=")
        if not sep or not key.strip():
            raise InputError(f"--option expects KEY=VALUE, got {pair!r}")
        try:
            options[key.strip()] = yaml.safe_load(text)
        except yaml.YAMLError:
            raise InputError(f"--option {key.strip()}: cannot read value {text!r}") from None
    return options


def cmd_generate(args: argparse.Namespace) -> int:
    from hindsched.core.problem_file import write_problem

    cls = get_plugin("domain", args.domain)
    options = _option_pairs(args.option)
    flags = {
        "assemblies": args.assemblies,
        "tasks": args.tasks,
        "constraint_level": args.constraint_level,
        "seed": args.seed,
    }
    for key, value in flags.items():
        if value is None:
            continue
        if key not in cls.Options.model_fields:
            raise InputError(f"domain {args.domain} has no option {key}")
        options[key] = value
    problem = cls(options).generate()
    write_problem(problem, args.output)
    print(
        f"{args.output}: {problem.name}, {len(problem.agents)} agents, {len(problem.tasks)} tasks"
    )
    return 0


def _executor_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--resume", action="store_true", help="continue an interrupted run")
    p.add_argument(
        "--executor",
        choices=("local", "process", "ray"),
        help="where runs execute (default: the config's)",
    )
    p.add_argument("--workers", type=_count, help="parallel runs (process and ray executors)")
    p.add_argument("--quiet", action="store_true", help="no progress output")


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
    p.add_argument(
        "--budget", type=_positive, help="seconds each search may take (sets its max_time_s)"
    )
    p.set_defaults(run=cmd_plan)

    p = sub.add_parser("simulate", help="simulate every configured search on common scenarios")
    p.add_argument("config", help="a run configuration (YAML)")
    p.add_argument("--runs", type=_count, help="runs per search (default: the config's)")
    p.add_argument("--seed", type=_seed, help="first scenario seed (default: the config's)")
    p.add_argument("--output", required=True, help="directory for runs.jsonl and summary.json")
    _executor_options(p)
    p.set_defaults(run=cmd_simulate)

    p = sub.add_parser("experiment", help="run a grid of simulations and summarise it")
    p.add_argument("config", help="an experiment configuration (YAML)")
    p.add_argument("--output", required=True, help="directory for results, summaries, figures")
    _executor_options(p)
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    p.add_argument(
        "--case",
        action="append",
        default=[],
        metavar="LABEL",
        help="run only this case (repeatable; default: every case)",
    )
    p.add_argument("--runs", type=_count, help="runs per case instead of the config's")
    p.set_defaults(run=cmd_experiment)

    p = sub.add_parser("assess", help="the room above reactive replanning on a cell")
    p.add_argument("input", help="a run configuration, or a problem file (see --domain)")
    p.add_argument("--scenarios", type=_count, default=100, help="sampled scenarios (100)")
    p.add_argument("--seed", type=_seed, default=0, help="first scenario seed (0)")
    p.add_argument(
        "--time-limit", type=_positive, default=300.0, help="seconds per scenario's bound (300)"
    )
    p.add_argument(
        "--domain",
        help="a problem file's domain, e.g. incapacitated (default: a failed task is done again)",
    )
    p.add_argument("--workers", type=_count, default=2, help="worker processes (2)")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.add_argument("--output", help="write the assessment as JSON here")
    p.add_argument(
        "--exact",
        action="store_true",
        help="run the optimal policy too (the exact search; small cells, redos that cannot "
        "fail): how much of the room any policy can capture",
    )
    p.add_argument(
        "--work",
        help="keep finished runs and bounds here, so that rerunning an interrupted assessment "
        "continues it (default with --output: OUTPUT.work.jsonl; deleted when done)",
    )
    p.set_defaults(run=cmd_assess)

    p = sub.add_parser(
        "compare", help="pair the runs of experiment outputs (chunks of one study) with a baseline"
    )
    p.add_argument(
        "dirs", nargs="*", type=Path, metavar="DIR", help="experiment output directories"
    )
    p.add_argument(
        "--pick",
        action="append",
        default=[],
        metavar="DIR:METHODS",
        help="also pool DIR, but only the runs of these methods (comma-separated; "
        "repeatable), e.g. when another experiment used a method's label for other options; "
        "METHOD=LABEL pools them under LABEL (e.g. ho=ho-old: an older commit's runs)",
    )
    p.add_argument("--baseline", default="reactive", help="the method compared with (reactive)")
    p.add_argument(
        "--unproven",
        choices=("skip", "lower", "best"),
        default="skip",
        help="bounds not proven optimal: left out (skip), or at their proven lower bound "
        "(lower: the largest room) or their best schedule (best: the smallest)",
    )
    p.add_argument(
        "--by",
        choices=("none", "instance", "failures"),
        default="none",
        help="split each row by the run's problem or by the baseline's failures in the run",
    )
    p.add_argument("--json", action="store_true", help="print JSON instead of Markdown")
    p.add_argument("--output", help="write the table here instead of stdout")
    p.set_defaults(run=cmd_compare)

    p = sub.add_parser("generate", help="write a problem file generated by a domain")
    p.add_argument("domain", help="domain plugin, e.g. incapacitated or failure_testing")
    p.add_argument("--assemblies", type=_count, help="assemblies in parallel")
    p.add_argument("--tasks", type=_count, help="remove random atomic tasks down to N")
    p.add_argument(
        "--constraint-level", choices=("low", "medium", "high"), help="sequential lowest groups"
    )
    p.add_argument("--seed", type=_seed, help="seed of every random choice (default: 0)")
    p.add_argument(
        "-o",
        "--option",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="any other domain option (repeatable), e.g. -o failure_fraction=0.3",
    )
    p.add_argument("--output", required=True, help="the problem file to write (.yaml or .json)")
    p.set_defaults(run=cmd_generate)

    p = sub.add_parser("serve", help="serve next actions to cell controllers over HTTP")
    p.add_argument("config", help="a run configuration (YAML): the cells' defaults")
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default: loopback)")
    p.add_argument("--port", type=int, default=8000, help="port (default: 8000; 0: any free)")
    p.add_argument("--db", default="cells.sqlite", help="SQLite database (default: cells.sqlite)")
    p.add_argument(
        "--log-level",
        choices=("critical", "error", "warning", "info", "debug"),
        default="info",
        help="server log level (default: info)",
    )
    p.add_argument(
        "--synchronous",
        choices=("normal", "full"),
        default="normal",
        help="SQLite sync: normal survives a killed server, full a power cut too (an fsync "
        "per event)",
    )
    p.set_defaults(run=cmd_serve)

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
