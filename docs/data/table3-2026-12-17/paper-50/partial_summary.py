"""Summaries of a stopped paper-50 experiment: every method's runs 0..k-1, k the runs the
slowest method completed, with the room-paper-50 bounds of the same runs (same case,
instance and scenarios). Writes summary.md etc. into OUT via the experiment's own
write_summaries."""
import gzip, json, sys
from pathlib import Path
from hindsched.experiments.config import load_experiment
from hindsched.experiments.summary import write_summaries

cfg, runs_path, bounds_path, out = map(Path, sys.argv[1:5])
exp = load_experiment(cfg)
rows = [json.loads(l) for l in open(runs_path)]
methods = [s.title for s in exp.config.searches]
count = {m: len({r["run"] for r in rows if r["method"] == m}) for m in methods}
done = [m for m in methods if count[m] > 0]
k = min(count[m] for m in done)
rows = [r for r in rows if r["method"] in done and r["run"] < k]
bounds = [json.loads(l) for l in gzip.open(bounds_path, "rt")]
bounds = [b for b in bounds if b["run"] < k]
config = exp.config.model_copy(
    update={
        "searches": [s for s in exp.config.searches if s.title in done],
        "description": exp.config.description
        + f" PARTIAL (stopped for the deadline): runs 0-{k - 1} of every method that ran"
        f" ({', '.join(done)}); the bounds are room-paper-50's of the same runs.",
    }
)
out.mkdir(parents=True, exist_ok=True)
write_summaries(out, rows, config, False, bounds)
print(k, done, count)
