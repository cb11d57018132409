#!/usr/bin/env python3
"""Regenerates the breakout tables of README.md and docs/breakout.md from run folders, so that no
number in them is typed by hand. Each generated table sits between two markers in the file,

  <!-- table:NAME -->
  ...
  <!-- end:NAME -->

and is replaced in place. NAME is one of the tables below; each names the folder it reads.

  breakout_tables.py FILE [FILE ...] [--quick DIR] [--slab12 DIR] [--full DIR] [--genesis DIR]
                     [--hydrostatic DIR] [--triaxial RUN_DIR]

  full-scale        the base case at full scale, seed by seed and their mean, beside the study's
                    numbers and the study's literal crushing rule (--full: a sensitivity.py
                    folder of examples/sensitivity/full.toml)
  sensitivity-quick, sensitivity-slab12, genesis, hydrostatic
                    the sensitivity tables of examples/sensitivity/*.toml (tools/sensitivity.py)
  triaxial          the triaxial tests of examples/castlegate-triaxial.toml (--triaxial: its run folder)
  wall-touch        the base runs analysed again with wall_touch 5 and 7 mm (--reanalysis: a folder of
                    examples/breakout-reanalyse.toml runs named base-SEED-wtMM, beside --full's base)
"""
import argparse
import json
import pathlib
import re
import statistics
import sys
import tomllib

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import sensitivity  # noqa: E402

# The study's numbers (its "Numerical results"; docs/model.md §10.2).
STUDY = {"particles": 89538, "porosity": 0.34, "L_mm": 43.0, "L_over_r": 3.44, "width": "7 ± 2",
         "band_phi": 0.325, "bonds_total": 310, "crushed_in_band": 1484}


def run_data(run: pathlib.Path) -> dict | None:
    m = sensitivity.seed_metrics(run)
    if m is None:
        return None
    s = json.loads((run / "summary.json").read_text())
    b = s["breakout"]
    timing = json.loads((run / "timing.json").read_text())
    m["seconds_by_stage"] = {t["name"]: t["seconds"] for t in timing}
    m["L_mm"] = b["length_m"] * 1e3 if m["band_found"] else None
    m["L_plus_mm"] = b["length_plus_m"] * 1e3 if m["band_found"] and b.get("length_plus_m") else None
    m["L_minus_mm"] = b["length_minus_m"] * 1e3 if m["band_found"] and b.get("length_minus_m") else None
    m["band_phi_before"] = b.get("band_porosity_before") if m["band_found"] else None
    m["initial_porosity"] = b["initial_porosity"]
    m["initial_interior_porosity"] = b.get("initial_interior_porosity")
    m["bonds_tension_after"] = b["broken_bonds_tension"]
    m["bonds_shear_after"] = b["broken_bonds_shear"]
    m["bonds_tension_total"] = b["whole_run"]["tension"]
    m["bonds_shear_total"] = b["whole_run"]["shear"]
    m["crushed_total"] = b["whole_run"]["crushed"]
    m["crushed_before"] = b["whole_run"]["crushed"] - b["crushed_total"]
    m["mean_diameter_mm"] = None
    sd = s.get("specimen", {}).get("size_distribution", {})
    if sd.get("equivalent_radius_m"):
        m["mean_diameter_mm"] = 2e3 * sd["equivalent_radius_m"]
    m["revision"] = m.get("revision") or s.get("build", {}).get("git_revision")
    return m


def num(v, digits=2):
    return "–" if v is None else (f"{v:.{digits}f}" if isinstance(v, float) else str(v))


def mean_sd(values, digits=2):
    vals = [v for v in values if v is not None]
    if not vals:
        return "–"
    if len(vals) == 1:
        return f"{vals[0]:.{digits}f}"
    return f"{statistics.mean(vals):.{digits}f} ± {statistics.stdev(vals):.{digits}f}"


def full_scale(full: pathlib.Path) -> str:
    spec = tomllib.loads((ROOT / "examples/sensitivity/full.toml").read_text())
    seeds = [int(s) for s in spec["seeds"]]
    default = spec.get("default_row", spec["rows"][0]["name"])
    literal = spec.get("literal_row", "study")
    cases = [(f"seed {seed}", run_data(full / default / f"seed-{seed}")) for seed in seeds]
    cases = [(k, v) for k, v in cases if v is not None]
    lit = [(f"study's rule, seed {seed}", run_data(full / literal / f"seed-{seed}")) for seed in seeds]
    lit = [(k, v) for k, v in lit if v is not None][:1]
    controls = {seed: run_data(full / "controls" / "default" / f"seed-{seed}") for seed in seeds}
    cols = cases + lit
    ds = [v for _, v in cases]

    def width(v):
        return f"{v['width_mm']:.1f} ± {v['width_sd_mm']:.1f}" if v["band_found"] and v["width_mm"] is not None else "–"

    def scaled_band_target(v):
        return round(STUDY["crushed_in_band"] * v["particles_P"] / STUDY["particles"])

    rows = [
        ("particles in P / P's porosity (walls' volume) / interior",
         lambda v: f"{v['particles_P']} / {v['initial_porosity']:.4f} / {num(v['initial_interior_porosity'], 4)}",
         f"{STUDY['particles']} / {STUDY['porosity']} / –", None),
        ("grains crushed before drilling", lambda v: f"{v['crushed_before']} ({100 * v['crushed_before_fraction']:.1f} %)",
         "–", lambda: mean_sd([100 * v["crushed_before_fraction"] for v in ds], 1) + " %"),
        ("largest Δφ in the window / Δφ_th (2 × the control's)",
         lambda v: f"{v['max_dphi_window']:.4f} / {v['threshold']:.4f}", "–", None),
        ("band (§9 porosity rule)", lambda v: "found, both sides" if v["band_found"] and v["sides"] == 2
         else ("found, one side" if v["band_found"] else "none"), "fracture-like, along σh", None),
        ("L (mm): mean of L₊, L₋", lambda v: f"{num(v['L_mm'], 1)} ({num(v['L_plus_mm'], 1)}, {num(v['L_minus_mm'], 1)})",
         f"{STUDY['L_mm']:.0f}", lambda: mean_sd([v["L_mm"] for v in ds], 1)),
        ("L/r", lambda v: num(v["L_over_r"]), f"{STUDY['L_over_r']}", lambda: mean_sd([v["L_over_r"] for v in ds])),
        ("width (mm), mean ± sd over stations", width, STUDY["width"],
         lambda: mean_sd([v["width_mm"] for v in ds if v["band_found"]], 1)),
        ("width in mean grain diameters", lambda v: num(v["width_mm"] / v["mean_diameter_mm"], 1)
         if v["band_found"] and v["width_mm"] and v["mean_diameter_mm"] else "–", "–", None),
        ("band φ / same cells in P / specimen φ",
         lambda v: f"{num(v['band_phi'], 4)} / {num(v['band_phi_before'], 4)} / {v['initial_porosity']:.4f}"
         if v["band_found"] else "–", f"{STUDY['band_phi']} / – / {STUDY['porosity']}", None),
        ("band φ − same cells in P (compaction < 0)", lambda v: num(v["band_minus_before"], 4), "–",
         lambda: mean_sd([v["band_minus_before"] for v in ds], 4)),
        ("band φ − specimen φ", lambda v: num(v["band_minus_initial"], 4), f"{STUDY['band_phi'] - STUDY['porosity']:.3f}",
         lambda: mean_sd([v["band_minus_initial"] for v in ds], 4)),
        ("bonds broken, whole run (tension / shear)",
         lambda v: f"{v['bonds_whole_run']} ({v['bonds_tension_total']} / {v['bonds_shear_total']})",
         f"{STUDY['bonds_total']}", lambda: mean_sd([float(v["bonds_whole_run"]) for v in ds], 0)),
        ("bonds broken after P (tension / shear)",
         lambda v: f"{v['bonds_after_P']} ({v['bonds_tension_after']} / {v['bonds_shear_after']})", "–",
         lambda: mean_sd([float(v["bonds_after_P"]) for v in ds], 0)),
        ("grains crushed in the band (study's 1,484 scaled by N/89,538)",
         lambda v: f"{num(v['crushed_in_band'])} ({scaled_band_target(v)})", f"{STUDY['crushed_in_band']}",
         lambda: mean_sd([float(v["crushed_in_band"]) for v in ds if v["crushed_in_band"] is not None], 0)),
        ("grains crushed after P / whole run", lambda v: f"{v['crushed_after_P']} / {v['crushed_total']}", "–", None),
        ("damage axis (0° = σH)", lambda v: f"{v['orientation_deg']:.0f}°", "90°",
         lambda: mean_sd([v["orientation_deg"] for v in ds], 0) + "°"),
        ("wall-clock far field + drilling + analysis (s, 2 threads)",
         lambda v: f"{sum(v['seconds_by_stage'].values()):.0f}", "–", None),
        ("commit", lambda v: v["revision"], "–", None),
    ]
    head = "| | " + " | ".join(k for k, _ in cols) + " | mean ± sd of the seeds | study |"
    lines = [head, "|" + "---|" * (len(cols) + 3)]
    for label, cell, study, agg in rows:
        lines.append(f"| {label} | " + " | ".join(cell(v) for _, v in cols) + f" | {agg() if agg and ds else '–'} | {study} |")
    ctrl = [f"seed {s}: largest Δφ {c['max_dphi_window']:.4f}, band at Δφ_th 0.005 "
            + (f"L/r {c['L_over_r']:.2f}" if c["band_found"] else "none")
            for s, c in controls.items() if c is not None]
    lines.append("")
    lines.append("Control runs (no crushing, no bond failure): " + "; ".join(ctrl) + ".")
    return "\n".join(lines)


def wall_touch_table(full: pathlib.Path, reanalysis: pathlib.Path) -> str:
    """Where the compaction lies: §9 with its wall_touch (3 mm) and again with 5 and 7 mm, a
    diagnostic outside the admissible settings (the criteria use 3 mm)."""
    spec = tomllib.loads((ROOT / "examples/sensitivity/full.toml").read_text())
    lines = ["| seed | wall_touch | band L/r (L₊, L₋ mm) | width (mm; d̄) | band φ − same cells in P | band φ − specimen φ "
             "| crushed in band | bonds in band / near it | rev. |", "|---|---|---|---|---|---|---|---|---|"]
    for seed in [int(x) for x in spec["seeds"]]:
        runs = [(3, full / spec.get("default_row", "base") / f"seed-{seed}")]
        runs += [(wt, reanalysis / f"base-{seed}-wt{wt}") for wt in (5, 7)]
        for wt, run in runs:
            try:
                s = json.loads((run / "summary.json").read_text())
            except (OSError, ValueError):
                continue
            b = s["breakout"]
            d_mm = 2e3 * s.get("specimen", {}).get("size_distribution", {}).get("equivalent_radius_m", 0.0)
            rev = s.get("build", {}).get("git_revision", "–")
            if not b.get("band_found"):
                lines.append(f"| {seed} | {wt} mm | none | – | – | – | – | – | {rev} |")
                continue
            lp, lm = b.get("length_plus_m"), b.get("length_minus_m")
            sides = ", ".join(f"{1e3 * x:.1f}" if x else "–" for x in (lp, lm))
            width = f"{1e3 * b['width_mean_m']:.1f} ± {1e3 * b['width_sd_m']:.1f}" if b.get("width_mean_m") else "–"
            if width != "–" and d_mm:
                width += f" ({1e3 * b['width_mean_m'] / d_mm:.1f} d̄)"
            lines.append(f"| {seed} | {wt} mm | {b['length_over_radius']:.2f} ({sides}) | {width} "
                         f"| {b['band_porosity'] - b['band_porosity_before']:.4f} "
                         f"| {b['band_porosity'] - b['initial_porosity']:.4f} | {b['crushed_in_band']} "
                         f"| {b['broken_bonds_in_band']} / {b['broken_bonds_near_band']} | {rev} |")
    return "\n".join(lines)


def criteria_table(full: pathlib.Path, quick: pathlib.Path | None) -> str:
    """The five criteria of a sensible base case (docs/breakout.md), each against the full-scale
    seeds of the base row and, for the quick acceptance, the quick slab's base row."""
    spec = tomllib.loads((ROOT / "examples/sensitivity/full.toml").read_text())
    seeds = [int(v) for v in spec["seeds"]]
    default = spec.get("default_row", spec["rows"][0]["name"])
    runs = [(seed, run_data(full / default / f"seed-{seed}")) for seed in seeds]
    runs = [(seed, v) for seed, v in runs if v is not None]
    controls = {seed: run_data(full / "controls" / "default" / f"seed-{seed}") for seed, _ in runs}
    if not runs:
        return "(no full-scale base runs)"
    frac = [100 * v["crushed_before_fraction"] for _, v in runs]
    bands = [v for _, v in runs if v["band_found"]]
    compacted = [v for v in bands if v["band_minus_before"] is not None and v["band_minus_before"] < 0]
    lr = [v["L_over_r"] for v in bands]
    widths = [v["width_mm"] for v in bands if v["width_mm"] is not None]
    bonds = [v["bonds_whole_run"] for _, v in runs]
    band_crushed = [(v["crushed_in_band"], round(STUDY["crushed_in_band"] * v["particles_P"] / STUDY["particles"]))
                    for v in bands]
    ctrl = [c for c in controls.values() if c is not None]

    def yes(ok):
        return "met" if ok else "not met"

    rows = [
        ("1. grains crushed before drilling, goal < 10 %",
         ", ".join(f"{f:.1f} %" for f in frac), yes(all(f < 10 for f in frac))),
        ("2. a porosity-rule band at the control-run threshold, compacted against the same cells in P",
         f"{len(compacted)} of {len(runs)} seeds", yes(len(compacted) == len(runs))),
        ("3. every seed a band; seed-mean L/r in 2.75–4.13, width 5–9 mm",
         (f"{len(bands)} of {len(runs)} seeds; L/r {mean_sd(lr)}; width {mean_sd(widths, 1)} mm" if bands
          else f"0 of {len(runs)} seeds"),
         yes(len(bands) == len(runs) and 2.75 <= statistics.mean(lr) <= 4.13 and 5 <= statistics.mean(widths) <= 9)
         if bands and widths else "not met"),
        ("4a. total broken bonds within a factor 2 of 310 (155–620)", ", ".join(str(b) for b in bonds),
         yes(all(155 <= b <= 620 for b in bonds))),
        ("4b. crushed grains in the band within a factor 2 of 1,484 × N/89,538",
         ", ".join(f"{c} (target {t})" for c, t in band_crushed) if band_crushed else "no band",
         yes(bool(band_crushed) and all(t / 2 <= c <= 2 * t for c, t in band_crushed))),
        ("5. the control run: no band, or one less than half as long",
         ", ".join(("none" if not c["band_found"] else f"L/r {c['L_over_r']:.2f}") for c in ctrl),
         yes(all(not c["band_found"] or (lr and c["L_over_r"] < 0.5 * statistics.mean(lr)) for c in ctrl))),
    ]
    lines = ["| criterion | full scale, seeds " + ", ".join(str(s) for s, _ in runs) + " | |", "|---|---|---|"]
    lines += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    if quick is not None:
        qs = tomllib.loads((ROOT / "examples/sensitivity/quick.toml").read_text())
        q = [(seed, sensitivity.seed_metrics(quick / "rep90-constant-144" / f"seed-{seed}")) for seed in qs["seeds"]]
        q = [(seed, v) for seed, v in q if v is not None]
        ok = [seed for seed, v in q if v["band_found"] and v["L_over_r"] > 1.3 and v["band_minus_before"] < 0
              and v["band_minus_initial"] < 0 and abs(v["orientation_deg"] - 90) <= 15
              and v["bonds_after_P"] > 0 and v["crushed_after_P"] > 0]
        lines.append(f"| quick acceptance (6 × 6 × 1 cm slab): band compacted below both references, L/r > 1.3, "
                     f"damage within 15° of σh | passes on seeds {', '.join(map(str, ok)) or 'none'} of "
                     f"{', '.join(str(s) for s, _ in q)} | |")
    return "\n".join(lines)


def triaxial_table(run: pathlib.Path) -> str:
    """The Table 1 triaxial tests of the base case's specimen genesis (castlegate-triaxial.toml)
    beside the study's calibration (its Table 1 is the outcome of that calibration)."""
    s = json.loads((run / "summary.json").read_text())
    t = s["triaxial"]
    rev = s.get("build", {}).get("git_revision", "?")
    lines = ["| σ3 (MPa) | peak q (MPa) | E50 (GPa) | ν (walls) | ν to 10 % of the peak (walls / bulk) | stop |",
             "|---|---|---|---|---|---|"]
    for p in t["peaks"]:
        lines.append(f"| {p['sigma3_Pa'] / 1e6:.0f} | {p['peak_deviatoric_stress_Pa'] / 1e6:.2f} | {p['E50_Pa'] / 1e9:.2f} "
                     f"| {p['poisson']:.3f} | {p['poisson_10']:.3f} / {p['poisson_bulk_10']:.3f} | {p['stop']} |")
    confined = [p for p in t["peaks"] if p["sigma3_Pa"] > 0]
    nu = statistics.mean(p["poisson_bulk_10"] for p in confined) if confined else float("nan")
    lines += ["", "| | this specimen | study |", "|---|---|---|",
              f"| cohesion c (MPa) | {t['cohesion_Pa'] / 1e6:.2f} | 4.3 |",
              f"| friction angle φ | {t['friction_angle_deg']:.1f}° | 46.5° |",
              f"| ν (bulk, to 10 % of the peak, confined tests' mean) | {nu:.3f} | 0.2 |",
              f"| grains / porosity (walls' volume) / interior | {s['specimen']['particles']} / "
              f"{s['specimen']['porosity']:.4f} / {num(s['specimen'].get('interior_porosity'), 4)} | – / 0.34 / – |",
              f"| revision, seed | {rev}, {s['seed']} | |"]
    return "\n".join(lines)


def sensitivity_table(cases: str, out: pathlib.Path) -> str:
    args = argparse.Namespace(markdown=None, csv=None, dembreak=str(ROOT / "build" / "dembreak"))
    study = sensitivity.Study((ROOT / cases).resolve(), out.resolve())
    import contextlib
    import io
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        sensitivity.table(study, args)
    return buf.getvalue().rstrip()


def replace_block(text: str, name: str, body: str) -> str:
    pattern = re.compile(rf"(<!-- table:{re.escape(name)} -->\n)(?:.*?\n)?(<!-- end:{re.escape(name)} -->)", re.S)
    if not pattern.search(text):
        return text
    return pattern.sub(lambda m: m.group(1) + body + "\n" + m.group(2), text)


# Figures of the full-scale study copied into docs/figures/ under stable names, so the pages that
# show them are regenerated with the tables: (row, seed, file in the run folder, name in docs/figures).
FULL_FIGURES = [
    ("base", 2024, "breakout_section.png", "castlegate-base-section.png"),
    ("base", 2024, "delta_porosity.png", "castlegate-base-dphi.png"),
    ("base", 2024, "bond_density.png", "castlegate-base-bond-density.png"),
    ("base", 2024, "history.png", "castlegate-base-history.png"),
    ("base", 7, "breakout_section.png", "castlegate-base-seed7-section.png"),
    ("base", 11, "breakout_section.png", "castlegate-base-seed11-section.png"),
    ("study", 2024, "breakout_section.png", "castlegate-study-rule-section.png"),
    ("study", 2024, "delta_porosity.png", "castlegate-study-rule-dphi.png"),
]


def copy_figures(full: pathlib.Path) -> None:
    import shutil
    for row, seed, name, target in FULL_FIGURES:
        source = full / row / f"seed-{seed}" / name
        if source.exists():
            shutil.copyfile(source, ROOT / "docs" / "figures" / target)
            print(f"docs/figures/{target} <- {source}")


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("files", nargs="+", type=pathlib.Path)
    for key in ("quick", "slab12", "full", "genesis", "hydrostatic", "triaxial", "reanalysis"):
        p.add_argument(f"--{key}", type=pathlib.Path)
    a = p.parse_args()
    blocks = {}
    if a.full:
        blocks["full-scale"] = full_scale(a.full)
        blocks["criteria"] = criteria_table(a.full, a.quick)
        copy_figures(a.full)
    if a.triaxial:
        blocks["triaxial"] = triaxial_table(a.triaxial)
    if a.full and a.reanalysis:
        blocks["wall-touch"] = wall_touch_table(a.full, a.reanalysis)
    for name, key, cases in (("sensitivity-full", "full", "examples/sensitivity/full.toml"),
                             ("sensitivity-quick", "quick", "examples/sensitivity/quick.toml"),
                             ("sensitivity-slab12", "slab12", "examples/sensitivity/slab12.toml"),
                             ("genesis", "genesis", "examples/sensitivity/genesis.toml"),
                             ("hydrostatic", "hydrostatic", "examples/sensitivity/hydrostatic.toml")):
        if getattr(a, key):
            blocks[name] = sensitivity_table(cases, getattr(a, key))
    for f in a.files:
        text = f.read_text()
        new = text
        for name, body in blocks.items():
            new = replace_block(new, name, body)
        if new != text:
            f.write_text(new)
            print(f"{f}: updated {', '.join(n for n in blocks if f'<!-- table:{n} -->' in text)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
