#!/usr/bin/env python3
"""Figures of an experiment report: draws what the CSV files that `nbvsc report` wrote into
REPORT_DIR say, into REPORT_DIR/figures/, each as PNG (200 dpi) and PDF, sized for a paper's
column width (3.5 in for one column, 7.2 in for two, 7-8 pt text). It aggregates nothing beyond
picking rows, except the quartiles of the box plots.

Reads (all in REPORT_DIR):
  curves.csv          scenario,planner,metric,t_s,n,mean,se   (metric: detected,
                      mean_accuracy_fitted; t_s on a 1 s grid; empty mean/se where n is 0)
  fruit_accuracy.csv  scenario,planner,seed,fruit_id,accuracy_fitted,accuracy_mesh
  iterations.csv      scenario,planner,seed,view,branch,planning_s
  paper.csv           metric,scenario,planner,mean,se,source   (rows of metric planning_time
                      give the paper's mean planning time per iteration; others are ignored)
  meta.json           {"commit", "machine", "date", "experiment", "trials"} for the footer line
  sweep.json          (a sweep only) {"axes": [{"key", "values", "reference"}], "reference_grid",
                      "metrics", "grid_planners"}; with it the three figures above show only the
                      paper's setting and the planners without the grid, and cells.csv
                      (scenario,planner,grid,metric,n,mean) gives the heatmaps

Writes (in REPORT_DIR/figures/, .png and .pdf each):
  curves          detected fruits (top) and mean volume accuracy (bottom) over plan length, one
                  column per scenario, mean +- SE per planner (curves.csv)
  planning_time   box plots of the planning time per iteration, log scale, with the paper's
                  mean as a marker (iterations.csv, paper.csv)
  fruit_accuracy  per-fruit volume accuracy (fitted), jittered points and a box per planner,
                  clipped to [-100, 100] % with the runaway fits marked (fruit_accuracy.csv)
  sweep_<metric>  (a sweep only) per planner with the grid and pair of axes, a heatmap of the
                  cell means, the other axes at the paper's setting (cells.csv, sweep.json)

A figure whose input is missing or has no rows is skipped with a warning on stderr. The written
paths are printed on stdout.

usage: report-figures.py REPORT_DIR
exit:  0 on success, 2 when REPORT_DIR or REPORT_DIR/curves.csv is missing, 1 when a CSV file
       lacks a column or holds a cell that is not a number
needs: the Debian packages python3-matplotlib and python3-numpy
"""
import csv
import json
import math
import os
import re
import sys
import zlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

ONE_COLUMN_IN = 3.5
TWO_COLUMN_IN = 7.2
DPI = 200

PLANNER_NAMES = {"nbvsc": "NBV-SC", "rvp": "RVP", "rvp_vpd": "RVP+VPD"}
# Okabe-Ito colours (distinguishable with colour-vision deficiencies), fixed per planner.
PLANNER_COLOURS = {"nbvsc": "#0072B2", "rvp": "#E69F00", "rvp_vpd": "#009E73"}
# Unknown planners get one of these, chosen by a stable hash of the id (same in every figure).
OTHER_COLOURS = ["#CC79A7", "#D55E00", "#56B4E9", "#F0E442", "#000000", "#999999"]

CURVES_NOTE = (
    "Each trial held at its last view's value on a 1 s grid; mean \u00b1 SE over the trials with a "
    "value (accuracy is undefined before a trial's first detection)."
)

STYLE = {
    "font.size": 7,
    "axes.titlesize": 7.5,
    "axes.labelsize": 7,
    "xtick.labelsize": 6.5,
    "ytick.labelsize": 6.5,
    "legend.fontsize": 6.5,
    "axes.linewidth": 0.6,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "xtick.minor.width": 0.4,
    "ytick.minor.width": 0.4,
    "xtick.major.size": 2.5,
    "ytick.major.size": 2.5,
    "xtick.minor.size": 1.5,
    "ytick.minor.size": 1.5,
    "lines.linewidth": 1.0,
    "grid.linewidth": 0.4,
    "grid.alpha": 0.4,
    "pdf.fonttype": 42,
    "ps.fonttype": 42,
    "savefig.dpi": DPI,
}

FOOTER_FONT_PT = 5.5
FOOTER_LINE_IN = 0.11


class InputError(Exception):
    """A CSV file that lacks a column or holds a cell that is not a number."""


def warn(message):
    print("report-figures: warning: " + message, file=sys.stderr)


def planner_name(planner):
    return PLANNER_NAMES.get(planner, planner)


def planner_colour(planner):
    if planner in PLANNER_COLOURS:
        return PLANNER_COLOURS[planner]
    return OTHER_COLOURS[zlib.crc32(planner.encode()) % len(OTHER_COLOURS)]


def scenario_name(scenario):
    match = re.fullmatch(r"scenario(\d+)", scenario)
    return "Scenario " + match.group(1) if match else scenario


def number(text):
    """A cell as a float; an empty cell is NaN."""
    text = text.strip()
    return float(text) if text else math.nan


def read_csv(path, columns):
    """The rows of a CSV file as dicts; raises InputError when a column is missing."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in columns if c not in (reader.fieldnames or [])]
        if missing:
            raise InputError("%s lacks the column(s) %s" % (path, ", ".join(missing)))
        return list(reader)


def numbers(path, rows, column):
    """The column of the rows as a float array (NaN where empty)."""
    try:
        return np.array([number(r[column]) for r in rows], dtype=float)
    except ValueError as error:
        raise InputError("%s: column %s: %s" % (path, column, error))


def read_meta(report_dir):
    """The footer line from meta.json, or None (with a warning) when it is missing."""
    path = os.path.join(report_dir, "meta.json")
    if not os.path.isfile(path):
        warn("%s is missing; the figures have no footer" % path)
        return None
    try:
        with open(path) as f:
            meta = json.load(f)
    except (OSError, ValueError) as error:
        warn("cannot read %s (%s); the figures have no footer" % (path, error))
        return None
    if not isinstance(meta, dict):
        warn("%s is not a JSON object; the figures have no footer" % path)
        return None
    fields = [str(meta.get(k, "?")) for k in ("experiment", "trials", "commit", "machine", "date")]
    return "%s, %s trials, commit %s, %s, %s" % tuple(fields)


def top_legend(fig, handles, labels=None, handlelength=1.5):
    """A legend above the axes, in as many columns as fit the figure's width; returns its height
    in inches (the space to leave at the top)."""
    if labels is None:
        labels = [h.get_label() for h in handles]
    renderer = fig.canvas.get_renderer()
    for ncol in range(len(handles), 0, -1):
        legend = fig.legend(
            handles,
            labels,
            loc="upper center",
            ncol=ncol,
            frameon=False,
            handlelength=handlelength,
            columnspacing=1.0,
            borderaxespad=0.2,
            bbox_to_anchor=(0.5, 1.0),
        )
        extent = legend.get_window_extent(renderer)
        if extent.width <= 0.98 * fig.bbox.width or ncol == 1:
            return extent.height / fig.dpi
        legend.remove()


def layout(fig, footer_lines, top_in):
    """Fits the axes between the legend space at the top and the footer lines at the bottom."""
    height = fig.get_figheight()
    bottom = (len(footer_lines) * FOOTER_LINE_IN + 0.04) / height
    top = 1.0 - top_in / height
    fig.tight_layout(rect=(0.0, bottom, 1.0, top), pad=0.3, h_pad=0.6, w_pad=0.6)
    draw_footer(fig, footer_lines)


def draw_footer(fig, footer_lines):
    """The footer lines at the bottom of the figure, the last one lowest."""
    height = fig.get_figheight()
    for i, line in enumerate(reversed(footer_lines)):
        fig.text(
            0.5,
            (0.02 + i * FOOTER_LINE_IN) / height,
            line,
            ha="center",
            va="bottom",
            fontsize=FOOTER_FONT_PT,
            color="0.45",
        )


def save(fig, report_dir, name, written):
    figures = os.path.join(report_dir, "figures")
    os.makedirs(figures, exist_ok=True)
    for extension in ("png", "pdf"):
        path = os.path.join(figures, "%s.%s" % (name, extension))
        # No creation date in the PDF: the same CSV files give the same bytes.
        metadata = {"CreationDate": None} if extension == "pdf" else None
        fig.savefig(path, dpi=DPI, metadata=metadata)
        written.append(path)
    plt.close(fig)


def panel_width(n_panels):
    return ONE_COLUMN_IN if n_panels <= 2 else TWO_COLUMN_IN


def panel_row(n_panels, height_in):
    """One row of panels (one per scenario) sharing their y axis."""
    return plt.subplots(
        1, n_panels, figsize=(panel_width(n_panels), height_in), squeeze=False, sharey="row"
    )


def read_sweep(report_dir):
    """sweep.json (an experiment with a grid), or None without one."""
    path = os.path.join(report_dir, "sweep.json")
    if not os.path.isfile(path):
        return None
    try:
        with open(path) as f:
            sweep = json.load(f)
    except (OSError, ValueError) as error:
        raise InputError("cannot read %s (%s)" % (path, error))
    for key in ("axes", "reference_grid", "metrics", "grid_planners"):
        if key not in sweep:
            raise InputError("%s lacks the key %s" % (path, key))
    if not sweep["reference_grid"]:
        warn(
            "%s: the paper's setting is no grid point; the curves, planning time and accuracy "
            "figures show only the planners without the grid" % path
        )
    return sweep


def at_reference(rows, grids):
    """In a sweep (grids not None), the rows of the planners without the grid and of the paper's
    setting; all rows otherwise."""
    if grids is None:
        return rows
    return [r for r in rows if r.get("grid", "") in grids]


def short_key(key):
    return key.rsplit(".", 1)[-1]


def short_value(text):
    """A grid value for a label: a number to 3 significant digits, other text as it is."""
    try:
        return "%.3g" % float(text)
    except ValueError:
        return text


def draw_sweep(report_dir, footer, written, sweep):
    """One figure per metric: for each planner with the grid (rows) and each pair of axes
    (columns), a heatmap of the cell means over the two axes, the other axes at the paper's
    setting; one colour scale per figure, the paper's setting outlined."""
    path = os.path.join(report_dir, "cells.csv")
    rows = read_csv(path, ["scenario", "planner", "grid", "metric", "n", "mean"])
    axes_info = sweep["axes"]
    reference = [a["reference"] for a in axes_info]
    if len(axes_info) == 1:
        pairs = [(0, None)]
    else:
        pairs = [(i, j) for i in range(len(axes_info)) for j in range(i + 1, len(axes_info))]
    if any(not r for r in reference) and len(axes_info) > 2:
        warn("%s: the paper's setting is no grid point; no sweep heatmaps" % path)
        return
    scenarios = sorted({r["scenario"] for r in rows if r["grid"]})
    panels = [(p, s) for s in scenarios for p in sweep["grid_planners"]]
    means = {}
    for r, m in zip(rows, numbers(path, rows, "mean")):
        means[(r["metric"], r["scenario"], r["planner"], r["grid"])] = m

    labels = dict(zip(sweep["metrics"], sweep.get("metric_labels", [])))

    def grid_of(values):
        return ";".join("%s=%s" % (a["key"], v) for a, v in zip(axes_info, values))

    for metric in sweep["metrics"]:
        if not any(r["metric"] == metric for r in rows):
            warn("%s has no rows of %s; no sweep heatmap of it" % (path, metric))
            continue
        fig, axs = plt.subplots(
            len(panels),
            len(pairs),
            figsize=(TWO_COLUMN_IN if len(pairs) > 1 else ONE_COLUMN_IN, 1.9 * len(panels) + 0.3),
            squeeze=False,
        )
        matrices = []
        for planner, scenario in panels:
            for a, b in pairs:
                va = axes_info[a]["values"]
                vb = axes_info[b]["values"] if b is not None else [None]
                matrix = np.full((len(va), len(vb)), math.nan)
                for i, x in enumerate(va):
                    for j, y in enumerate(vb):
                        values = list(reference)
                        values[a] = x
                        if b is not None:
                            values[b] = y
                        matrix[i, j] = means.get(
                            (metric, scenario, planner, grid_of(values)), math.nan
                        )
                matrices.append(matrix)
        finite = np.concatenate([m[np.isfinite(m)] for m in matrices])
        if finite.size == 0:
            warn("%s: no values of %s at the sweep's grid points; no heatmap" % (path, metric))
            plt.close(fig)
            continue
        lo, hi = float(finite.min()), float(finite.max())
        if hi <= lo:
            lo, hi = lo - 0.5, hi + 0.5
        image = None
        k = 0
        for row, (planner, scenario) in enumerate(panels):
            for column, (a, b) in enumerate(pairs):
                ax = axs[row][column]
                matrix = matrices[k]
                k += 1
                image = ax.imshow(
                    matrix, cmap="viridis", vmin=lo, vmax=hi, origin="lower", aspect="auto"
                )
                va = axes_info[a]["values"]
                vb = axes_info[b]["values"] if b is not None else [""]
                for i in range(len(va)):
                    for j in range(len(vb)):
                        value = matrix[i, j]
                        text = "n/a" if not math.isfinite(value) else "%.3g" % value
                        shade = (value - lo) / (hi - lo) if math.isfinite(value) else 0.0
                        ax.text(
                            j,
                            i,
                            text,
                            ha="center",
                            va="center",
                            fontsize=5.5,
                            color="black" if shade > 0.6 else "white",
                        )
                ref_i = va.index(reference[a]) if reference[a] in va else None
                ref_j = (
                    vb.index(reference[b])
                    if b is not None and reference[b] in vb
                    else (0 if b is None else None)
                )
                if ref_i is not None and ref_j is not None:
                    ax.add_patch(
                        matplotlib.patches.Rectangle(
                            (ref_j - 0.5, ref_i - 0.5), 1, 1, fill=False, edgecolor="red", lw=1.0
                        )
                    )
                ax.set_yticks(range(len(va)))
                ax.set_yticklabels([short_value(v) for v in va])
                ax.set_ylabel(short_key(axes_info[a]["key"]))
                if b is not None:
                    ax.set_xticks(range(len(vb)))
                    ax.set_xticklabels([short_value(v) for v in vb])
                    ax.set_xlabel(short_key(axes_info[b]["key"]))
                else:
                    ax.set_xticks([])
                fixed = [
                    "%s %s" % (short_key(axes_info[c]["key"]), short_value(reference[c]))
                    for c in range(len(axes_info))
                    if c != a and c != b
                ]
                title = planner_name(planner)
                if len(scenarios) > 1:
                    title += ", " + scenario_name(scenario)
                if fixed:
                    title += " (" + ", ".join(fixed) + ")"
                ax.set_title(title)
        ns = [int(r["n"]) for r in rows if r["metric"] == metric and r["grid"] and r["n"]]
        n_text = (
            "n/a"
            if not ns
            else (str(min(ns)) if min(ns) == max(ns) else "%d-%d" % (min(ns), max(ns)))
        )
        notes = [
            "Cell means over the trials (n = %s per cell); the other axes at the paper's setting "
            "(outlined in red)." % n_text
        ]
        footer_lines = notes + ([footer] if footer else [])
        height, width = fig.get_figheight(), fig.get_figwidth()
        left, right = 0.55 / width, 1.0 - 1.2 / width
        bottom = (len(footer_lines) * FOOTER_LINE_IN + 0.45) / height
        top = 1.0 - 0.22 / height
        fig.subplots_adjust(
            left=left, right=right, top=top, bottom=bottom, hspace=0.75, wspace=0.55
        )
        cax = fig.add_axes([right + 0.45 / width, bottom, 0.1 / width, top - bottom])
        fig.colorbar(image, cax=cax).set_label(labels.get(metric, metric))
        draw_footer(fig, footer_lines)
        save(fig, report_dir, "sweep_" + metric, written)


def draw_curves(report_dir, footer, written, grids):
    path = os.path.join(report_dir, "curves.csv")
    rows = at_reference(
        read_csv(path, ["scenario", "planner", "metric", "t_s", "n", "mean", "se"]), grids
    )
    metrics = [
        ("detected", "Detected fruits", 1.0),
        ("mean_accuracy_fitted", "Mean volume accuracy [%]", 100.0),
    ]
    rows = [r for r in rows if r["metric"] in {m for m, _, _ in metrics}]
    if not rows:
        warn("%s has no rows of the metrics detected or mean_accuracy_fitted; no curves" % path)
        return
    scenarios = sorted({r["scenario"] for r in rows})
    planners = sorted({r["planner"] for r in rows})
    fig, axes = plt.subplots(
        2,
        len(scenarios),
        figsize=(TWO_COLUMN_IN, 4.0),
        squeeze=False,
        sharex="col",
    )
    for row, (metric, label, scale) in enumerate(metrics):
        for column, scenario in enumerate(scenarios):
            ax = axes[row][column]
            for planner in planners:
                key = (scenario, planner, metric)
                picked = [r for r in rows if (r["scenario"], r["planner"], r["metric"]) == key]
                if not picked:
                    continue
                t = numbers(path, picked, "t_s")
                order = np.argsort(t, kind="stable")
                t = t[order]
                mean = numbers(path, picked, "mean")[order] * scale
                se = numbers(path, picked, "se")[order] * scale
                colour = planner_colour(planner)
                ax.fill_between(t, mean - se, mean + se, color=colour, alpha=0.2, lw=0)
                ax.plot(t, mean, color=colour, label=planner_name(planner))
            ax.grid(True)
            ax.margins(x=0)
            if row == 0:
                ax.set_title(scenario_name(scenario))
            else:
                ax.set_xlabel("Plan length [s]")
            if column == 0:
                ax.set_ylabel(label)
    handles = [
        (Line2D([], [], color=planner_colour(p)), Patch(color=planner_colour(p), alpha=0.2, lw=0))
        for p in planners
    ]
    legend_in = top_legend(
        fig, handles, [planner_name(p) + " (mean \u00b1 SE)" for p in planners], handlelength=1.8
    )
    layout(fig, [CURVES_NOTE] + ([footer] if footer else []), top_in=legend_in + 0.02)
    save(fig, report_dir, "curves", written)


def paper_planning_means(report_dir):
    """{(scenario, planner): mean planning time per iteration [s]} from paper.csv."""
    path = os.path.join(report_dir, "paper.csv")
    if not os.path.isfile(path):
        warn("%s is missing; the planning time figure has no paper means" % path)
        return {}
    rows = read_csv(path, ["metric", "scenario", "planner", "mean"])
    rows = [r for r in rows if r["metric"] == "planning_time"]
    means = numbers(path, rows, "mean")
    return {
        (r["scenario"], r["planner"]): m for r, m in zip(rows, means) if math.isfinite(m) and m > 0
    }


def draw_planning_time(report_dir, footer, written, grids):
    path = os.path.join(report_dir, "iterations.csv")
    if not os.path.isfile(path):
        warn("%s is missing; no planning time figure" % path)
        return
    rows = at_reference(read_csv(path, ["scenario", "planner", "planning_s"]), grids)
    times = numbers(path, rows, "planning_s")
    keep = np.isfinite(times) & (times > 0)
    if not keep.all():
        warn("%s: %d row(s) without a positive planning_s left out" % (path, (~keep).sum()))
    rows = [r for r, k in zip(rows, keep) if k]
    times = times[keep]
    if not rows:
        warn("%s has no rows; no planning time figure" % path)
        return
    paper = paper_planning_means(report_dir)
    scenarios = sorted({r["scenario"] for r in rows})
    fig, axes = panel_row(len(scenarios), 2.4)
    any_paper = False
    for column, scenario in enumerate(scenarios):
        ax = axes[0][column]
        in_scenario = [i for i, r in enumerate(rows) if r["scenario"] == scenario]
        planners = sorted({rows[i]["planner"] for i in in_scenario})
        data = [times[[i for i in in_scenario if rows[i]["planner"] == p]] for p in planners]
        positions = np.arange(1, len(planners) + 1)
        boxes = ax.boxplot(
            data,
            positions=positions,
            widths=0.55,
            patch_artist=True,
            medianprops={"color": "black", "lw": 0.9},
            whiskerprops={"lw": 0.7},
            capprops={"lw": 0.7},
            boxprops={"lw": 0.7},
            flierprops={"marker": "o", "markersize": 1.5, "markeredgewidth": 0.4, "alpha": 0.6},
        )
        for patch, flier, planner in zip(boxes["boxes"], boxes["fliers"], planners):
            patch.set_facecolor(planner_colour(planner))
            patch.set_alpha(0.55)
            flier.set_markeredgecolor(planner_colour(planner))
        for position, planner in zip(positions, planners):
            if (scenario, planner) in paper:
                any_paper = True
                ax.plot(
                    [position],
                    [paper[(scenario, planner)]],
                    marker="D",
                    markersize=3.5,
                    color="black",
                    markeredgecolor="white",
                    markeredgewidth=0.4,
                    linestyle="none",
                    zorder=5,
                )
        ax.set_yscale("log")
        ax.set_xticks(positions)
        ax.set_xticklabels([planner_name(p) for p in planners])
        ax.set_xlim(0.4, len(planners) + 0.6)
        ax.set_title(scenario_name(scenario))
        ax.grid(True, axis="y", which="major")
        if column == 0:
            ax.set_ylabel("Planning time per iteration [s]")
    handles = [
        Patch(facecolor="0.7", edgecolor="black", lw=0.7, label="quartiles, median"),
        Line2D([], [], color="black", lw=0.7, label="whiskers 1.5 IQR, outliers"),
    ]
    if any_paper:
        handles.append(
            Line2D(
                [],
                [],
                marker="D",
                markersize=3.5,
                color="black",
                markeredgecolor="white",
                markeredgewidth=0.4,
                linestyle="none",
                label="paper mean",
            )
        )
    legend_in = top_legend(fig, handles)
    layout(fig, [footer] if footer else [], top_in=legend_in + 0.02)
    save(fig, report_dir, "planning_time", written)


def draw_fruit_accuracy(report_dir, footer, written, grids):
    path = os.path.join(report_dir, "fruit_accuracy.csv")
    if not os.path.isfile(path):
        warn("%s is missing; no fruit accuracy figure" % path)
        return
    rows = at_reference(read_csv(path, ["scenario", "planner", "accuracy_fitted"]), grids)
    accuracy = numbers(path, rows, "accuracy_fitted") * 100.0
    keep = np.isfinite(accuracy)
    rows = [r for r, k in zip(rows, keep) if k]
    accuracy = accuracy[keep]
    if not rows:
        warn("%s has no rows with an accuracy_fitted; no fruit accuracy figure" % path)
        return
    low, high = -100.0, 100.0
    rng = np.random.default_rng(0)
    scenarios = sorted({r["scenario"] for r in rows})
    fig, axes = panel_row(len(scenarios), 2.6)
    clipped = set()
    for column, scenario in enumerate(scenarios):
        ax = axes[0][column]
        in_scenario = [i for i, r in enumerate(rows) if r["scenario"] == scenario]
        planners = sorted({rows[i]["planner"] for i in in_scenario})
        tick_labels = []
        for position, planner in enumerate(planners, start=1):
            values = accuracy[[i for i in in_scenario if rows[i]["planner"] == planner]]
            colour = planner_colour(planner)
            ax.boxplot(
                [values],
                positions=[position],
                widths=0.6,
                showfliers=False,
                medianprops={"color": colour, "lw": 1.0},
                whiskerprops={"color": colour, "lw": 0.7},
                capprops={"color": colour, "lw": 0.7},
                boxprops={"color": colour, "lw": 0.7},
                zorder=3,
            )
            jitter = position + rng.uniform(-0.18, 0.18, size=len(values))
            inside = (values >= low) & (values <= high)
            below = values < low
            above = values > high
            ax.scatter(
                jitter[inside],
                values[inside],
                s=2.5,
                color=colour,
                alpha=0.55,
                linewidths=0,
                zorder=2,
            )
            for mask, y, marker in ((below, low, "v"), (above, high, "^")):
                if mask.any():
                    clipped.add(marker)
                    ax.scatter(
                        jitter[mask],
                        np.full(mask.sum(), y),
                        s=7,
                        marker=marker,
                        color=colour,
                        edgecolors="black",
                        linewidths=0.3,
                        clip_on=False,
                        zorder=4,
                    )
            label = planner_name(planner)
            if below.any():
                label += "\n%d < \u2212100 %%" % below.sum()
            if above.any():
                label += "\n%d > 100 %%" % above.sum()
            tick_labels.append(label)
        ax.axhline(80.0, color="0.3", lw=0.7, ls="--", zorder=1)
        ax.set_ylim(low - 4.0, high + 4.0)
        ax.set_yticks([-100, -50, 0, 50, 80, 100])
        ax.set_xticks(np.arange(1, len(planners) + 1))
        ax.set_xticklabels(tick_labels)
        ax.set_xlim(0.4, len(planners) + 0.6)
        ax.set_title(scenario_name(scenario))
        ax.grid(True, axis="y")
        if column == 0:
            ax.set_ylabel("Volume accuracy per fruit [%]")
    handles = [
        Line2D([], [], marker="o", color="0.4", markersize=2, linestyle="none", label="fruit"),
        Patch(facecolor="none", edgecolor="0.4", lw=0.7, label="quartiles, median"),
        Line2D([], [], color="0.3", lw=0.7, ls="--", label="80 %"),
    ]
    for marker, label in (("v", "below \u2212100 %"), ("^", "above 100 %")):
        if marker in clipped:
            handles.append(
                Line2D(
                    [],
                    [],
                    marker=marker,
                    color="0.4",
                    markeredgecolor="black",
                    markeredgewidth=0.3,
                    markersize=3,
                    linestyle="none",
                    label=label + " (at the limit)",
                )
            )
    legend_in = top_legend(fig, handles)
    notes = ["Fitted volume per detected fruit at the end of each trial."]
    layout(fig, notes + ([footer] if footer else []), top_in=legend_in + 0.02)
    save(fig, report_dir, "fruit_accuracy", written)


def main(args):
    if len(args) != 1 or args[0].startswith("-"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    report_dir = args[0]
    if not os.path.isdir(report_dir):
        print("report-figures: error: %s is not a directory" % report_dir, file=sys.stderr)
        return 2
    if not os.path.isfile(os.path.join(report_dir, "curves.csv")):
        print(
            "report-figures: error: %s has no curves.csv (written by `nbvsc report`)" % report_dir,
            file=sys.stderr,
        )
        return 2
    plt.rcParams.update(STYLE)
    footer = read_meta(report_dir)
    written = []
    try:
        sweep = read_sweep(report_dir)
        grids = None if sweep is None else {"", sweep["reference_grid"]}
        draw_curves(report_dir, footer, written, grids)
        draw_planning_time(report_dir, footer, written, grids)
        draw_fruit_accuracy(report_dir, footer, written, grids)
        if sweep is not None:
            draw_sweep(report_dir, footer, written, sweep)
    except InputError as error:
        print("report-figures: error: %s" % error, file=sys.stderr)
        return 1
    finally:
        for path in written:
            print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
