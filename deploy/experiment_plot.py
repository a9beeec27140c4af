#!/usr/bin/python3
"""Plots of a softloop experiment (called by softloop-experiment; Debian's python3-matplotlib, /usr/bin/python3).

Usage: experiment_plot.py RESULTS_DIR
Reads RESULTS_DIR/experiment.json (axes, metrics) and RESULTS_DIR/results.csv, and writes into RESULTS_DIR/plots/:
  METRIC-vs-AXIS.png      per axis: the metric against the axis' values, one line per phase and per combination of
                          the other axes (up to 12 lines), mean over the repeats with their min-max spread
  METRIC-AXIS1-AXIS2.png  with two or more axes: a heat map of the mean over the first two axes, one panel per
                          phase (and per value of the further axes, up to 12 panels)
  tip-INPUT.png           with an offline evaluation (Experiment.evaluation): per held-out input, the tip position
                          x, y, z [mm] over time: the ground-truth physics, each forward model's free run and, where
                          evaluated, the first-order physics (the CSVs of each training's evaluation folder); with
                          several trainings one file per training, tip-INPUT-KEY.png (the first 12)
Only rows of successful phases (ok = 1) with the metric set count; training phases are left out of the plots.
"""
import csv
import itertools
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def as_number(v):
    try:
        x = float(v.lstrip("x"))
        return x if math.isfinite(x) else None
    except ValueError:
        return None


def read_series(path, prefix):
    """t [s] and the tip's x, y, z [mm] from a softloop-learn export CSV: columns t_s, PREFIXx_m, PREFIXy_m,
    PREFIXz_m (empty cells, where a prediction is undefined, as NaN); None when the file is missing."""
    if not os.path.exists(path):
        return None
    rows = list(csv.DictReader(open(path)))
    cell = lambda r, c: float(r[c]) * 1e3 if r[c] != "" else float("nan")
    return [float(r["t_s"]) for r in rows], [[cell(r, prefix + c + "_m") for r in rows] for c in "xyz"]


def json_number(path, key):
    try:
        return json.load(open(path)).get(key)
    except (OSError, ValueError):
        return None


def training_label(rec, key):
    """The axis values shared by every point that uses the training, e.g. ", arm=x1.5"."""
    axes = [p["axes"] for p in rec.get("points", []) if p.get("training") == key]
    if not axes:
        return ""
    shared = {k: v for k, v in axes[0].items() if all(a.get(k) == v for a in axes)}
    return "".join(f", {k}={v}" for k, v in sorted(shared.items()))


def tip_plots(out, rec):
    ev = rec.get("evaluation") or {}
    forward = [m for m in ev.get("models", []) if m.startswith("forward")]
    trainings = [t for t in rec.get("trainings", []) if t.get("eval_dir") and t.get("eval_status") == "done"][:12]
    safe = lambda s: "".join(c if c.isalnum() or c in "-_." else "_" for c in s)
    for t in trainings:
        d = os.path.join(out, t["eval_dir"])
        for inp in ev.get("inputs", []):
            name = inp["name"]
            truth = read_series(os.path.join(d, name + ".csv"), "")
            if truth is None:
                continue
            lines = [("ground-truth physics", truth, dict(color="k", lw=2.0, alpha=0.6))]
            for i, m in enumerate(forward):
                s = read_series(os.path.join(d, f"{name}-{m}.csv"), "free_run_")
                rss = json_number(os.path.join(d, f"{name}-{m}.json"), "free_run_rss_m")
                if s is not None:
                    tag = f"{m} free run" + (f" (RSS {rss * 1e3:.3g} mm)" if rss is not None else "")
                    lines.append((tag, s, dict(color=f"C{i}", lw=1.2, ls="--")))
            if inp.get("first_order_physics"):
                s = read_series(os.path.join(d, f"{name}-physics1.csv"), "")
                rss = json_number(os.path.join(d, f"{name}-physics1.json"), "rss_m")
                if s is not None:
                    tag = "first-order physics" + (f" (RSS {rss * 1e3:.3g} mm)" if rss is not None else "")
                    lines.append((tag, s, dict(color="C3", lw=1.2, ls=":")))
            fig, axs = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
            for ax, c, k in zip(axs, "xyz", range(3)):
                for tag, (ts, xyz), style in lines:
                    ax.plot(ts, xyz[k], label=tag, **style)
                ax.set_ylabel(f"tip {c} [mm]")
                ax.grid(alpha=0.3)
            axs[0].legend(fontsize=7)
            axs[-1].set_xlabel("t [s]")
            fig.suptitle(f"{rec['name']}: tip position, input {name}{training_label(rec, t['key'])}", fontsize=9)
            fig.tight_layout()
            suffix = "" if len(trainings) == 1 else "-" + safe(t["key"])
            fig.savefig(os.path.join(out, "plots", f"tip-{safe(name)}{suffix}.png"), dpi=110)
            plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    rec = json.load(open(os.path.join(out, "experiment.json")))
    axes = [(a["name"], a["values"]) for a in rec["axes"]]
    metrics = rec.get("metrics") or ["rms_error_m"]
    rows = [r for r in csv.DictReader(open(os.path.join(out, "results.csv"))) if r["ok"] == "1" and r["kind"] != "train"]
    os.makedirs(os.path.join(out, "plots"), exist_ok=True)
    phases = list(dict.fromkeys(r["phase"] for r in rows))
    safe = lambda s: "".join(c if c.isalnum() or c in "-_." else "_" for c in s)
    scale = lambda m: (1e3, m[:-2] + " [mm]") if m.endswith("_m") else (1.0, m)

    tip_plots(out, rec)

    def values(metric, where):
        return [float(r[metric]) for r in rows if r.get(metric) and all(r[k] == v for k, v in where.items())]

    for metric in metrics:
        if not any(r.get(metric) for r in rows):
            continue
        k, label = scale(metric)
        for i, (name, levels) in enumerate(axes):
            others = [a for j, a in enumerate(axes) if j != i]
            numeric = all(as_number(v) is not None for v in levels)
            xs = [as_number(v) for v in levels] if numeric else list(range(len(levels)))
            fig, ax = plt.subplots(figsize=(7, 4))
            lines = 0
            for phase in phases:
                for combo in itertools.product(*[vals for _, vals in others]):
                    if lines >= 12:
                        break
                    where = {"phase": phase, **{n: v for (n, _), v in zip(others, combo)}}
                    mean, lo, hi, x_used = [], [], [], []
                    for x, level in zip(xs, levels):
                        v = values(metric, {**where, name: level})
                        if v:
                            mean.append(k * sum(v) / len(v))
                            lo.append(k * min(v))
                            hi.append(k * max(v))
                            x_used.append(x)
                    if not mean:
                        continue
                    tag = phase + "".join(f", {n}={v}" for (n, _), v in zip(others, combo))
                    line, = ax.plot(x_used, mean, marker="o", lw=1.2, label=tag)
                    ax.fill_between(x_used, lo, hi, color=line.get_color(), alpha=0.15)
                    lines += 1
            if lines == 0:
                plt.close(fig)
                continue
            if not numeric:
                ax.set_xticks(xs, levels)
            ax.set_xlabel(name)
            ax.set_ylabel(label)
            ax.set_title(f"{rec['name']}: {metric} against {name} (mean, min-max over repeats)", fontsize=9)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
            fig.tight_layout()
            fig.savefig(os.path.join(out, "plots", f"{safe(metric)}-vs-{safe(name)}.png"), dpi=110)
            plt.close(fig)
        if len(axes) < 2:
            continue
        (n1, v1), (n2, v2) = axes[0], axes[1]
        rest = axes[2:]
        panels = [(phase, combo) for phase in phases for combo in itertools.product(*[vals for _, vals in rest])][:12]
        cols = min(4, len(panels))
        nrows = math.ceil(len(panels) / cols)
        fig, grid = plt.subplots(nrows, cols, figsize=(3.8 * cols, 3.2 * nrows), squeeze=False)
        for ax, (phase, combo) in zip(grid.flat, panels):
            where = {"phase": phase, **{n: v for (n, _), v in zip(rest, combo)}}
            z = []
            for a in v1:
                row = []
                for b in v2:
                    v = values(metric, {**where, n1: a, n2: b})
                    row.append(k * sum(v) / len(v) if v else float("nan"))
                z.append(row)
            im = ax.imshow(z, origin="lower", aspect="auto", cmap="viridis")
            ax.set_xticks(range(len(v2)), v2, fontsize=7, rotation=45)
            ax.set_yticks(range(len(v1)), v1, fontsize=7)
            ax.set_xlabel(n2, fontsize=8)
            ax.set_ylabel(n1, fontsize=8)
            for (a, b), val in [((a, b), z[a][b]) for a in range(len(v1)) for b in range(len(v2))]:
                if math.isfinite(val):
                    ax.text(b, a, f"{val:.3g}", ha="center", va="center", color="w", fontsize=6)
            ax.set_title(phase + "".join(f", {n}={v}" for (n, _), v in zip(rest, combo)), fontsize=8)
            fig.colorbar(im, ax=ax, label=label)
        for ax in list(grid.flat)[len(panels):]:
            ax.axis("off")
        fig.suptitle(f"{rec['name']}: {metric}", fontsize=10)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "plots", f"{safe(metric)}-{safe(n1)}-{safe(n2)}.png"), dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    main()
