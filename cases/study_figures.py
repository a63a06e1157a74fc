"""The figures of a study (error against wall time, the Pareto front marked) and of a sweep (the
headline against each varied setting)."""
from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from cases.figure_files import save_figure  # noqa: E402


def _finished(rows):
    return [r for r in rows if r["status"] == "finished" and math.isfinite(float(r["headline"]))]


def pareto_figure(rows, names, path):
    """Relative error of the headline against wall time, log-log; the front joined and labelled."""
    from cases.study import pareto
    done = [r for r in _finished(rows) if r.get("reference") != "yes" and float(r.get("error", "nan")) > 0]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    if done:
        ax.loglog([float(r["wall_s"]) for r in done], [float(r["error"]) for r in done], "o", color="0.6",
                  label="runs")
        front = pareto(rows)
        ax.loglog([float(r["wall_s"]) for r in front], [float(r["error"]) for r in front], "o-", color="C3",
                  label="Pareto front")
        for r in front:
            ax.annotate(r["key"], (float(r["wall_s"]), float(r["error"])), fontsize=7, xytext=(4, 4),
                        textcoords="offset points")
    name = next((r["headline_name"] for r in rows if r.get("headline_name")), "headline")
    ref = next((r["key"] for r in rows if r.get("reference") == "yes"), "?")
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel(f"relative error of {name} against {ref}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return save_figure(fig, path)


def sweep_figure(rows, names, path):
    """The headline against each varied setting (one panel each; the other settings as they were)."""
    done = _finished(rows)
    fig, axes = plt.subplots(1, len(names), figsize=(4.5 * len(names), 3.8), squeeze=False)
    name = next((r["headline_name"] for r in rows if r.get("headline_name")), "headline")
    for ax, n in zip(axes[0], names):
        try:
            pts = sorted((float(r[n]), float(r["headline"])) for r in done)
        except ValueError:  # a setting that is a word: the runs in table order
            labels = [r[n] for r in done]
            pts = [(k, float(r["headline"])) for k, r in enumerate(done)]
            ax.set_xticks(range(len(labels)), labels)
        if pts:
            ax.plot(*zip(*pts), "o-")
        ax.set_xlabel(n)
        ax.set_ylabel(name)
        ax.grid(True, alpha=0.3)
    return save_figure(fig, path)
