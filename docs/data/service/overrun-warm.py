"""Where a warm ``next`` request's time goes: the service in-process, each phase timed.

    PYTHONPATH=src python docs/data/service/overrun-warm.py OUT.jsonl [ASSEMBLIES] [RUNS]

The benchmark's cells (benchmarks/service.py: incapacitated, seed 100, ho 20/40 calls,
cpsat 1 worker, 10 s and 0.5 deterministic seconds per call; first budget 2 s, then
0.25 s), driven through FastAPI's test client by the package's ``CellDriver`` (scenario
seeds 0..RUNS-1). Each request's window (client send to reply) is matched with what the
server did in it, by wrapping (in this script only) the phases: the search's ``decide``,
re-rooting the policy tree (or building a new one), each solve round of ``ho`` with its
time limit, the snapshot's pickling and storing, and the interpreter's garbage
collections. One JSON line per request; a summary of the requests over their budget last.
"""

from __future__ import annotations

import gc
import json
import sys
import tempfile
import time
from pathlib import Path

from fastapi.testclient import TestClient

from hindsched.core.plugins import get_plugin
from hindsched.searches import ho
from hindsched.searches.tree import PolicyTree
from hindsched.service import create_app
from hindsched.service.cells import Cells
from hindsched.service.client import CellDriver, create_cell

CONFIG = """\
domain: {{name: incapacitated, assemblies: {asm}, seed: 100}}
solver: {{name: cpsat, time_limit_s: 10, workers: 1, max_deterministic_time: 0.5}}
searches:
  - {{name: ho, exploration_calls: 20, exploitation_calls: 40}}
"""

phases: list[tuple[float, float, str, dict]] = []


def timed(owner, name, kind, info=None):
    inner = getattr(owner, name)

    def wrapper(*args, **kwargs):
        t0 = time.perf_counter()
        out = inner(*args, **kwargs)
        extra = info(args, out) if info else {}
        phases.append((t0, time.perf_counter(), kind, extra))
        return out

    static = isinstance(owner.__dict__.get(name), staticmethod)
    setattr(owner, name, staticmethod(wrapper) if static else wrapper)


timed(ho.HindsightOptimization, "decide", "decide")
timed(
    ho.HindsightOptimization,
    "_tree_for",
    "tree",
    lambda a, tree: {"reused": tree.root.explored, "states": tree.state_nodes},
)
timed(PolicyTree, "rerooted", "reroot")
timed(ho._Run, "_plan_many", "solve", lambda a, out: {"n": len(a[1]), "limit": a[0]._limit})
timed(ho._Run, "_integrate", "integrate")
timed(Cells, "_flush", "flush")
timed(Cells, "_pickle", "pickle", lambda a, out: {"bytes": len(out or b"")})
_gc_start = [0.0]


def on_gc(phase, info):
    if phase == "start":
        _gc_start[0] = time.perf_counter()
    else:
        phases.append((_gc_start[0], time.perf_counter(), "gc", {"gen": info["generation"]}))


gc.callbacks.append(on_gc)
windows: list[tuple[float, float, dict]] = []
_next = CellDriver.next


def next_timed(self, budget_s=None):
    t0 = time.perf_counter()
    d = _next(self, budget_s)
    if d["assignments"]:
        windows.append((t0, time.perf_counter(), d))
    return d


CellDriver.next = next_timed


def main() -> None:
    out = Path(sys.argv[1])
    asm = int(sys.argv[2]) if len(sys.argv) > 2 else 2
    runs = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    work = Path(tempfile.mkdtemp(prefix="overrun-warm-"))
    config = work / "serve.yaml"
    config.write_text(CONFIG.format(asm=asm))
    domain = get_plugin("domain", "incapacitated")({"assemblies": asm, "seed": 100})
    problem = domain.generate()
    body = {"domain": {"name": "incapacitated", "assemblies": asm, "seed": 100}}
    rows = []
    with TestClient(create_app(config, work / "cells.sqlite")) as c:
        for run in range(runs):
            windows.clear()
            ctl = CellDriver(c, create_cell(c, body), problem, domain, seed=run)
            ctl.run(2.0, 0.25)
            seen = 0
            for k, (t0, t1, d) in enumerate(windows):
                fail = any(e["type"] == "fail" for e in ctl.events[seen : d["seq"]])
                seen = d["seq"]
                inside = [
                    {"kind": kind, "s": round(b - a, 4), "at": round(a - t0, 4), **info}
                    for a, b, kind, info in phases
                    if b > t0 and a < t1
                ]
                st = d["stats"]
                rows.append(
                    {
                        "run": run,
                        "k": k,
                        "seq": d["seq"],
                        "latency_s": round(t1 - t0, 4),
                        "budget_s": d["budget_s"],
                        "over_s": round(t1 - t0 - d["budget_s"], 4),
                        "before_search_s": d.get("before_search_s"),
                        "search_budget_s": d["search_budget_s"],
                        "wall_time_s": d["wall_time_s"],
                        "after_fail": fail,
                        "stats": {
                            x: st.get(x)
                            for x in (
                                "iterations",
                                "recovery",
                                "mitigation",
                                "prevention",
                                "fallback",
                                "solver_calls",
                                "tree_states",
                                "unexplored",
                            )
                        },
                        "phases": inside,
                    }
                )
            print(f"run {run}: makespan {ctl.state.time}, {len(windows)} decisions", flush=True)
    with out.open("w") as f:
        for r in rows:
            f.write(json.dumps(r) + "\n")
    warm = [r for r in rows if r["k"] > 0]
    over = [r for r in warm if r["over_s"] > 0]
    print(f"{len(over)} of {len(warm)} warm requests over their budget")
    for r in over:
        kinds = {}
        for p in r["phases"]:
            kinds[p["kind"]] = round(kinds.get(p["kind"], 0) + p["s"], 4)
        print(
            r["run"],
            r["k"],
            r["latency_s"],
            "before",
            r["before_search_s"],
            "search",
            r["wall_time_s"],
            "of",
            r["search_budget_s"],
            "fail" if r["after_fail"] else "",
            kinds,
        )


if __name__ == "__main__":
    main()
