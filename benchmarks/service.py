"""Benchmark of the planning service (issue 14): next-action latency, event rate, restart.

Starts ``hindsched serve`` as a process on 127.0.0.1 (a free port) and, per size
(incapacitated domain, 26 and 52 tasks), drives cells like a cell controller
through seeded scenarios (common random numbers): at every decision epoch one
``GET /next`` (the first with ``--first-budget``, the rest with ``--budget``),
a ``start`` per assignment, an ``end`` or ``fail`` per task ending at the next
epoch. It measures

- next-action latency on a warm cell (every request after a cell's first), median,
  90th percentile, maximum and how many outlasted their budget, and the first
  decision's latency against its budget (with the budget the search was left);
- event posts per second (one client posting the run's events back to back, on
  fresh cells, and four clients at once);
- after ``kill -9``: seconds from restarting the process to its first answer, and
  whether every cell's state and event log are as before (nothing lost);
- per decision (``requests`` in the JSON): its latency, the server's time before the
  search, the search's budget and time, whether a failure came just before, and a few of
  ``ho``'s stats, to tell which requests outlast their budget and why.

Latencies are wall clock as the client sees them (request sent to reply read, with
the package's standard-library client, :mod:`hindsched.service.client`), so they
depend on the machine's load (say so when reporting). Numbers are printed and
written as JSON, never asserted.

    python benchmarks/service.py --output /work/out/service/bench.json
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

from hindsched.core.errors import HindschedError
from hindsched.core.plugins import get_plugin
from hindsched.service.client import CellDriver, Client, ServiceError, TransportError, create_cell
from hindsched.service.process import ServerProcess

CONFIG = """\
# the service benchmark: ho as configured for the paper's study (20/40 calls), its wall-clock
# budget per decision given by each request's budget_s
domain: {{name: incapacitated, assemblies: 1, seed: {seed}}}
solver: {{name: cpsat, time_limit_s: 10, workers: 1, max_deterministic_time: {det}}}
searches:
  - {{name: ho, exploration_calls: 20, exploitation_calls: 40}}
"""


def _server(config: Path, db: Path, synchronous: str = "normal") -> ServerProcess:
    try:
        return ServerProcess(config, db, ["--synchronous", synchronous])
    except HindschedError as err:
        raise SystemExit(f"benchmarks/service.py: {err}") from None


def _domain(assemblies: int, seed: int) -> tuple[Any, Any]:
    domain = get_plugin("domain", "incapacitated")({"assemblies": assemblies, "seed": seed})
    return domain, domain.generate()


_STATS = ("iterations", "recovery", "fallback", "solver_calls", "tree_states", "used_s")


def _requests(run: int, ctl: CellDriver) -> list[dict[str, Any]]:
    """Each decision of a run as the controller saw it: latency, the server's split of it
    (before the search, the search's budget and time), whether a failure came just before."""
    out, seen = [], 0
    for k, (d, latency) in enumerate(zip(ctl.decisions, ctl.next_s, strict=True)):
        fail = any(e["type"] == "fail" for e in ctl.events[seen : d["seq"]])
        seen = d["seq"]
        out.append(
            {
                "run": run,
                "k": k,
                "seq": d["seq"],
                "latency_s": round(latency, 4),
                "budget_s": d["budget_s"],
                "before_search_s": d.get("before_search_s"),
                "search_budget_s": d["search_budget_s"],
                "wall_time_s": d["wall_time_s"],
                "after_fail": fail,
                **{x: d["stats"].get(x) for x in _STATS},
            }
        )
    return out


def _print_overruns(requests: list[dict[str, Any]], budget: float) -> None:
    """One line per warm request over its budget: where its time went."""
    for r in requests:
        if r["k"] == 0 or r["latency_s"] <= budget:
            continue
        outside = r["latency_s"] - (r["before_search_s"] or 0) - r["wall_time_s"]
        print(
            f"  over: run {r['run']} decision {r['k']}: {r['latency_s']:.3f} s = before search "
            f"{r['before_search_s']:.3f} + search {r['wall_time_s']:.3f} (of "
            f"{r['search_budget_s']:.3f}) + reply and transport {outside:.3f}; "
            f"{r['iterations']} iterations{', after a failure' if r['after_fail'] else ''}",
            flush=True,
        )


def replay_rate(
    server: ServerProcess, body: dict, runs: list[list[dict]], clients: int
) -> tuple[float, float]:
    """Events per second when ``clients`` clients post recorded runs to fresh cells, and per
    CPU second of the server (a figure the machine's load does not change)."""
    url = server.url
    work = list(runs) * clients
    lock = threading.Lock()
    posted = [0]

    def client() -> None:
        with Client(url, timeout=120) as c:
            while True:
                with lock:
                    if not work:
                        return
                    events = work.pop()
                cell = create_cell(c, body)
                for e in events:
                    r = c.post(f"/cells/{cell}/events", json=e)
                    if r.status_code != 201:
                        raise SystemExit(f"benchmarks/service.py: replay refused: {r.text}")
                with lock:
                    posted[0] += len(events)

    threads = [threading.Thread(target=client) for _ in range(clients)]
    cpu0 = cpu_s(server.proc.pid)
    began = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    wall = time.perf_counter() - began
    return posted[0] / wall, posted[0] / max(1e-9, cpu_s(server.proc.pid) - cpu0)


def snapshot(c: Client) -> list[Any]:
    cells = c.get("/cells").json()
    return [
        (c.get(f"/cells/{x['id']}").json(), c.get(f"/cells/{x['id']}/events").json()) for x in cells
    ]


def cpu_s(pid: int) -> float:
    """User + system CPU seconds a process has used (Linux /proc)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def restart(config: Path, db: Path, before: list[Any]) -> dict[str, Any]:
    """Restart on the same database; time to the first answer; whether all came back."""
    server = _server(config, db)
    with Client(server.url, timeout=120) as c:
        while True:
            try:
                if c.get("/cells").status_code == 200:
                    break
            except TransportError:
                time.sleep(0.01)
        answered = time.perf_counter() - server.began
        answered_cpu = cpu_s(server.proc.pid)
        after = snapshot(c)
        first_cell = time.perf_counter() - server.began
    server.kill()
    return {
        "answer_s": round(answered, 3),
        "answer_cpu_s": round(answered_cpu, 3),
        "all_cells_back_s": round(first_cell, 3),
        "cells": len(before),
        "events": sum(len(e) for _, e in before),
        "nothing_lost": after == before,
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", type=int, nargs="+", default=[1, 2], help="assemblies (26 tasks)")
    p.add_argument("--runs", type=int, default=3, help="scenarios per size")
    p.add_argument("--seed", type=int, default=100, help="instance seed")
    p.add_argument("--budget", type=float, default=0.25, help="budget_s of warm requests")
    p.add_argument("--first-budget", type=float, default=2.0, help="budget_s of a first one")
    p.add_argument("--det", type=float, default=0.5, help="cpsat max_deterministic_time")
    p.add_argument("--output", help="write the results here (JSON)")
    args = p.parse_args(argv)

    work = Path(tempfile.mkdtemp(prefix="hindsched-bench-service-"))
    results: dict[str, Any] = {"args": vars(args), "load_before": os.getloadavg(), "sizes": {}}
    for assemblies in args.sizes:
        config = work / f"serve-{assemblies}.yaml"
        config.write_text(CONFIG.format(seed=args.seed, det=args.det))
        body = {"domain": {"name": "incapacitated", "assemblies": assemblies, "seed": args.seed}}
        db = work / f"cells-{assemblies}.sqlite"
        server = _server(config, db)
        domain, problem = _domain(assemblies, args.seed)
        first, warm, decide, posts, recorded = [], [], [], [], []
        first_search, warm_search, requests = [], [], []
        with Client(server.url, timeout=300) as c:
            for run in range(args.runs):
                try:
                    ctl = CellDriver(c, create_cell(c, body), problem, domain, seed=run)
                    ctl.run(args.first_budget, args.budget)
                except ServiceError as err:
                    raise SystemExit(f"benchmarks/service.py: {err}") from None
                first.append(ctl.next_s[0])
                warm += ctl.next_s[1:]
                decide += [d["wall_time_s"] for d in ctl.decisions[1:]]
                first_search.append(ctl.decisions[0]["search_budget_s"])
                warm_search += [d["search_budget_s"] for d in ctl.decisions[1:]]
                posts += ctl.post_s
                recorded.append(ctl.events)
                requests += _requests(run, ctl)
                print(
                    f"{len(problem.tasks)} tasks, run {run}: makespan {ctl.state.time}, "
                    f"{len(ctl.next_s)} decisions, first {ctl.next_s[0]:.3f} s, warm median "
                    f"{statistics.median(ctl.next_s[1:]):.3f} s, max {max(ctl.next_s[1:]):.3f} s",
                    flush=True,
                )
            rate1, cpu1 = replay_rate(server, body, recorded, 1)
            rate4, _ = replay_rate(server, body, recorded, 4)
            before = snapshot(c)
        server.kill()
        back = restart(config, db, before)
        full = _server(config, work / f"full-{assemblies}.sqlite", "full")
        rate_full, _ = replay_rate(full, body, recorded, 1)
        full.kill()
        q = statistics.quantiles(warm, n=10) if len(warm) > 1 else [float("nan")] * 9
        row = {
            "tasks": len(problem.tasks),
            "decisions": len(first) + len(warm),
            "first_s": [round(x, 4) for x in first],
            "first_budget_s": args.first_budget,
            "first_search_budget_s": [round(x, 4) for x in first_search],
            "first_over_budget": sum(x > args.first_budget for x in first),
            "warm_median_s": round(statistics.median(warm), 4),
            "warm_p90_s": round(q[8], 4),
            "warm_max_s": round(max(warm), 4),
            "warm_over_budget": sum(x > args.budget for x in warm),
            "warm_decide_median_s": round(statistics.median(decide), 4),
            "warm_search_budget_median_s": round(statistics.median(warm_search), 4),
            "warm_budget_s": args.budget,
            "post_median_s": round(statistics.median(posts), 4),
            "events_per_s_1_client": round(rate1, 1),
            "events_per_server_cpu_s": round(cpu1, 1),
            "events_per_s_4_clients": round(rate4, 1),
            "events_per_s_1_client_synchronous_full": round(rate_full, 1),
            "restart": back,
        }
        results["sizes"][str(len(problem.tasks))] = row
        results.setdefault("requests", {})[str(len(problem.tasks))] = requests
        print(json.dumps(row), flush=True)
        _print_overruns(requests, args.budget)
    results["load_after"] = os.getloadavg()
    if args.output:
        Path(args.output).parent.mkdir(parents=True, exist_ok=True)
        Path(args.output).write_text(json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
