"""Figures: mean makespans with error bars, and Gantt charts like the paper's Fig. 7 and 8."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

__all__ = ["gantt_png", "makespans_png", "pick_gantt_run"]

FAILED, CONTINGENCY = "#d62728", "#9467bd"
PALETTE = ("#1f77b4", "#ff7f0e", "#bcbd22", "#2ca02c", "#17becf", "#8c564b", "#e377c2")


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def makespans_png(path: Path, summary: dict[str, Any], methods: Sequence[str]) -> None:
    """Grouped bars: mean makespan per case and method, standard error as error bars."""
    plt = _pyplot()
    cases = list(summary["cases"])
    fig, ax = plt.subplots(figsize=(max(4.0, 1.6 * len(cases) + 2), 3.6))
    width = 0.8 / max(len(methods), 1)
    for j, m in enumerate(methods):
        xs, ys, es = [], [], []
        for i, c in enumerate(cases):
            s = summary["cases"][c]["methods"].get(m)
            if s is not None:
                xs.append(i + (j - (len(methods) - 1) / 2) * width)
                ys.append(s["mean"])
                es.append(s["stderr"])
        ax.bar(xs, ys, width, yerr=es, capsize=3, label=m, color=PALETTE[j % len(PALETTE)])
    _draw_bounds(ax, summary, cases)
    ax.set_xticks(range(len(cases)))
    ax.set_xticklabels([f"{c}\n({summary['cases'][c]['tasks']} tasks)" for c in cases])
    ax.set_ylabel("mean makespan")
    ax.set_title(summary["experiment"])
    ax.legend(fontsize=8, ncols=min(len(methods), 4))
    lows = [
        s["mean"] - 2 * s["stderr"]
        for c in summary["cases"].values()
        for s in c["methods"].values()
    ] + [
        c["room"]["bound"]["mean"]
        for c in summary["cases"].values()
        if c.get("room") and c["room"].get("bound")
    ]
    if lows:
        ax.set_ylim(bottom=max(0.0, 0.85 * min(lows)))
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _draw_bounds(ax: Any, summary: dict[str, Any], cases: Sequence[str]) -> None:
    """The mean clairvoyant bound of each case with room accounting, a line across its bars."""
    labelled = False
    for i, c in enumerate(cases):
        room = summary["cases"][c].get("room") or {}
        if not room.get("bound"):
            continue
        ax.hlines(
            room["bound"]["mean"],
            i - 0.45,
            i + 0.45,
            colors="black",
            linestyles="--",
            linewidth=1.2,
            label=None if labelled else "clairvoyant bound",
            zorder=3,
        )
        labelled = True


def pick_gantt_run(rows: Sequence[dict[str, Any]], case: str, a: str, b: str) -> int | None:
    """The run where method ``b`` gains most over ``a`` among runs with failures."""
    by = {(r["method"], r["run"]): r for r in rows if r["case"] == case}
    runs = sorted({run for (m, run) in by if m == a and (b, run) in by})
    if not runs:
        return None
    failing = [run for run in runs if by[(a, run)]["n_failures"]] or runs
    return max(failing, key=lambda run: (by[(a, run)]["makespan"] - by[(b, run)]["makespan"], -run))


def gantt_png(path: Path, rows: Sequence[dict[str, Any]], title: str) -> None:
    """One chart per record, stacked: a row per agent, failed tasks red, contingency purple."""
    plt = _pyplot()
    agents = sorted({e[1] for r in rows for e in r["schedule"]}, key=_agent_order)
    end = max(r["makespan"] for r in rows)
    fig, axes = plt.subplots(
        len(rows), 1, figsize=(10, 1.2 + 0.42 * len(agents) * len(rows)), sharex=True, squeeze=False
    )
    for ax, r in zip(axes[:, 0], rows, strict=True):
        extra = set(r["contingency_tasks"])
        groups = sorted({_group(e[0]) for e in r["schedule"]})
        colour = {g: PALETTE[i % len(PALETTE)] for i, g in enumerate(groups)}
        for task, agent, start, stop, outcome, _kind in r["schedule"]:
            face = (
                FAILED
                if outcome != "success"
                else CONTINGENCY
                if task in extra
                else colour[_group(task)]
            )
            ax.barh(
                agents.index(agent),
                stop - start,
                left=start,
                color=face,
                edgecolor="black",
                linewidth=0.4,
                height=0.7,
            )
        ax.set_yticks(range(len(agents)))
        ax.set_yticklabels(agents)
        ax.invert_yaxis()
        ax.axvline(r["makespan"], color="black", linestyle="--", linewidth=0.8)
        ax.set_title(
            f"{r['method']}: makespan {r['makespan']}, {r['n_failures']} failure(s)",
            fontsize=9,
            loc="left",
        )
        ax.set_xlim(0, end * 1.02)
    axes[-1, 0].set_xlabel("time")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _group(task: str) -> str:
    """The assembly a task belongs to (its id's first part), for colours."""
    return task.split("/")[0].split(".")[0]


def _agent_order(agent: str) -> tuple[str, int, str]:
    head = agent.rstrip("0123456789")
    tail = agent[len(head) :]
    return (head, int(tail) if tail else 0, agent)
