"""Summaries a person reads: the paper's tables from ``runs.jsonl``.

Per case and method: mean makespan, standard error, runs, mean failures; the
percentage improvement of the proposed method over each baseline,
``(baseline - proposed) / baseline`` as in the paper's Tables II-III, with the
paper's own figures beside ours (the improvements it prints, with a footnote
where its own makespans give another percentage); a one-way ANOVA p-value across
methods; and, with room accounting (``hindsched.experiments.room``), the mean
clairvoyant bound, the failure-free optimum, reactive's room above the bound and
each method's captured share of it.
``summary.*`` hold only quantities that depend on the runs' outcomes, so a
resumed experiment summarises exactly like an uninterrupted one; wall-clock
planning times go to ``timing.*``.
"""

from __future__ import annotations

import csv
import io
import json
import math
import statistics
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hindsched.core.problem_file import write_atomic
from hindsched.experiments.config import ExperimentConfig
from hindsched.experiments.room import room_of

__all__ = ["summarize", "write_summaries"]


def _stats(values: Sequence[float]) -> tuple[float, float]:
    mean = statistics.fmean(values)
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return mean, sd / math.sqrt(len(values))


def anova_p(groups: Sequence[Sequence[float]]) -> float | None:
    """One-way ANOVA p-value across methods (None when undefined).

    Undefined with fewer than two methods, with no spread within the methods (one run
    each), or when every run has the same value.
    """
    groups = [g for g in groups if len(g) > 0]
    if (
        len(groups) < 2
        or sum(len(g) for g in groups) <= len(groups)
        or all(len(set(g)) <= 1 and g[0] == groups[0][0] for g in groups)
    ):
        return None
    from scipy.stats import f_oneway

    p = float(f_oneway(*groups).pvalue)
    return None if math.isnan(p) else p


def summarize(
    rows: Sequence[dict[str, Any]],
    config: ExperimentConfig,
    bounds: Sequence[dict[str, Any]] = (),
) -> dict[str, Any]:
    """The summary of every case, in config order (``bounds``: bounds.jsonl's records)."""
    methods = [s.title for s in config.searches]
    cases: dict[str, Any] = {}
    for case in config.cases:
        mine = [r for r in rows if r["case"] == case.label]
        if not mine:
            continue
        per: dict[str, Any] = {}
        groups = []
        for m in methods:
            ms = [float(r["makespan"]) for r in mine if r["method"] == m]
            if not ms:
                continue
            groups.append(ms)
            mean, se = _stats(ms)
            rs = [r for r in mine if r["method"] == m]
            decisions = sum(r["decisions"] for r in rs)
            per[m] = {
                "mean": round(mean, 3),
                "stderr": round(se, 3),
                "n": len(ms),
                "mean_failures": round(statistics.fmean(r["n_failures"] for r in rs), 3),
                "decisions": decisions,
                "solver_calls_per_decision": round(
                    sum(r["solver_calls"] for r in rs) / max(decisions, 1), 3
                ),
            }
        figures = config.paper.get(case.label)
        paper = dict(figures.makespan) if figures else {}
        derived = _improvement({m: {"mean": v} for m, v in paper.items()}, config.proposed, "mean")
        printed = dict(figures.improvement) if figures else {}
        cases[case.label] = {
            "tasks": mine[0]["tasks"],
            "methods": per,
            "improvement": _improvement(per, config.proposed, "mean"),
            "paper": paper,
            "paper_improvement": {**derived, **printed},
            "paper_improvement_from_makespans": {
                m: v for m, v in derived.items() if m in printed and round(v, 1) != printed[m]
            },
            "anova_p": anova_p(groups),
        }
        room = room_of(
            mine, [b for b in bounds if b["case"] == case.label], methods, config.room_baseline
        )
        if room is not None:
            cases[case.label]["room"] = room
    return {"experiment": config.name, "proposed": config.proposed, "cases": cases}


def _improvement(per: dict[str, Any], proposed: str, key: str) -> dict[str, float]:
    if proposed not in per:
        return {}
    mine = per[proposed][key]
    return {
        m: round(100.0 * (v[key] - mine) / v[key], 2)
        for m, v in per.items()
        if m != proposed and v[key]
    }


def timing(rows: Sequence[dict[str, Any]], config: ExperimentConfig) -> list[dict[str, Any]]:
    """Wall-clock planning time per decision, per case and method."""
    out = []
    for case in config.cases:
        for s in config.searches:
            rs = [r for r in rows if r["case"] == case.label and r["method"] == s.title]
            if not rs:
                continue
            out.append(
                {
                    "case": case.label,
                    "method": s.title,
                    "runs": len(rs),
                    "mean_per_decision_s": round(
                        statistics.fmean(r["planning_time_mean_s"] for r in rs), 4
                    ),
                    "median_per_decision_s": round(
                        statistics.median(r["planning_time_median_s"] for r in rs), 4
                    ),
                    "max_decision_s": round(max(r["planning_time_max_s"] for r in rs), 3),
                    "total_s": round(sum(r["planning_time_s"] for r in rs), 2),
                    **decision_quantiles(rs),
                }
            )
    return out


def decision_quantiles(rows: Sequence[dict[str, Any]]) -> dict[str, float | int | None]:
    """Median and 95th percentile over every decision of the runs (linear interpolation),
    from the per-decision times runs record; ``None`` if a run did not record them (runs
    written before they did record only their own median and longest decision)."""
    if any(not isinstance(r.get("planning_times_s"), list) for r in rows):
        return {"decisions": None, "decision_median_s": None, "decision_p95_s": None}
    times = [float(t) for r in rows for t in r["planning_times_s"]]
    if not times:
        return {"decisions": 0, "decision_median_s": None, "decision_p95_s": None}
    return {
        "decisions": len(times),
        "decision_median_s": round(float(np.percentile(times, 50)), 4),
        "decision_p95_s": round(float(np.percentile(times, 95)), 4),
    }


def write_summaries(
    directory: Path,
    rows: Sequence[dict[str, Any]],
    config: ExperimentConfig,
    flat: bool = False,
    bounds: Sequence[dict[str, Any]] = (),
) -> dict[str, Any]:
    """Write summary.json, summary.csv, summary.md, timing.csv and timing.md; ``flat``
    keys summary.json by method alone (one case, as ``hindsched simulate`` writes it)."""
    summary = summarize(rows, config, bounds)
    data: Any = summary
    if flat and len(summary["cases"]) == 1:
        (only,) = summary["cases"].values()
        data = only["methods"]
    write_atomic(directory / "summary.json", json.dumps(data, indent=2) + "\n")
    write_atomic(directory / "summary.csv", _csv(summary))
    write_atomic(directory / "summary.md", _markdown(summary, config))
    times = timing(rows, config)
    buf = io.StringIO()
    if times:
        writer = csv.DictWriter(buf, fieldnames=list(times[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows(times)
    write_atomic(directory / "timing.csv", buf.getvalue())
    write_atomic(directory / "timing.md", _timing_markdown(times, config))
    return summary


def _csv(summary: dict[str, Any]) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(
        [
            "case",
            "tasks",
            "method",
            "n",
            "mean_makespan",
            "stderr",
            "mean_failures",
            "improvement_of_proposed_pct",
            "paper_mean",
            "paper_improvement_pct",
            "anova_p",
            "mean_bound",
            "room_pct",
            "captured_share_pct",
            "gain_over_baseline",
            "gain_stderr",
        ]
    )
    for label, c in summary["cases"].items():
        room = c.get("room") or {}
        for m, s in c["methods"].items():
            p = c["anova_p"]
            cap = room.get("captured", {}).get(m, {})
            share = cap.get("share")
            writer.writerow(
                [
                    label,
                    c["tasks"],
                    m,
                    s["n"],
                    s["mean"],
                    s["stderr"],
                    s["mean_failures"],
                    c["improvement"].get(m, ""),
                    c["paper"].get(m, ""),
                    c["paper_improvement"].get(m, ""),
                    "" if p is None else f"{p:.4g}",
                    room.get("bound", {}).get("mean", ""),
                    "" if room.get("room") is None else round(100 * room["room"], 2),
                    "" if share is None else round(100 * share, 2),
                    cap.get("diff_mean", ""),
                    cap.get("diff_stderr", ""),
                ]
            )
    return buf.getvalue()


def _markdown(summary: dict[str, Any], config: ExperimentConfig) -> str:
    methods = [s.title for s in config.searches]
    proposed = summary["proposed"]
    lines = [f"# {config.name}", ""]
    if config.description:
        lines += [config.description.strip(), ""]
    lines += [
        "## Average makespan and standard error",
        "",
        "| case | tasks | " + " | ".join(methods) + " |",
        "|---|---:|" + "---:|" * len(methods),
    ]
    for label, c in summary["cases"].items():
        cells = []
        for m in methods:
            s = c["methods"].get(m)
            cell = "-" if s is None else f"{s['mean']:.1f} ± {s['stderr']:.1f}"
            if m in c["paper"]:
                cell += f" (paper {c['paper'][m]:g})"
            cells.append(cell)
        lines.append(f"| {label} | {c['tasks']} | " + " | ".join(cells) + " |")
    baselines = [m for m in methods if m != proposed]
    if proposed in methods and baselines:
        lines += [
            "",
            f"## Improvement of {proposed} over each baseline",
            "",
            "| case | " + " | ".join(baselines) + " | ANOVA p |",
            "|---|" + "---:|" * (len(baselines) + 1),
        ]
        notes: list[str] = []
        for label, c in summary["cases"].items():
            cells = []
            for m in baselines:
                v = c["improvement"].get(m)
                cell = "-" if v is None else f"{v:.1f}%"
                if m in c["paper_improvement"]:
                    cell += f" (paper {c['paper_improvement'][m]:.1f}%"
                    other = c.get("paper_improvement_from_makespans", {}).get(m)
                    if other is not None:
                        notes.append(
                            f"{label}, {m}: the paper prints {c['paper_improvement'][m]:.1f}%; "
                            f"its own mean makespans give {other:.1f}%."
                        )
                        cell += f"[^{len(notes)}]"
                    cell += ")"
                cells.append(cell)
            p = c["anova_p"]
            lines.append(
                f"| {label} | "
                + " | ".join(cells)
                + " | "
                + ("-" if p is None else f"{p:.3g}")
                + " |"
            )
        if notes:
            lines += [""] + [f"[^{i}]: {n}" for i, n in enumerate(notes, 1)]
    lines += _room_markdown(summary, methods)
    lines += [
        "",
        "## Runs",
        "",
        "| case | method | runs | mean failures | solver calls per decision |",
        "|---|---|---:|---:|---:|",
    ]
    for label, c in summary["cases"].items():
        for m, s in c["methods"].items():
            lines.append(
                f"| {label} | {m} | {s['n']} | {s['mean_failures']:.2f} | "
                f"{s['solver_calls_per_decision']:.1f} |"
            )
    return "\n".join(lines) + "\n"


def _room_markdown(summary: dict[str, Any], methods: Sequence[str]) -> list[str]:
    """The room above the baseline and each method's captured share (room accounting)."""
    rooms = {label: c["room"] for label, c in summary["cases"].items() if c.get("room")}
    if not rooms:
        return []
    baseline = next(iter(rooms.values()))["baseline"]
    others = [m for m in methods if m != baseline]
    lines = [
        "",
        f"## Room above {baseline} (clairvoyant bound)",
        "",
        f"The bound is the best makespan of each run's scenario knowing its draws; the room is "
        f"({baseline} - bound) / {baseline}, the most any policy could gain over {baseline}; "
        f"a method's share is sum({baseline} - method) / sum({baseline} - bound) over the runs "
        f"(± the paired standard error of {baseline} - method).",
        "",
        "| case | runs | failure-free | mean bound | room |"
        + "".join(f" {m} captures |" for m in others),
        "|---|---:|---:|---:|---:|" + "---:|" * len(others),
    ]
    for label, r in rooms.items():
        if not r["runs"]:
            lines.append(f"| {label} | 0 | - | - | - |" + " - |" * len(others))
        else:
            cells = []
            for m in others:
                cap = r["captured"].get(m)
                if cap is None:
                    cells.append("-")
                    continue
                share = "-" if cap["share"] is None else f"{100 * cap['share']:.0f}%"
                cells.append(f"{share} ({cap['diff_mean']:+.1f} ± {cap['diff_stderr']:.1f})")
            room = "-" if r["room"] is None else f"{100 * r['room']:.1f}%"
            lines.append(
                f"| {label} | {r['runs']} | {r['failure_free']:.1f} | "
                f"{r['bound']['mean']:.1f} ± {r['bound']['stderr']:.1f} | {room} |"
                + "".join(f" {cell} |" for cell in cells)
            )
    late = {label: r["time_limit_runs"] for label, r in rooms.items() if r["time_limit_runs"]}
    for label, runs in late.items():
        lines.append(
            f"\nCase {label}: the bound of run(s) {', '.join(map(str, runs))} exceeded "
            f"bound_time_limit_s and is left out."
        )
    return lines


def _timing_markdown(times: Sequence[dict[str, Any]], config: ExperimentConfig) -> str:
    lines = [
        f"# {config.name}: planning time per decision (wall clock)",
        "",
        "| case | method | runs | mean (s) | median (s) | max (s) | total (s) | "
        "decisions | median, p95 over every decision (s) |",
        "|---|---|---:|---:|---:|---:|---:|---:|---|",
    ]
    for t in times:
        every = (
            "–"
            if t["decision_p95_s"] is None
            else f"{t['decision_median_s']:.3f}, {t['decision_p95_s']:.3f}"
        )
        lines.append(
            f"| {t['case']} | {t['method']} | {t['runs']} | "
            f"{t['mean_per_decision_s']:.3f} | {t['median_per_decision_s']:.3f} | "
            f"{t['max_decision_s']:.2f} | {t['total_s']:.1f} | "
            f"{'–' if t['decisions'] is None else t['decisions']} | {every} |"
        )
    lines += [
        "",
        "Median (s) is the median of the runs' median decisions; the last column is over "
        "every decision of every run.",
    ]
    return "\n".join(lines) + "\n"
