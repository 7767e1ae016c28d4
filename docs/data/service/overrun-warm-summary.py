"""Summary of overrun-warm.py records: warm requests over their budget and why.

    python docs/data/service/overrun-warm-summary.py overrun-warm6-before.jsonl.gz ...

A request's latency here is the test client's less the snapshot flush that ran after its
decision (the test client runs a reply's background work inside the request; a served
process runs it after the reply is sent). Per file: warm requests, how many outlasted their
budget (with run, decision, latency and whether a full garbage collection ran inside the
search), median / 90th percentile / maximum latency, and the iterations warm searches ran.
"""

from __future__ import annotations

import gzip
import json
import statistics
import sys


def _rows(path: str) -> list[dict]:
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        return [json.loads(line) for line in f if line.strip()]


def summary(path: str) -> dict:
    warm = [r for r in _rows(path) if r["k"] > 0]
    latencies, over = [], []
    for r in warm:
        (decide,) = [p for p in r["phases"] if p["kind"] == "decide"]
        end = decide["at"] + decide["s"]
        after = sum(p["s"] for p in r["phases"] if p["kind"] == "flush" and p["at"] >= end - 1e-3)
        latency = r["latency_s"] - after
        latencies.append(latency)
        if latency > r["budget_s"]:
            gen2 = [p["s"] for p in r["phases"] if p["kind"] == "gc" and p["gen"] == 2]
            inside = [
                p["s"]
                for p in r["phases"]
                if p["kind"] == "gc" and p["gen"] == 2 and decide["at"] <= p["at"] < end
            ]
            over.append(
                (r["run"], r["k"], round(latency, 3), round(sum(inside), 3), round(sum(gen2), 3))
            )
    its = [r["stats"]["iterations"] or 0 for r in warm]
    return {
        "file": path,
        "warm": len(warm),
        "over_budget": len(over),
        "over (run, decision, latency s, full gc in search s, full gc in request s)": over,
        "median_s": round(statistics.median(latencies), 4),
        "p90_s": round(statistics.quantiles(latencies, n=10)[8], 4),
        "max_s": round(max(latencies), 4),
        "iterations": sum(its),
        "decisions_with_iterations": sum(1 for i in its if i),
    }


if __name__ == "__main__":
    for p in sys.argv[1:]:
        print(json.dumps(summary(p)))
