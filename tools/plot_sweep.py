#!/usr/bin/env python3
"""Figures of a breakout sweep (dembreak sweep, docs/user-guide.md "Sweeps") from its sweep.csv,
like the study's Figs. 9 and 10. Every stress is the far field the case's walls reached
(far_field_*_Pa: σH along x, σh along y, σv along z); a case on several seeds is one point, the
mean over its seeds with their standard deviation as error bars; a seed without a band counts as
L/r = 0 and is drawn at 0 with its own marker, and listed.

  lr_vs_stress_ratio.png       L/r against σH/σh, one line per (σh, σv)            (Fig. 9)
  bonds_vs_stress_difference.png  bonds broken after P against σH − σh             (Fig. 10a)
  crushed_vs_mean_stress.png   grains crushed after P (and in the band) against the mean stress (Fig. 10b)
  width_vs_stress.png          band width against σH, σh and σv, in mm and in mean grain diameters
  lr_vs_hole_radius.png        L/r against the hole radius a and against W/(2a), when the hole is swept
  metrics_vs_hole.png          broken bonds, crushed grains and band width against a and W/(2a), likewise

Usage: plot_sweep.py sweep.csv FOLDER [--quiet]"""
import csv
import math
import os
import statistics
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# The columns of sweep.csv after the parameters' (src/sweep/SweepTable.cpp, sweep_metric_columns).
METRICS = ["band_found", "length_m", "length_over_radius", "width_mean_m", "width_sd_m", "band_porosity",
           "band_porosity_before", "initial_porosity", "broken_bonds_tension", "broken_bonds_shear",
           "crushed_in_band", "crushed_total", "crushed_before_drilling", "orientation_deg", "far_field_x_Pa",
           "far_field_y_Pa", "far_field_z_Pa", "hole_radius_m", "threshold", "specimen_size_x_m",
           "specimen_size_y_m", "specimen_size_z_m", "mean_grain_diameter_m", "wall_clock_s", "folder"]
NO_BAND = dict(marker="x", color="tab:red", linestyle="none", markersize=8, markeredgewidth=1.8, zorder=5)


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def read(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
        header = reader.fieldnames or []
    for r in rows:
        r["found"] = r["band_found"] == "true"
        r["sH"], r["sh"], r["sv"] = (number(r[k]) / 1e6 for k in ("far_field_x_Pa", "far_field_y_Pa", "far_field_z_Pa"))
        lr = number(r["length_over_radius"])
        r["lr"] = lr if r["found"] and not math.isnan(lr) else 0.0
        r["bonds"] = number(r["broken_bonds_tension"]) + number(r["broken_bonds_shear"])
        r["a_mm"] = number(r["hole_radius_m"]) * 1e3
        r["W_over_2a"] = number(r["specimen_size_x_m"]) / (2 * number(r["hole_radius_m"]))
        r["H_mm"] = number(r.get("specimen_size_z_m")) * 1e3
        r["width_mm"] = number(r["width_mean_m"]) * 1e3 if r["found"] else math.nan
        r["width_d"] = number(r["width_mean_m"]) / number(r["mean_grain_diameter_m"]) if r["found"] else math.nan
    # The swept parameters' columns but the seed: a case's identity over its seeds.
    params = [c for c in header if c not in METRICS and c not in ("case", "seed")]
    return rows, params


def groups(rows, params):
    """Rows of the same case on different seeds, in the table's order."""
    out = {}
    for r in rows:
        out.setdefault(tuple(r[c] for c in params), []).append(r)
    return list(out.values())


def mean_sd(values):
    v = [x for x in values if not math.isnan(x)]
    if not v:
        return math.nan, 0.0
    return statistics.fmean(v), statistics.stdev(v) if len(v) > 1 else 0.0


def nominal_ratio(w_over_2a):
    """W/(2a) to the nearest 0.2 for a series label: the walls' distance at the end differs from
    the box's by the far field's strain (7.14–7.19 for the study's 7.2)."""
    return round(5 * w_over_2a) / 5


def series_key(g):
    """(σh, σv) to the MPa, mean over the seeds."""
    return (round(statistics.fmean(r["sh"] for r in g)), round(statistics.fmean(r["sv"] for r in g)))


def plot_series(ax, cases, x, y, key, label, colours, filled=True, line=True):
    """One line per series key: x and y are functions of a case's rows (its seeds)."""
    by_key = {}
    for g in cases:
        by_key.setdefault(key(g), []).append(g)
    for k in sorted(by_key):
        pts = []
        for g in by_key[k]:
            mx, _ = mean_sd([x(r) for r in g])
            my, sy = mean_sd([y(r) for r in g])
            if not (math.isnan(mx) or math.isnan(my)):
                pts.append((mx, my, sy, len(g)))
        if not pts:
            continue
        pts.sort()
        colour = colours.setdefault(k, f"C{len(colours) % 10}")
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], color=colour,
                    marker="o", markerfacecolor=colour if filled else "white", linestyle="-" if line else "none",
                    capsize=3, label=label(k))


def no_band_marks(ax, rows, x, listed):
    """Seeds without a band at L/r = 0, drawn apart and listed."""
    missing = [r for r in rows if not r["found"]]
    if missing:
        ax.plot([x(r) for r in missing], [0.0] * len(missing), label="no band (L/r = 0)", **NO_BAND)
        for r in missing:
            if r["case"] not in listed:
                listed.append(r["case"])
    return missing


def footer(fig, names, heading="no band (drawn at L/r = 0)"):
    """The cases without a band, listed under the axes; returns the height they take (a fraction
    of the figure) for tight_layout."""
    if not names:
        return 0.0
    shown = names[:12] + ([f"… and {len(names) - 12} more"] if len(names) > 12 else [])
    width_in, height_in = fig.get_size_inches()
    text = textwrap.fill(heading + ": " + ", ".join(shown), int(width_in / 0.056))
    fig.text(0.01, 0.01, text, fontsize=6.5, family="monospace", va="bottom", ha="left")
    return (text.count("\n") + 1) * 0.12 / height_in + 0.02


def y_from(ax, bottom, least_top=1.0):
    """The y axis from `bottom` (0, or just below it for the no-band marks at L/r = 0), with room
    above the highest point, and at least up to `least_top` (every case without a band)."""
    top = max(ax.get_ylim()[1], least_top)
    ax.set_ylim(bottom, top + 0.06 * (top - bottom))


def readable_x(ax, values):
    """A stress that was not swept spans a servo's tolerance: show it as the one value it is,
    not as a zoomed offset axis."""
    v = [x for x in values if not math.isnan(x)]
    ax.ticklabel_format(axis="x", useOffset=False)
    if v and max(v) - min(v) < 1.0:
        mid = round(statistics.fmean(v))
        ax.set_xlim(mid - 5, mid + 5)


def stress_label(k):
    return f"σh = {k[0]:g} MPa, σv = {k[1]:g} MPa"


def finish(fig, ax, path, title, listed=()):
    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout(rect=(0, footer(fig, list(listed)), 1, 1))
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return path


def main():
    args = [a for a in sys.argv[1:] if a != "--quiet"]
    quiet = "--quiet" in sys.argv[1:]
    if len(args) != 2:
        sys.exit(__doc__)
    rows, params = read(args[0])
    folder = args[1]
    os.makedirs(folder, exist_ok=True)
    cases = groups(rows, params)
    written, listed = [], []
    colours = {}

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    plot_series(ax, cases, lambda r: r["sH"] / r["sh"], lambda r: r["lr"], series_key, stress_label, colours)
    no_band_marks(ax, rows, lambda r: r["sH"] / r["sh"], listed)
    ax.set_xlabel("far-field stress ratio σH/σh")
    ax.set_ylabel("breakout length L/r")
    y_from(ax, -0.3)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    written.append(finish(fig, ax, os.path.join(folder, "lr_vs_stress_ratio.png"),
                          "breakout length against the stress ratio (Fig. 9)", listed))

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    plot_series(ax, cases, lambda r: r["sH"] - r["sh"], lambda r: r["bonds"], series_key,
                lambda k: stress_label(k) + ": all", colours)
    plot_series(ax, cases, lambda r: r["sH"] - r["sh"], lambda r: number(r["broken_bonds_tension"]), series_key,
                lambda k: stress_label(k) + ": tension", colours, filled=False)
    ax.set_xlabel("differential stress σH − σh [MPa]")
    ax.set_ylabel("bonds broken after the pre-drilling state")
    readable_x(ax, [r["sH"] - r["sh"] for r in rows])
    y_from(ax, 0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    written.append(finish(fig, ax, os.path.join(folder, "bonds_vs_stress_difference.png"),
                          "broken bonds against σH − σh (Fig. 10a)"))

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    mean_stress = lambda r: (r["sH"] + r["sh"] + r["sv"]) / 3  # noqa: E731
    plot_series(ax, cases, mean_stress, lambda r: number(r["crushed_total"]), series_key,
                lambda k: stress_label(k) + ": after P", colours)
    plot_series(ax, cases, mean_stress, lambda r: number(r["crushed_in_band"]) if r["found"] else 0.0, series_key,
                lambda k: stress_label(k) + ": in the band", colours, filled=False)
    ax.set_xlabel("far-field mean stress (σH + σh + σv)/3 [MPa]")
    ax.set_ylabel("grains crushed after the pre-drilling state")
    readable_x(ax, [mean_stress(r) for r in rows])
    y_from(ax, 0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    written.append(finish(fig, ax, os.path.join(folder, "crushed_vs_mean_stress.png"),
                          "crushed grains against the mean stress (Fig. 10b)"))

    fig, axes = plt.subplots(2, 3, figsize=(11, 6.5), sharey="row")
    for j, (k, name) in enumerate((("sH", "σH"), ("sh", "σh"), ("sv", "σv"))):
        for i, (y, unit) in enumerate((("width_mm", "band width [mm]"), ("width_d", "band width [mean grain diameters]"))):
            a = axes[i][j]
            banded = [[r for r in g if r["found"]] for g in cases]
            plot_series(a, [g for g in banded if g], lambda r, k=k: r[k], lambda r, y=y: r[y], series_key,
                        stress_label, colours, line=False)
            a.set_xlabel(f"{name} [MPa]")
            readable_x(a, [r[k] for r in rows if r["found"]])
            if j == 0:
                a.set_ylabel(unit)
            a.grid(alpha=0.3)
    bottom = footer(fig, [r["case"] for r in rows if not r["found"]], "no band, no width")
    if not any(r["found"] for r in rows):
        for a in axes.flat:
            a.text(0.5, 0.5, "no case has a band", transform=a.transAxes, ha="center", va="center", color="0.4")
    handles, labels = axes[0][0].get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, fontsize=8, loc="lower center", ncol=min(4, len(labels)),
                   bbox_to_anchor=(0.5, bottom))
    fig.suptitle("band width against each far-field stress (cases with a band)", fontsize=10)
    fig.tight_layout(rect=(0, bottom + (0.07 if handles else 0), 1, 1))
    path = os.path.join(folder, "width_vs_stress.png")
    fig.savefig(path, dpi=150)
    plt.close(fig)
    written.append(path)

    # The hole figures when the drilled radius or the specimen's width was swept. W is measured
    # between the walls at the end, which the far field moves by a few per cent (7 % in the runaway
    # 60/30/20 MPa case), so a width counts as swept only when the widths span more than 20 %.
    radii = {round(r["a_mm"], 3) for r in rows if not math.isnan(r["a_mm"])}
    widths = [number(r["specimen_size_x_m"]) for r in rows if not math.isnan(number(r["specimen_size_x_m"]))]
    widths_swept = bool(widths) and max(widths) > 1.2 * min(widths)
    if len(radii) > 1 or widths_swept:
        # Series over a (one per W/(2a) and slab) and over W/(2a) (one per a and slab).
        def by_ratio(g):
            return (nominal_ratio(statistics.fmean(r["W_over_2a"] for r in g)),
                    round(statistics.fmean(r["H_mm"] for r in g)))

        def by_radius(g):
            return (round(statistics.fmean(r["a_mm"] for r in g), 2), round(statistics.fmean(r["H_mm"] for r in g)))

        def ratio_label(k):
            return f"W/(2a) = {k[0]:g}, slab {k[1]:g} mm"

        def radius_label(k):
            return f"a = {k[0]:g} mm, slab {k[1]:g} mm"

        # A variable gets its panels where some series has two or more of its values: a sweep of
        # the hole at a fixed W/(2a) has no W/(2a) axis to plot against, and the converse.
        def swept(series_key, value):
            values = {}
            for g in cases:
                values.setdefault(series_key(g), set()).add(value(g))
            return any(len(v) > 1 for v in values.values())

        both = ((lambda r: r["a_mm"], "hole radius a [mm]", by_ratio, ratio_label, lambda g: by_radius(g)[0]),
                (lambda r: r["W_over_2a"], "specimen width over hole diameter W/(2a)", by_radius, radius_label,
                 lambda g: by_ratio(g)[0]))
        variables = [v for v in both if swept(v[2], v[4])] or [both[0]]
        against = ("the hole radius and the specimen width" if len(variables) == 2
                   else f"the {variables[0][1].split(' [')[0]}")
        fig, axes = plt.subplots(1, len(variables), figsize=(5.5 * len(variables) + 0.5, 4.5), squeeze=False)
        for ax, (x, xlabel, key, label, _) in zip(axes[0], variables):
            plot_series(ax, cases, x, lambda r: r["lr"], key, label, {})
            no_band_marks(ax, rows, x, listed)
            ax.set_xlabel(xlabel)
            y_from(ax, -0.3)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7, loc="best")
        axes[0][0].set_ylabel("breakout length L/r")
        fig.suptitle(f"breakout length against {against}", fontsize=10)
        fig.tight_layout(rect=(0, footer(fig, [r["case"] for r in rows if not r["found"]]), 1, 1))
        path = os.path.join(folder, "lr_vs_hole_radius.png")
        fig.savefig(path, dpi=150)
        plt.close(fig)
        written.append(path)

        # The other metrics against the same two variables: does the damage follow the hole's size
        # in grains (a) or the walls' distance in hole radii (W/(2a))?
        fig, axes = plt.subplots(len(variables), 3, figsize=(12, 3.5 * len(variables)), squeeze=False)
        metrics = ((lambda r: r["bonds"], "bonds broken after P"),
                   (lambda r: number(r["crushed_total"]), "grains crushed after P"),
                   (lambda r: r["width_mm"], "band width [mm] (bands only)"))
        for i, (x, xlabel, key, label, _) in enumerate(variables):
            for j, (y, ylabel) in enumerate(metrics):
                ax = axes[i][j]
                plot_series(ax, cases, x, y, key, label, {})
                ax.set_xlabel(xlabel, fontsize=8)
                ax.set_ylabel(ylabel, fontsize=8)
                y_from(ax, 0, least_top=0.0)
                ax.grid(alpha=0.3)
                if j == 0:
                    ax.legend(fontsize=7, loc="best")
        fig.suptitle(f"damage against {against} (mean and spread over seeds)", fontsize=10)
        fig.tight_layout()
        path = os.path.join(folder, "metrics_vs_hole.png")
        fig.savefig(path, dpi=150)
        plt.close(fig)
        written.append(path)

    if not quiet:
        for p in written:
            print(f"sweep: figure {p}")
        for name in listed:
            print(f"sweep: no band found: {name} (plotted at L/r = 0)")


if __name__ == "__main__":
    main()
