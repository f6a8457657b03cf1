#!/usr/bin/env python3
"""Writes BENCHMARKS.md and the plots under docs/bench/ from what scripts/bench measured.

    bench/report.py --raw DIR --markdown BENCHMARKS.md --plots docs/bench --commit ID
                    [--source-dir DIR] [--strip PATH]... [--quick]

DIR holds each benchmark's printed output (NAME.txt), its wall time (NAME.time) and the CSV
tables the benchmarks write with --csv (see bench/bench_csv.h). Every figure here is a ratio or
a distribution against a baseline measured in the same run; raw times come with the machine.
"""
import argparse
import collections
import csv
import datetime
import math
import os
import platform
import re
import statistics

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)

# Paths of this machine that the benchmarks print; the report shows them as "." (main() adds
# --source-dir and every --strip).
STRIPPED_PATHS = []
PLANNERS = collections.OrderedDict([
    ("prm", "PRM (this package)"),
    ("ompl", "OMPL og::PRM, stock"),
    ("astar", "grid A* (octile)"),
])
SOURCES = "Maps: Moving AI Lab grid benchmarks (Sturtevant 2012, ODC-By), ROBOTIS turtlebot3 " \
          "(Apache-2.0), Willow Garage via turtlebot_apps (BSD), navigation2 depot " \
          "(Apache-2.0); any-angle optima from Anya. Origins: ../shared/benchmark/SOURCES.tsv."


# ---------------------------------------------------------------------------------- inputs

def read_csv(raw, name):
    path = os.path.join(raw, name + ".csv")
    if not os.path.exists(path):
        return []
    with open(path, newline="") as stream:
        return [{k: v.strip() for k, v in row.items()} for row in csv.DictReader(stream)]


def read_text(raw, name):
    path = os.path.join(raw, name + ".txt")
    if not os.path.exists(path):
        return "(not run)"
    with open(path) as stream:
        text = stream.read().rstrip()
    for stripped in sorted(STRIPPED_PATHS, key=len, reverse=True):
        text = text.replace(stripped, ".")
    return text


def wall_time(raw, name):
    path = os.path.join(raw, name + ".time")
    return int(open(path).read()) if os.path.exists(path) else None


def machine():
    model = "unknown CPU"
    with open("/proc/cpuinfo") as stream:
        for line in stream:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    memory = ""
    with open("/proc/meminfo") as stream:
        kib = int(stream.readline().split()[1])
        memory = f", {kib / 2**20:.0f} GiB RAM"
    return f"{os.cpu_count()} cores (`nproc`), {model}{memory}, {platform.system()} " \
           f"{platform.release()}, shared with other work"


# --------------------------------------------------------------------------------- helpers

def median(values):
    return statistics.median(values) if values else float("nan")


def percentile(values, fraction):
    if not values:
        return float("nan")
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(fraction * len(ordered)))]


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return "\n".join(lines)


def fmt(value, digits=3):
    return "n/a" if value is None or (isinstance(value, float) and math.isnan(value)) \
        else f"{value:.{digits}f}"


def label_axes(axis, title, xlabel=None, ylabel=None, legend=None):
    """The title, the axis labels given and, when legend is a dict (of Axes.legend's keyword
    arguments, {} for its defaults), the legend."""
    if xlabel is not None:
        axis.set_xlabel(xlabel)
    if ylabel is not None:
        axis.set_ylabel(ylabel)
    if legend is not None:
        axis.legend(**legend)
    axis.set_title(title)


def plot_bound(axis, rows):
    """The line T = L / v_max over the rows' "bound" column (L / v_max [s])."""
    top = max(float(r["bound"]) for r in rows)
    axis.plot([0, top], [0, top], ":", color="black", label="T = L / v_max")


def save(figure, plots, name):
    figure.tight_layout()
    figure.savefig(os.path.join(plots, name), dpi=100)
    plt.close(figure)
    return f"![{name}](docs/bench/{name})"


def code_block(text):
    return "```\n" + text + "\n```"


# --------------------------------------------------------------------------------- planner

class PlannerFigures:
    """The suite's per-query rows, grouped: rows[map][planner] -> list of rows."""

    def __init__(self, raw):
        self.rows = collections.OrderedDict()
        for row in read_csv(raw, "planner_queries"):
            self.rows.setdefault(row["map"], collections.defaultdict(list))[row["planner"]] \
                .append(row)
        self.roadmaps = {(r["map"], r["planner"]): r for r in read_csv(raw, "planner_roadmaps")}

    def queries(self, planner, maps=None):
        return [row for name, by_planner in self.rows.items() if maps is None or name in maps
                for row in by_planner[planner]]

    @staticmethod
    def ratios(rows, reference):
        return [float(r["length"]) / float(r[reference]) for r in rows
                if r["success"] == "1" and float(r[reference]) > 0.0]

    @staticmethod
    def success(rows):
        return sum(r["success"] == "1" for r in rows), len(rows)

    @staticmethod
    def times(rows):
        # CPU time where the suite wrote it (the wall clock of a loaded machine is 5-30x more).
        return [float(r.get("cpu_time") or r["time"]) for r in rows]


def planner_section(raw, plots):
    figures = PlannerFigures(raw)
    if not figures.rows:
        return "## Planner\n\n(not run)\n", []
    rows = []
    for name, by_planner in figures.rows.items():
        source = by_planner["astar"][0]["source"]
        build = figures.roadmaps.get((name, "prm"), {})
        cells = [name, source, len(by_planner["astar"])]
        prm_ratios = figures.ratios(by_planner["prm"], "astar_length")
        for planner in ("prm", "ompl"):
            solved, sent = figures.success(by_planner[planner])
            cells += [f"{100.0 * solved / sent:.0f} %" if sent else "n/a",
                      fmt(median(figures.ratios(by_planner[planner], "astar_length")))]
            if planner == "prm":
                cells += [fmt(percentile(prm_ratios, 0.95)),
                          fmt(max(prm_ratios) if prm_ratios else None)]
        cells += [fmt(1e3 * float(build.get("build_time", "nan")), 1),
                  fmt(1e3 * float(build.get("build_cpu") or "nan"), 1),
                  fmt(1e3 * float(build.get("setup_cpu") or "nan"), 1)]
        times = {p: median(figures.times(by_planner[p])) for p in PLANNERS}
        cells += [fmt(1e3 * times[p], 2) for p in PLANNERS]
        cells += [fmt(times["astar"] / times["prm"], 1)]
        rows.append(cells)
    per_map = table(["map", "kind", "queries", "PRM solved", "PRM len / A*", "p95", "worst",
                     "OMPL solved", "OMPL len / A*", "PRM build [ms]", "build CPU [ms]",
                     "set-up CPU [ms]", "PRM query [ms]",
                     "OMPL query [ms]", "A* query [ms]", "A* / PRM time"], rows)
    anya_rows = []
    for planner, label in PLANNERS.items():
        ratios = figures.ratios(figures.queries(planner), "anya")
        if ratios:
            anya_rows.append([label, len(ratios), fmt(median(ratios)),
                              fmt(percentile(ratios, 0.9)), fmt(max(ratios))])
    anya = table(["planner", "queries", "median", "90th percentile", "worst"], anya_rows)
    optimum_rows = []
    for name, by_planner in figures.rows.items():
        # The exact any-angle optimum (bench/any_angle_reference.h) of point-robot maps; older
        # CSVs have no such column.
        if not any(float(r.get("optimum") or 0.0) > 0.0 for r in by_planner["astar"]):
            continue
        cells = [name, sum(float(r.get("optimum") or 0.0) > 0.0 for r in by_planner["astar"])]
        for planner in PLANNERS:
            ratios = figures.ratios(by_planner[planner], "optimum") if by_planner[planner] else []
            cells += [fmt(median(ratios), 4) if ratios else "n/a",
                      fmt(percentile(ratios, 0.95), 4) if ratios else "n/a",
                      fmt(max(ratios), 4) if ratios else "n/a"]
        optimum_rows.append(cells)
    header = ["map", "queries"]
    for label in PLANNERS.values():
        header += [f"{label} median", "p95", "worst"]
    optimum = table(header, optimum_rows)
    images = [plot_planner_ratios(figures, plots), plot_planner_times(figures, plots),
              plot_planner_speedup(figures, plots)]
    text = f"""## Planner

Command: `bench_planner ../shared/benchmark --suite` (scripts/bench adds `--csv`, and `--quick`
in a quick run). The same queries go to the three planners, in one process, one after the
other:

- **PRM**: this package's `PrmPlanner`, one roadmap per map built once (the build time below)
  and reused; shortcut on. Moving AI maps: point robot on the raw grid, 2000 samples, 15
  neighbours; map_server maps: the defaults of `config/` (robot_radius 0.20 m + 0.03 m margin,
  500 samples).
- **OMPL og::PRM, stock**: default settings, one roadmap per map kept across the queries
  (`clearQuery`), grown while it answers them (its first queries include building it), stopped
  at its first solution or at its time budget per query; it uses the
  package's state and segment checks, so all planners see the same obstacles. No path
  simplification (stock). It grows its roadmap in a thread of its own, so its figures vary a
  little from run to run despite the fixed seed (`ompl::RNG::setSeed(1)`).
- **grid A\\***: 8-connected, octile costs, no corner cutting, on the same configuration space;
  its length is the octile optimum (on Moving AI maps it equals the `.scen` optimum, checked
  per query in the CSV).

Queries: on each Moving AI map a fixed subset of its solvable `.scen` lines, evenly spaced over
the file (all buckets); on each map_server map and each generated map (`bench/narrow_maps.h`,
fixed seeds: mazes `maze_w1/2/4` with corridors of 1, 2, 4 cells and `rooms_door1` with 1-cell
doors for a point robot at 1 m cells; `robot_*` the same kinds at 0.05 m for the default robot,
passages 1, 2, 4 cells wider than its clearance diameter) start/goal pairs drawn from the free
cells of the inflated map with a fixed seed, kept when A* connects them (A* is the completeness
reference). Lengths are over the octile
optimum, so an any-angle path is below 1. Query times are medians of the process's CPU time
per query (the wall clock of a loaded machine adds the other processes' turns, 5-30x at load
10-40); a PRM query whose roadmap lacks a path, or whose path is over 1.2 times the
straight line, also runs the grid search of its repair / detour check (docs/planner.md), and
that counts in its time. "PRM build" is the roadmap build's wall-clock time, "build CPU"
the same build in CPU time of its thread and "set-up CPU" the clearance field and free grid
before it (PrmPlanner's constructor): on a loaded machine the CPU times are what the build
costs, the wall-clock ones include the other processes' share.

{per_map}

On AR0500SR the points are Anya's cell corners and the length is also compared with the
optimal any-angle length (`results/anya_AR0500SR_result.csv`, point robot, zero clearance):

{anya}

Against the exact any-angle optimum of every point-robot query (`bench/any_angle_reference.h`:
the shortest path in the visibility graph of the convex obstacle corners, with the package's
rule that cells touching only at a corner let no path through; it equals Anya's length on all
200 AR0500SR queries), length / optimum per map:

{optimum}

{images[0]}

{images[1]}

{images[2]}

The original AR0500SR figures (`bench_planner ../shared/benchmark`, 2000 samples, all 200
queries, with and without the shortcut):

{code_block(read_text(raw, "planner_anya"))}

Suite log:

{code_block(read_text(raw, "planner_suite"))}
"""
    return text, headline_planner(figures)


def plot_planner_ratios(figures, plots):
    figure, axis = plt.subplots(figsize=(9, 4.5))
    data = [figures.ratios(figures.queries(p), "astar_length") for p in PLANNERS]
    axis.boxplot(data, labels=list(PLANNERS.values()), whis=(5, 95), showfliers=True)
    axis.axhline(1.0, color="grey", linestyle=":")
    label_axes(axis, "Length ratio per planner, all maps, solved queries (whiskers 5-95 %)",
               ylabel="path length / octile optimum (grid A*)")
    return save(figure, plots, "planner_length_ratio.png")


def plot_planner_times(figures, plots):
    figure, axis = plt.subplots(figsize=(9, 4.5))
    data = [[1e3 * t for t in figures.times(figures.queries(p))] for p in PLANNERS]
    axis.boxplot(data, labels=list(PLANNERS.values()), whis=(5, 95))
    axis.set_yscale("log")
    label_axes(axis, "Time per query per planner, all maps (PRM: on the built roadmap)",
               ylabel="time per query [ms]")
    return save(figure, plots, "planner_query_time.png")


def plot_planner_speedup(figures, plots):
    names = list(figures.rows)
    speedups = []
    for name in names:
        by_planner = figures.rows[name]
        speedups.append(median(figures.times(by_planner["astar"])) /
                        median(figures.times(by_planner["prm"])))
    figure, axis = plt.subplots(figsize=(9, 4.5))
    axis.bar(range(len(names)), speedups, color="tab:blue")
    axis.axhline(10.0, color="tab:red", linestyle="--", label="target: 10x")
    axis.axhline(1.0, color="grey", linestyle=":")
    axis.set_yscale("log")
    axis.set_xticks(range(len(names)))
    axis.set_xticklabels(names, rotation=60, ha="right", fontsize=8)
    label_axes(axis, "Median grid A* query / median PRM query per map (CPU time)",
               ylabel="speed-up over grid A*", legend={})
    return save(figure, plots, "planner_speedup.png")


def headline_planner(figures):
    prm, ompl, astar = (figures.queries(p) for p in ("prm", "ompl", "astar"))
    prm_solved, sent = figures.success(prm)
    ompl_solved, _ = figures.success(ompl)
    anya = figures.ratios(prm, "anya")
    speedup = median(figures.times(astar)) / median(figures.times(prm))
    ompl_solved = ompl_solved if ompl else "n/a"
    return [
        [f"Planner: queries solved, all {len(figures.rows)} maps", f"{prm_solved} / {sent}",
         f"OMPL stock PRM: {ompl_solved} / {sent}"],
        ["Planner: median length / octile optimum",
         fmt(median(figures.ratios(prm, "astar_length"))),
         f"OMPL stock PRM: {fmt(median(figures.ratios(ompl, 'astar_length')))}"],
        ["Planner: median length / any-angle optimum (AR0500SR)", fmt(median(anya)),
         f"grid A*: {fmt(median(figures.ratios(astar, 'anya')))}"],
        ["Planner: median query time, ratio grid A* / PRM", f"{speedup:.1f}x",
         f"PRM {fmt(1e3 * median(figures.times(prm)), 2)} ms, A* "
         f"{fmt(1e3 * median(figures.times(astar)), 2)} ms"],
    ]


# ------------------------------------------------------------------------------ trajectory

def trajectory_section(raw, plots):
    solve = read_csv(raw, "trajectory_solve")
    totals = read_csv(raw, "trajectory_totals")
    jamb = read_csv(raw, "trajectory_jamb")
    images, headline = [], []
    if solve:
        images.append(plot_trajectory_solve(solve, plots))
    if totals:
        images.append(plot_trajectory_totals(totals, plots))
        ratios = [float(r["duration"]) / float(r["bound"]) for r in totals]
        uniform = [float(r["duration"]) / float(r["uniform"]) for r in totals]
        headline.append(["Trajectory: total time / (path_length / v_max), median",
                         fmt(median(ratios), 2),
                         f"its time / uniform time scaling: {fmt(median(uniform), 2)}"])
    if solve:
        last = solve[-1]
        cpu = last.get("allocation_cpu")
        headline.append([f"Trajectory: time allocation for {last['waypoints']} waypoints"
                         + (" (CPU time / wall clock)" if cpu else ""),
                         (f"{float(cpu):.3f} s / " if cpu else "")
                         + f"{float(last['allocation_time']):.3f} s",
                         f"clamped spline alone: {1e3 * float(last['spline_time']):.1f} ms; "
                         "target 0.2 s for 10^5"])
    jamb_text = ""
    if jamb:
        jamb_text, jamb_headline = trajectory_jamb_table(jamb)
        headline += jamb_headline
    text = f"""## Trajectory generator

Command: `bench_trajectory` (the package's default map). Solve time: best batch mean on the
machine above, against the number of waypoints; the ratio column compares the time per waypoint
with the 10-waypoint run (1: linear). Total time: against the lower bound path_length / v_max
and against the baseline allocation (knot times proportional to segment length, scaled
uniformly until every limit holds), on PRM plans of the default map and on synthetic paths.

{trajectory_solve_table(solve) if solve else ""}

{chr(10).join(images)}
{jamb_text}
{code_block(read_text(raw, "trajectory"))}
"""
    return text, headline


def trajectory_solve_table(solve):
    """Allocation time against n (synthetic PRM-like paths): wall clock, CPU time where the
    benchmark wrote it (older CSVs lack it), per waypoint against the 10-waypoint run."""
    first = solve[0]
    base = float(first["allocation_time"]) / int(first["waypoints"])
    has_cpu = "allocation_cpu" in first
    rows = []
    for r in solve:
        n = int(r["waypoints"])
        wall = float(r["allocation_time"])
        cells = [n, fmt(1e3 * wall, 2)]
        if has_cpu:
            cells += [fmt(1e3 * float(r["allocation_cpu"]), 2),
                      fmt(1e6 * float(r["allocation_cpu"]) / n, 1)]
        cells += [fmt(1e6 * wall / n, 1), fmt(wall / n / base, 2),
                  fmt(1e3 * float(r["spline_time"]), 3)]
        rows.append(cells)
    header = ["waypoints", "allocation, wall [ms]"]
    if has_cpu:
        header += ["allocation, CPU [ms]", "CPU per waypoint [us]"]
    header += ["wall per waypoint [us]", "per waypoint / n = 10", "clamped spline alone [ms]"]
    return ("Time allocation against the number of waypoints n (`fitTimedTrajectory` on the "
            "synthetic PRM-like paths of seed 3; best batch mean; the CPU time is the process's, "
            "the wall clock also holds the other processes' turns on a loaded machine):\n\n"
            + table(header, rows))


def trajectory_jamb_table(jamb):
    """Section 5 of bench_trajectory: plans from rest next to an obstacle, with 0 / 3 / 6 of the
    corner check's splits on the edge after the turn."""
    cases = collections.OrderedDict()
    for r in jamb:
        cases.setdefault((r["first_edge"], r["turn_degrees"]), {})[r["splits"]] = r
    splits = sorted({r["splits"] for r in jamb}, key=int)
    rows, split_cost, uniform = [], [], []
    for (first_edge, turn), by_splits in cases.items():
        cells = [fmt(1e3 * float(first_edge), 0), f"{float(turn):.0f}"]
        for k in splits:
            r = by_splits[k]
            cells.append(fmt(float(r["duration"]) / float(r["bound"]), 2))
        most = by_splits[splits[-1]]
        cost = float(most["duration"]) / float(most["unsplit"])
        split_cost.append(cost)
        uniform += [float(r["duration"]) / float(r["uniform"]) for r in by_splits.values()]
        cells += [fmt(cost, 2), fmt(float(most["duration"]) / float(most["uniform"]), 2),
                  fmt(float(most["peak_speed"]), 3)]
        rows.append(cells)
    header = ["first edge [mm]", "turn [deg]"] + [f"T / (L / v_max), {k} splits" for k in splits]
    header += [f"T / unsplit, {splits[-1]} splits", f"T / uniform, {splits[-1]} splits",
               f"peak speed, {splits[-1]} splits [m/s]"]
    headline = [[f"Trajectory: plan from rest next to an obstacle, time with {splits[-1]} corner "
                 f"splits / without, worst of {len(cases)}", fmt(max(split_cost), 2),
                 f"this allocation / uniform time scaling, median: {fmt(median(uniform), 2)}"]]
    text = f"""
Plans from rest next to an obstacle (section 5 of `bench_trajectory`: a first edge of 1-50 mm
out of the inflation, a turn, then 1.8 m; with the points the corner check's splits leave on
the second edge), total time over L / v_max per number of splits, the cost of the most splits
against the same plan without them, and against the baseline allocation of the same waypoints:

{table(header, rows)}
"""
    return text, headline


def plot_trajectory_solve(solve, plots):
    figure, axis = plt.subplots(figsize=(7, 4.5))
    counts = [int(r["waypoints"]) for r in solve]
    series = [("spline_time", "clamped spline (fixed knot times), wall"),
              ("allocation_time", "full time allocation, wall")]
    if "allocation_cpu" in solve[0]:
        series.append(("allocation_cpu", "full time allocation, CPU time"))
    for key, label in series:
        axis.loglog(counts, [float(r[key]) for r in solve], "o-", label=label)
    # O(n) through the largest run: the small ones carry a fixed cost per call.
    top_key = series[-1][0]
    top = float(solve[-1][top_key]) / counts[-1]
    axis.loglog(counts, [top * c for c in counts], ":", color="grey",
                label=f"O(n) through n = {counts[-1]}")
    if counts[-1] >= 100000:
        axis.scatter([100000], [0.2], marker="*", s=120, color="tab:red",
                     label="target: 0.2 s for 10^5", zorder=3)
    label_axes(axis, "Trajectory solve time against the number of waypoints", "waypoints n",
               "time per call [s]", legend={"fontsize": 8})
    return save(figure, plots, "trajectory_solve_time.png")


def plot_trajectory_totals(totals, plots):
    figure, axis = plt.subplots(figsize=(7, 4.5))
    for source, marker in (("prm", "o"), ("synthetic", "s")):
        rows = [r for r in totals if r["source"] == source]
        axis.scatter([float(r["bound"]) for r in rows], [float(r["duration"]) for r in rows],
                     marker=marker, label=f"{source}: this allocation")
        axis.scatter([float(r["bound"]) for r in rows], [float(r["uniform"]) for r in rows],
                     marker=marker, facecolors="none", edgecolors="grey",
                     label=f"{source}: uniform time scaling")
    plot_bound(axis, totals)
    label_axes(axis, "Total time against the bound L / v_max", "path_length / v_max [s]",
               "trajectory total time [s]", legend={"fontsize": 8})
    return save(figure, plots, "trajectory_total_time.png")


# ------------------------------------------------------------------------------ controller

def handover_section(raw, _plots):
    rows = [r for r in read_csv(raw, "handover") if r["result"] != "not_handed_over"]
    if not rows:
        return "", []
    def summary(group):
        steps = [float(r["step"]) for r in group]
        baseline = [float(r["first_candidate_step"]) for r in group]
        times = sorted(float(r["match_time"]) for r in group)
        return [len(group),
                sum(r["result"] == "matched" for r in group),
                sum(r["first_candidate"] == "1" for r in group),
                sum(r["result"] == "partly_matched" for r in group),
                sum(r["result"] == "unmatched" for r in group),
                f"{statistics.mean(steps):.3f} / {max(steps):.3f}",
                f"{statistics.mean(baseline):.3f} / {max(baseline):.3f}",
                f"{1e3 * statistics.median(times):.2f} / {1e3 * times[-1]:.1f}"]
    maps = sorted({r["map"] for r in rows})
    body = table(["map", "hand-overs", "matched wholly", "baseline: matched", "partly",
                  "not at all", "step mean / max [m/s^2]", "baseline: step mean / max",
                  "wall time median / max [ms]"],
                 [[name] + summary([r for r in rows if r["map"] == name]) for name in maps]
                 + [["all"] + summary(rows)])
    total = summary(rows)
    return f"""## Hand-overs from a moving reference

Command: `bench_handover MAP.yaml...` (turtlebot3_world and willow; ROS-free): on 12 PRM plans
per map, every 0.25 s along the trajectory from rest, the reference's state is handed over to
a new plan from there (the same goal and a new one, made by the same planner, built as the
trajectory generator builds a hand-over, the corner check included), and
`matchStartAcceleration` matches the reference's acceleration within the exact limits and in
free space. Matched wholly: the trajectory starts with the reference's acceleration; partly: a
smaller step is left; step: |a_reference - a_new(0)|. Baseline, same run: the one candidate of
before (the free knot in the middle of the first segment as the time allocation timed it),
else the trajectory with the velocity only.

{body}
""", [["Hand-overs: acceleration matched wholly / hand-overs",
       f"{total[1]} / {total[0]}", f"baseline (one candidate): {total[2]} / {total[0]}"]]


def controller_section(raw, plots):
    goals = read_csv(raw, "controller_goals")
    track = read_csv(raw, "controller_figure8")
    images, headline = [], []
    if track:
        images += plot_figure_eight(track, plots)
        steady = {p: [float(r["error"]) for r in track if r["plant"] == p
                      and float(r["t"]) >= max(float(x["t"]) for x in track) / 3.0]
                  for p in ("ideal", "motors")}
        rms = {p: math.sqrt(sum(e * e for e in v) / len(v)) for p, v in steady.items()}
        headline.append(["Controller: figure-8 tracking RMS error, motors + PI (laps 2-3)",
                         f"{1e3 * rms['motors']:.2f} mm",
                         f"ideal actuation: {1e3 * rms['ideal']:.2f} mm "
                         f"({rms['motors'] / rms['ideal']:.1f}x)"])
    if goals:
        images.append(plot_goal_errors(goals, plots))
        motors = [1e3 * float(r["position_error"]) for r in goals
                  if r["mode"] == "point_to_point" and r["plant"] == "motors"]
        ideal = [1e3 * float(r["position_error"]) for r in goals
                 if r["mode"] == "point_to_point" and r["plant"] == "ideal"]
        headline.append(["Controller: point_to_point final error, 100 starts, motors, "
                         "median / max", f"{median(motors):.1f} / {max(motors):.1f} mm",
                         f"ideal actuation: {median(ideal):.1f} / {max(ideal):.1f} mm"])
    turns = [r for r in read_csv(raw, "controller_turns") if r["plant"] == "motors"]
    if turns:
        largest = max(turns, key=lambda r: float(r["angle"]))
        headline.append([f"Controller: turn in place by {float(largest['angle']):.1f} rad at the "
                         "goal, motors + PI: turn time / reached",
                         f"{float(largest['turn_time']):.2f} s / "
                         f"{float(largest['reached_time']):.2f} s",
                         f"time-optimal turn at the limits: {float(largest['optimum']):.2f} s "
                         f"({float(largest['turn_time']) / float(largest['optimum']):.2f}x)"])
    cycle = re.search(r"tracking cycle \(spline\)\s+([\d.]+) ns\s+([\d.]+)x",
                      read_text(raw, "controller"))
    if cycle:
        headline.append(["Controller: compute time per tracking cycle", f"{cycle.group(1)} ns",
                         f"{cycle.group(2)}x a bare evaluation of the tracking law"])
    text = f"""## Controller

Command: `bench_controller`. Two plants in the same run: ideal actuation (the body follows
cmd_vel) and the motor driver's PI loops on the DC motor models; physics 400 Hz, controller
50 Hz. Figure-8 tracking (3 laps from rest on the reference), point-to-point and Lyapunov goals
from 100 random start poses (seed 42), turns in place at the goal against the time-optimal turn
at the yaw-rate and yaw-acceleration limits, compute time per control cycle against a bare
evaluation of the tracking law.

{chr(10).join(images)}

{code_block(read_text(raw, "controller"))}
"""
    return text, headline


def plot_figure_eight(track, plots):
    path, axis = plt.subplots(figsize=(6, 5))
    ideal = [r for r in track if r["plant"] == "ideal"]
    axis.plot([float(r["ref_x"]) for r in ideal], [float(r["ref_y"]) for r in ideal], "k:",
              label="reference", linewidth=2)
    for plant in ("ideal", "motors"):
        rows = [r for r in track if r["plant"] == plant]
        axis.plot([float(r["x"]) for r in rows], [float(r["y"]) for r in rows],
                  label=f"tracked, {plant}", linewidth=0.8)
    axis.set_aspect("equal")
    label_axes(axis, "Figure-8: tracked path over the reference", "x [m]", "y [m]",
               legend={"fontsize": 8})
    first = save(path, plots, "controller_figure8_path.png")
    errors, axis = plt.subplots(figsize=(8, 4))
    for plant in ("ideal", "motors"):
        rows = [r for r in track if r["plant"] == plant]
        axis.semilogy([float(r["t"]) for r in rows], [1e3 * float(r["error"]) for r in rows],
                      label=plant)
    axis.set_ylim(bottom=1e-2)  # the first samples start on the reference, error ~0
    label_axes(axis, "Figure-8: tracking error against time (start from rest)", "t [s]",
               "position error [mm]", legend={})
    return [first, save(errors, plots, "controller_figure8_error.png")]


def plot_goal_errors(goals, plots):
    figure, axis = plt.subplots(figsize=(8, 4))
    labels, data = [], []
    for mode in ("point_to_point", "lyapunov"):
        for plant in ("ideal", "motors"):
            labels.append(f"{mode}\n{plant}")
            data.append([1e3 * float(r["position_error"]) for r in goals
                         if r["mode"] == mode and r["plant"] == plant])
    axis.boxplot(data, labels=labels)
    label_axes(axis, "Final error over 100 random start poses", ylabel="final position error [mm]")
    return save(figure, plots, "controller_goal_error.png")


# ---------------------------------------------------------------------------------- driver

def driver_section(raw, plots):
    step = read_csv(raw, "driver_step")
    drift = read_csv(raw, "driver_drift")
    images, headline = [], []
    if step:
        images.append(plot_step(step, plots))
    if drift:
        images.append(plot_drift(drift, plots))
        noisy = final_drift(drift, "straight, 0.4 m/s, default noise")
        quantised = final_drift(drift, "straight, 0.4 m/s, quantisation only")
        if noisy and quantised:
            headline.append(["Driver: odometry position error after 20 m straight, default "
                             "noise, median of 50 seeds", f"{100 * median(noisy) / 20.0:.2f} % "
                             "of distance", f"quantisation only: {100 * median(quantised) / 20.0:.3f} %"])
    text = f"""## Motor driver and odometry

Command: `bench_driver`. Wheel-speed step responses of the PI loop on the default motor model
with the running system's loop timing (and with 5 ms more latency), against the first-order
design response; odometry drift against the simulator's truth over 20 m with the default
encoder noise (50 seeds), against quantisation only.

{chr(10).join(images)}

{code_block(read_text(raw, "driver"))}
"""
    return text, headline


def final_drift(drift, case):
    """Position error [m] at the end of each run of one case."""
    last = {}
    for r in drift:
        if r["case"] == case:
            last[r["seed"]] = float(r["position_error"])
    return list(last.values())


def plot_step(step, plots):
    figure, axis = plt.subplots(figsize=(8, 4.5))
    for setpoint in sorted({r["setpoint"] for r in step}, key=float):
        for latency in sorted({r["latency"] for r in step}, key=float):
            rows = [r for r in step if r["setpoint"] == setpoint and r["latency"] == latency]
            axis.plot([float(r["t"]) for r in rows],
                      [float(r["speed"]) / float(setpoint) for r in rows],
                      linestyle="-" if float(latency) == 0.0 else "--",
                      label=f"{float(setpoint):g} rad/s, +{1e3 * float(latency):g} ms",
                      linewidth=0.9)
    axis.axhline(1.0, color="grey", linestyle=":")
    axis.set_xlim(0, 0.5)
    label_axes(axis, "Wheel-speed step response (PI 100 Hz, default motor model)", "t [s]",
               "wheel speed / set-point", legend={"fontsize": 7, "ncol": 2})
    return save(figure, plots, "driver_step_response.png")


def plot_drift(drift, plots):
    figure, axis = plt.subplots(figsize=(8, 4.5))
    for case in dict.fromkeys(r["case"] for r in drift):
        by_metre = collections.defaultdict(list)
        for r in (r for r in drift if r["case"] == case):
            by_metre[math.floor(float(r["travel"]))].append(float(r["position_error"]))
        metres = sorted(by_metre)
        axis.plot(metres, [median(by_metre[m]) for m in metres], label=f"{case} (median)")
        if len(by_metre[metres[0]]) > 1:
            axis.fill_between(metres, [percentile(by_metre[m], 0.1) for m in metres],
                              [percentile(by_metre[m], 0.9) for m in metres], alpha=0.2)
    label_axes(axis, "Odometry drift against distance (band: 10-90 % of 50 seeds)",
               "distance driven [m]", "odometry position error [m]", legend={"fontsize": 8})
    return save(figure, plots, "driver_odometry_drift.png")


# ------------------------------------------------------------------------------ end to end

def end_to_end_section(raw, plots):
    every = read_csv(raw, "end_to_end")
    if not every:
        return "## End to end\n\n(not run)\n", []
    # The per-map figures come from the first real_time_factor and the plain goals; preemptions
    # and the other factors have tables of their own (older CSVs lack those columns).
    factors = list(dict.fromkeys(r.get("real_time_factor", "2.0") for r in every))
    rows = [r for r in every if r.get("real_time_factor", "2.0") == factors[0]
            and r.get("preempted", "False") != "True"]
    preempted = [r for r in every if r.get("real_time_factor", "2.0") == factors[0]
                 and r.get("preempted", "False") == "True"]
    per_map, headline = [], []
    maps = list(dict.fromkeys(r["map"] for r in rows))
    for name in maps:
        goals = [r for r in rows if r["map"] == name]
        reached = [r for r in goals if r["reached"] == "True"]
        ratios = [float(r["time_to_goal"]) / float(r["bound"]) for r in reached]
        per_map.append([name, f"{len(reached)} / {len(goals)}", fmt(median(ratios), 2),
                        fmt(max(ratios) if ratios else float("nan"), 2),
                        fmt(median([1e3 * float(r["position_error"]) for r in reached]), 1),
                        sum(int(r["collisions"]) for r in goals[-1:])])
    reached = [r for r in rows if r["reached"] == "True"]
    ratios = [float(r["time_to_goal"]) / float(r["bound"]) for r in reached]
    headline.append([f"End to end: goals reached / sent ({', '.join(maps)})",
                     f"{len(reached)} / {len(rows)}",
                     f"time to goal / (path_length / v_max): median {fmt(median(ratios), 2)}"])
    image = plot_end_to_end(rows, plots)
    motion_text, motion_headline = time_ratio_and_replan(rows, preempted, plots)
    headline += motion_headline
    extra = ""
    if len(factors) > 1:
        by_factor = []
        for factor in factors:
            goals = [r for r in every if r.get("real_time_factor") == factor]
            done = [r for r in goals if r["reached"] == "True"]
            by_factor.append([factor, f"{len(done)} / {len(goals)}",
                              fmt(median([float(r["time_to_goal"]) / float(r["bound"])
                                          for r in done]), 2),
                              " ".join(f"{1e3 * float(r['position_error']):.1f}" for r in goals),
                              " ".join(f"{float(r['plan_length']):.2f}" for r in goals)])
        extra += "\nThe same goals at several real_time_factor values:\n\n" + table(
            ["real_time_factor", "reached / sent", "time / (L / v_max), median",
             "final errors [mm]", "plan lengths [m]"], by_factor) + "\n"
        extra += rtf_agreement(every, factors)
    text = f"""## End to end

Command: `bench/bench_end_to_end.py` (launch/sim.launch with use_sim_time and
real_time_factor 2, the three map_server maps and the package's default map, the whole system:
planner, trajectory generator, controller, motor driver, simulator with the motor model; move_base
action goals through
`diff_drive_nav.mission`). Time to goal is in simulated time, from the goal to the controller
reporting it reached, over the lower bound plan length / max_linear_speed.

{table(["map", "reached / sent", "time / (L / v_max), median", "worst", "final error median [mm]",
        "collisions"], per_map)}

{image}
{motion_text}
{extra}
{code_block(read_text(raw, "end_to_end"))}
"""
    return text, headline


# The per-goal figures before the motion work (cruise, hand-over from the moving reference):
# the parent commit of that work, as BENCHMARKS.md gave them then (not the same run; see the
# section's text). Goals are matched by map, position and whether they preempt.
BEFORE_MOTION = os.path.join(os.path.dirname(os.path.abspath(__file__)), "baseline",
                             "end_to_end_9021b53.csv")
BEFORE_MOTION_COMMIT = "9021b53"
# The targets: median time to goal / (L / v_max), trail from the new trajectory [m].
TIME_RATIO_TARGET = 1.2
TRAIL_TARGET = 0.02
MAPSERVER_MAPS = ("turtlebot3_world", "willow", "nav2_depot")


def goal_key(row):
    return (row["map"], round(float(row["x"]), 2), round(float(row["y"]), 2),
            row.get("preempted", "False") == "True")


def read_before_motion():
    """goal_key -> row of the baseline CSV; {} when it is not there."""
    if not os.path.exists(BEFORE_MOTION):
        return {}
    with open(BEFORE_MOTION, newline="") as stream:
        return {goal_key(r): r for r in csv.DictReader(stream)}


def time_ratio(row):
    return float(row["time_to_goal"]) / float(row["bound"])


def time_ratio_and_replan(rows, preempted, plots):
    """The time ratio per goal (distribution against the baseline and the target) and the replan
    continuity figures of the preempting goals, with their headline rows."""
    before = read_before_motion()
    reached = [r for r in rows if r["reached"] == "True"]
    if not reached:
        return "", []
    matched = [(r, before[goal_key(r)]) for r in reached if goal_key(r) in before]
    after_all = [time_ratio(r) for r in reached]
    after_mapserver = [time_ratio(r) for r in reached if r["map"] in MAPSERVER_MAPS]
    before_plain = [float(b["time_ratio"]) for b in before.values()
                    if b["preempted"] != "True" and b["time_ratio"]]
    before_mapserver = [float(b["time_ratio"]) for b in before.values()
                        if b["preempted"] != "True" and b["time_ratio"]
                        and b["map"] in MAPSERVER_MAPS]
    image = plot_time_ratio_per_goal(reached, before, plots)

    def summary(values):
        if not values:
            return "none"
        return (f"median {fmt(median(values), 2)}, quartiles {fmt(percentile(values, 0.25), 2)} / "
                f"{fmt(percentile(values, 0.75), 2)}, max {fmt(max(values), 2)} "
                f"({len(values)} goals)")

    if before:
        source = (f"Before: the per-goal figures of `{BEFORE_MOTION_COMMIT}` (the commit before "
                  "the cruise and hand-over work) as BENCHMARKS.md gave them, kept in "
                  f"`bench/baseline/{os.path.basename(BEFORE_MOTION)}`: measured on the same "
                  "machine with a RelWithDebInfo build at real_time_factor 2, load average 12-19, "
                  "**not in this run**. No end-to-end CSV of that commit is committed; the "
                  "figures are those of its table.")
        per_goal = table(["map", "goal", "plan now [m]", "before: time / (L / v_max)", "now",
                          "now / before"],
                         [[r["map"], f"({float(r['x']):.2f}, {float(r['y']):.2f})",
                           fmt(float(r["plan_length"]), 2), fmt(float(b["time_ratio"]), 2),
                           fmt(time_ratio(r), 2), fmt(time_ratio(r) / float(b["time_ratio"]), 2)]
                          for r, b in matched])
    else:
        source = ("Before: no baseline file (`bench/baseline/`), so no before figures; only "
                  "this run's.")
        per_goal = ""
    lines = [f"- 3 map_server maps: now {summary(after_mapserver)}"
             + (f"; before {summary(before_mapserver)}" if before else ""),
             f"- all {len(dict.fromkeys(r['map'] for r in reached))} maps: now "
             f"{summary(after_all)}" + (f"; before {summary(before_plain)}" if before else ""),
             f"- target: median <= {TIME_RATIO_TARGET} over the goals of the three map_server "
             "maps and the default map"]
    with_turns = [r for r in reached if r.get("turn_bound")]
    floor_mapserver = [float(r["turn_bound"]) / float(r["bound"]) for r in with_turns
                       if r["map"] in MAPSERVER_MAPS]
    floor_all = [float(r["turn_bound"]) / float(r["bound"]) for r in with_turns]
    if with_turns:
        lines += [
            "- the floor, the lower bound `turn_bound` (the plan's length at max_linear_speed "
            "with the trajectory's acceleration to and from it, plus the time-optimal turns in "
            "place the plan asks for at the controller's yaw-rate and yaw-acceleration limits: "
            "from the heading at the goal's sending to the plan's first direction when more "
            "than start_turn_threshold, and from its last direction to the goal's yaw) over "
            f"L / v_max: 3 map_server maps {summary(floor_mapserver)}; all maps "
            f"{summary(floor_all)}",
            "- time to goal / that floor: "
            f"{summary([float(r['time_to_goal']) / float(r['turn_bound']) for r in with_turns])}"]
    headline = [[f"End to end: time to goal / (L / v_max), median over the {len(after_mapserver)} "
                 f"goals of the map_server maps / all {len(after_all)}",
                 f"{fmt(median(after_mapserver), 2)} / {fmt(median(after_all), 2)}",
                 (f"before ({BEFORE_MOTION_COMMIT}, not this run): "
                  f"{fmt(median(before_mapserver), 2)} / {fmt(median(before_plain), 2)}; "
                  if before else "") + f"target {TIME_RATIO_TARGET}"]]
    if with_turns:
        headline.append([
            "End to end: the floor (turn_bound: plan at v_max with the acceleration ramps, plus "
            f"the time-optimal turns in place it asks for) / (L / v_max), median over the "
            f"{len(floor_mapserver)} / {len(floor_all)} goals",
            f"{fmt(median(floor_mapserver), 2)} / {fmt(median(floor_all), 2)}",
            "time to goal / floor: median "
            f"{fmt(median([float(r['time_to_goal']) / float(r['turn_bound']) for r in with_turns]), 2)}"])
    replan_text = ""
    if preempted:
        replan_rows = []
        for r in preempted:  # "\|": a bar of |dv/dt| would end a Markdown table's cell
            b = before.get(goal_key(r), {})
            acceleration, trail = float(r["peak_acceleration"]), float(r["trail_deviation"])
            replan_rows.append([r["map"], f"({float(r['x']):.1f}, {float(r['y']):.1f})",
                                r["reached"], fmt(time_ratio(r), 2), fmt(acceleration, 2),
                                fmt(1e3 * trail, 1),
                                fmt(float(b["peak_acceleration"]), 2) if b else "n/a",
                                fmt(1e3 * float(b["trail_deviation"]), 1) if b else "n/a"])
            headline.append([f"End to end: new goal ({float(r['x']):.1f}, {float(r['y']):.1f}) "
                             "while moving, peak \\|dv/dt\\| / largest trail from the new "
                             "trajectory",
                             f"{fmt(acceleration, 2)} m/s^2 / {fmt(1e3 * trail, 1)} mm",
                             (f"before ({BEFORE_MOTION_COMMIT}, not this run): "
                              f"{fmt(float(b['peak_acceleration']), 2)} m/s^2 / "
                              f"{fmt(1e3 * float(b['trail_deviation']), 1)} mm; " if b else "")
                             + f"trail asked: {1e3 * TRAIL_TARGET:.0f} mm"])
        replan_header = ["map", "second goal", "reached", "time / (L / v_max)",
                         "peak \\|dv/dt\\| [m/s^2]", "trail [mm]",
                         f"before ({BEFORE_MOTION_COMMIT}): peak \\|dv/dt\\| [m/s^2]",
                         "trail [mm]"]
        replan_text = f"""
Replan continuity: a new goal while under way (the first goal is sent, the second replaces it
once the robot drives at 0.3 m/s; the row is the second goal). Peak |dv/dt| of the true speed
over windows of 0.25 s of simulated time (message stamps), from the second goal to its end;
trail: the largest distance of the true pose from the trajectory published for the second goal
(`~path` of the trajectory generator), over the same span:

{table(replan_header, replan_rows)}
"""
    text = f"""
Time to goal / (plan length / max_linear_speed) per goal (simulated time, plain goals of this
run that were reached). {source}

{image}

{chr(10).join(lines)}

{per_goal}
{replan_text}"""
    return text, headline


def plot_time_ratio_per_goal(reached, before, plots):
    """Per-goal bars sorted by this run's ratio, the baseline's ratio of the same goal beside
    each, both medians and the target line."""
    ordered = sorted(reached, key=time_ratio)
    now = [time_ratio(r) for r in ordered]
    then = [float(before[goal_key(r)]["time_ratio"]) if goal_key(r) in before else math.nan
            for r in ordered]
    positions = range(len(ordered))
    figure, axis = plt.subplots(figsize=(10, 4.8))
    width = 0.4 if before else 0.8
    axis.bar([p - width / 2 if before else p for p in positions], now, width, color="tab:blue",
             label="this run")
    axis.axhline(median(now), color="tab:blue", linestyle="--",
                 label=f"median, this run: {median(now):.2f}")
    if before:
        axis.bar([p + width / 2 for p in positions], then, width, color="lightgrey",
                 edgecolor="grey", label=f"before ({BEFORE_MOTION_COMMIT}, not this run)")
        known = [v for v in then if not math.isnan(v)]
        if known:
            axis.axhline(median(known), color="grey", linestyle="--",
                         label=f"median, before (these goals): {median(known):.2f}")
    axis.axhline(TIME_RATIO_TARGET, color="tab:red", linestyle=":",
                 label=f"target median: {TIME_RATIO_TARGET}")
    axis.axhline(1.0, color="black", linewidth=0.6)
    axis.set_xticks(list(positions))
    axis.set_xticklabels([f"{r['map'][:10]} ({float(r['x']):.1f}, {float(r['y']):.1f}) "
                          f"{float(r['plan_length']):.1f} m" for r in ordered],
                         rotation=60, ha="right", fontsize=7)
    axis.set_ylim(0.0, min(6.0, 1.1 * max(now + [v for v in then if not math.isnan(v)])))
    label_axes(axis, "End to end: time to goal / (plan length / v_max) per goal, sorted",
               ylabel="time / (L / v_max)", legend={"fontsize": 8})
    return save(figure, plots, "end_to_end_time_ratio.png")


def rtf_agreement(every, factors):
    """Per goal, how far the outcomes at the several factors lie apart, and the factor the
    machine delivered (simulated time to goal over its wall time; older CSVs lack it)."""
    keys = list(dict.fromkeys((r["map"], r["goal"]) for r in every))
    rows = []
    for key in keys:
        runs = {r.get("real_time_factor"): r for r in every if (r["map"], r["goal"]) == key}
        if len(runs) < len(factors):
            continue
        done = [runs[f] for f in factors]
        errors = [1e3 * float(r["position_error"]) for r in done]
        plans = [float(r["plan_length"]) for r in done]
        delivered = [f"{float(r['time_to_goal']) / float(r['wall_time']):.1f}"
                     if r.get("wall_time") else "-" for r in done]
        rows.append([key[0], f"({float(done[0]['x']):.2f}, {float(done[0]['y']):.2f})",
                     " ".join(r["reached"][0] for r in done),
                     fmt(max(errors) - min(errors), 2), fmt(1e3 * (max(plans) - min(plans)), 1),
                     " ".join(delivered)])
    if not rows:
        return ""
    return ("\nPer goal across the factors (" + ", ".join(factors) + "): final position errors "
            "apart, plan lengths apart, and the factor the machine delivered (simulated time to "
            "goal / its wall time):\n\n" + table(
                ["map", "goal", "reached", "final errors apart [mm]", "plans apart [mm]",
                 "delivered factor"], rows) + "\n")


def plot_end_to_end(rows, plots):
    figure, axis = plt.subplots(figsize=(7, 4.5))
    for name in dict.fromkeys(r["map"] for r in rows):
        reached = [r for r in rows if r["map"] == name and r["reached"] == "True"]
        axis.scatter([float(r["bound"]) for r in reached],
                     [float(r["time_to_goal"]) for r in reached], label=name)
    plot_bound(axis, rows)
    label_axes(axis, "End to end: time to goal against the bound",
               "plan length / max_linear_speed [s]", "time to goal [s, simulated]",
               legend={"fontsize": 8})
    return save(figure, plots, "end_to_end_time.png")


# ------------------------------------------------------------------ printed-only benchmarks

def obstacles_section(raw, _plots):
    return f"""## Stop for unplanned obstacles

Command: `bench_obstacles` (ROS-free loop: ideal actuation, 10 Hz laser with the default
noise, controller 50 Hz): stopping distance against speed next to the analytic
v L + v^2 / (2 a), and the time lost to a temporary obstacle against the same trajectory
without it.

{code_block(read_text(raw, "obstacles"))}
""", []


def node_cpu_section(raw, _plots):
    return f"""## CPU per node

Command: `bench/bench_node_cpu.py` (launch/sim.launch in real time on the package's map, the
demo's tour of goals): each node's share of one core over the tour, against the whole
system's share. Not part of a quick run.

{code_block(read_text(raw, "node_cpu"))}
""", []


def fuzz_section(raw, _plots):
    rows = read_csv(raw, "fuzz")
    if not rows:
        return "", []
    def result(row):
        text = row["result"]
        for stripped in sorted(STRIPPED_PATHS, key=len, reverse=True):
            text = text.replace(stripped, ".")
        return text
    body = table(["harness", "executions", "seconds", "result"],
                 [[r["harness"], r["executions"], r["seconds"], result(r)] for r in rows])
    fewest = min(int(r["executions"]) for r in rows)
    clean = sum(1 for r in rows if r["result"].startswith("no crash"))
    return f"""## Fuzzing

Command: `scripts/fuzz --runs 1000000 3000` (scripts/bench adds `--csv`; not part of a quick
run): each libFuzzer harness of `test/fuzz/` (clang, `-fsanitize=fuzzer,address,undefined`)
from a fresh copy of its seed corpus until 10^6 executions or 3000 s. A result other than "no
crash, leak or UB" names the sanitizer report; its input is kept in `<clone>_build/fuzz/artifacts/`.

{body}
""", [["Fuzzing: harnesses without a crash, leak or UB report",
       f"{clean} / {len(rows)}", f"fewest executions of a harness: {fewest}"]]


# ------------------------------------------------------------------------------ localisation

def localization_section(raw, _plots):
    rows = read_csv(raw, "localization")
    matcher = read_csv(raw, "scan_matcher")
    if not rows and not matcher:
        return "## Localisation and mapping\n\n(not run)\n", []
    headline, table_rows = [], []
    for r in rows:
        f = {k: float(v) for k, v in r.items()
             if k not in ("scenario", "mode") and v not in ("", "nan")}
        mapping = r["mode"] == "mapping"
        table_rows.append([
            r["scenario"], f"{fmt(f['encoder_noise'], 3)} / {100 * f['wheel_radius_error']:.0f} %",
            f"{int(f['reached'])} / {int(f['goals'])}",
            fmt(100 * f["loc_rms"], 2), fmt(100 * f["loc_worst"], 2),
            fmt(math.degrees(f["loc_heading_worst"]), 2),
            fmt(100 * f["odom_rms"], 1), fmt(100 * f["odom_worst"], 1),
            fmt(math.degrees(f["odom_heading_worst"]), 1),
            fmt(1e3 * f["time_median"], 2), fmt(1e3 * f["time_p95"], 2),
            fmt(100 * f["map_seen"], 1) if mapping else "-",
            fmt(100 * f["map_agreement"], 2) if mapping else "-"])
        if r["scenario"] == "localize_noisy":
            headline.append(["Localisation: pose error along the demo tour, 5x odometry noise + "
                             "1 % wheel radius, RMS / worst",
                             f"{fmt(100 * f['loc_rms'], 2)} / {fmt(100 * f['loc_worst'], 2)} cm",
                             f"raw odometry: {fmt(100 * f['odom_rms'], 1)} / "
                             f"{fmt(100 * f['odom_worst'], 1)} cm"])
        if r["scenario"] == "mapping":
            headline.append(["Mapping: built map agreeing with the true map on its known cells",
                             f"{fmt(100 * f['map_agreement'], 2)} %",
                             f"{fmt(100 * f['map_seen'], 1)} % of the true free cells seen"])
    for r in matcher:
        if r["match"].startswith("every scan"):
            headline.append(["Localisation: scan matching time per scan, 360 beams, median",
                             f"{fmt(1e3 * float(r['time_median']), 3)} ms",
                             f"{fmt(100 * float(r['time_median']) / 0.1, 2)} % of the 10 Hz "
                             "scan period"])
    text = f"""## Localisation and mapping

Command: `bench/bench_localization.py` (launch/sim.launch with use_sim_time and
real_time_factor 2 on the package's map; `localization:=localize` along the demo's tour,
`localization:=mapping` along a tour through every door that only aims at seen space; at the
default encoder noise and at 5 x that noise plus a 1 % wheel-radius error). Errors are the
localizer's `~pose` against the simulator's truth at every scan, and raw wheel odometry's
(`/odom`, carried into the map at the start) in the same run. Processing time per scan is the
node's own measurement (wall clock, the mapping tail being the distance field rebuilds).
Mapping: share of the true map's free cells the built map knows, and agreement (occupied or
not) on the cells it knows. See docs/localization.md.

{table(["scenario", "encoder noise / wheel radius error", "goals", "RMS [cm]", "worst [cm]",
        "heading worst [deg]", "odometry RMS [cm]", "odometry worst [cm]",
        "odometry heading worst [deg]", "time median [ms]", "time p95 [ms]", "free cells seen [%]",
        "map agreement [%]"], table_rows)}

Command: `bench_scan_matcher` (ROS-free, 200 random free poses of the package's map, scans ray
cast by the simulator's scanner):

{read_text(raw, "scan_matcher")}
"""
    return text, headline


# ------------------------------------------------------------------- unknown terrain

def exploration_section(raw, _plots):
    goals = read_csv(raw, "exploration_goals")
    explored = read_csv(raw, "exploration")
    rebuilds = read_csv(raw, "exploration_rebuilds")
    if not goals and not explored:
        return "## Unknown terrain and exploration\n\n(not run)\n", []
    headline, goal_rows = [], []
    maps = list(dict.fromkeys(r["map"] for r in goals))
    all_ratios, compared = [], 0
    for name in maps:
        known = {r["goal"]: r for r in goals if r["map"] == name and r["mode"] == "truth"}
        unknown = {r["goal"]: r for r in goals if r["map"] == name and r["mode"] == "mapping"}
        ratios = [float(unknown[g]["time_to_goal"]) / float(known[g]["time_to_goal"])
                  for g in unknown if g in known and unknown[g]["reached"] == "True"
                  and known[g]["reached"] == "True"]
        all_ratios += ratios
        compared += bool(ratios)

        def reached(rows):
            return f"{sum(r['reached'] == 'True' for r in rows.values())} / {len(rows)}"

        def collisions(rows):
            return max((int(r["collisions"]) for r in rows.values()), default=0)

        goal_rows.append([name, reached(known), reached(unknown), collisions(known),
                          collisions(unknown), fmt(median(ratios), 2) if ratios else "-",
                          fmt(max(ratios), 2) if ratios else "-"])
    if all_ratios:
        unknown_rows = [r for r in goals if r["mode"] == "mapping"]
        headline.append(["Unknown terrain: time to goal against the known-map run, median "
                         f"over {len(all_ratios)} goals on {compared} maps",
                         f"{fmt(median(all_ratios), 2)} x",
                         f"{sum(r['reached'] == 'True' for r in unknown_rows)} / "
                         f"{len(unknown_rows)} reached through unknown terrain"])
    explore_rows = []
    for r in explored:
        f = {k: float(v) for k, v in r.items() if k in (
            "time", "path_length", "mapped_share", "agreement", "saved_agreement",
            "return_distance", "collisions") and v not in ("", "nan")}
        explore_rows.append([r["map"], "yes" if r["finished"] == "True" else "no",
                             fmt(f.get("time", math.nan), 0), fmt(f.get("path_length", math.nan), 1),
                             fmt(100 * f.get("mapped_share", math.nan), 2),
                             fmt(100 * f.get("agreement", math.nan), 2),
                             fmt(100 * f.get("saved_agreement", math.nan), 2),
                             fmt(f.get("return_distance", math.nan), 3),
                             int(f.get("collisions", 0))])
        if r["map"] == "default":
            headline.append(["Exploration of the default map: reachable free area mapped",
                             f"{fmt(100 * f.get('mapped_share', math.nan), 2)} %",
                             f"in {fmt(f.get('time', math.nan), 0)} s, "
                             f"{fmt(f.get('path_length', math.nan), 1)} m driven"])
    rebuild_rows = [[r["map"], r["run"], r["rebuilds"], fmt(1e3 * float(r["median"]), 1),
                     fmt(1e3 * float(r["p95"]), 1), fmt(1e3 * float(r["max"]), 1),
                     fmt(100 * float(r["p95"]) / float(r["period"]), 2)]
                    for r in rebuilds if r["rebuilds"] not in ("", "0")]
    text = f"""## Unknown terrain and exploration

Command: `bench/bench_exploration.py` (launch/sim.launch with use_sim_time and
real_time_factor 2). Goals: the end-to-end benchmark's goals on each map, once on the known
map (`localization:=truth`, the baseline) and once through unknown terrain
(`localization:=mapping`: no map given, the localizer builds it while the robot drives; the
planner crosses unknown cells and the move_base server replans when a map update blocks the
rest of the trajectory). Time ratio: unknown-terrain time to goal / known-map time of the same
goal. See docs/exploration.md.

{table(["map", "known map: reached", "unknown terrain: reached", "collisions known",
        "collisions unknown", "time ratio median", "time ratio worst"], goal_rows)}

Exploration (`explore:=true`): simulated seconds until the explorer reports done (back at the
start, map saved), path driven (true trail), share of the true free area reachable from the
start that the built map knows as free, agreement (occupied or not) of the built map and of the
saved file loaded back by map_publisher with the true map on the cells they know, distance
from the start at the end:

{table(["map", "finished", "time [s]", "path [m]", "mapped [%]", "agreement [%]",
        "saved file agreement [%]", "end from start [m]", "collisions"], explore_rows)}

Roadmap rebuilds: prm_planner rebuilds its roadmap on every map update (no incremental
update); each build's time as the node logs it (wall clock, so a loaded machine shows in the
tail), against the 2 s between map updates and against the builds on the known map (its
first one and those on the controller's obstacle layers) in the same run:

{table(["map", "run", "rebuilds", "median [ms]", "p95 [ms]", "max [ms]",
        "p95 / update period [%]"], rebuild_rows)}
"""
    return text, headline


# -------------------------------------------------------------------------------- document

def header(raw, quick, commit, total):
    times = {name: wall_time(raw, name) for name in
             ("planner_anya", "planner_suite", "trajectory", "controller", "driver",
              "obstacles", "end_to_end", "node_cpu", "fuzz", "scan_matcher", "localization",
              "exploration")}
    timing = ", ".join(f"{name} {t} s" for name, t in times.items() if t is not None)
    if total is not None:
        timing = f"{total} s in all, build included ({timing})"
    notice = ("> **Quick run** (`scripts/bench --quick`): a fixed subset (10 queries per map, "
              "0.5 s OMPL budget, one end-to-end goal per map). Rerun `scripts/bench` for the "
              "full figures.\n\n" if quick else "")
    return f"""# Benchmarks

{notice}- Date: {datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")}
- Commit: `{commit}`
- Machine: {machine()}
- Command: `scripts/bench{" --quick" if quick else ""}` (builds a snapshot of the commit in
  Release, runs every benchmark, writes this file and `docs/bench/*.png`; raw outputs in
  `<clone>_build/bench/` beside the clone)
- Wall time: {timing}

Every figure is a ratio or a distribution against a baseline measured in the same run; raw
times are wall-clock on the machine above. The benchmarks assert nothing.
"""


# ------------------------------------------------------------------------------ soak, large maps

def soak_section(raw, _plots):
    goals = read_csv(raw, "soak_goals")
    memory = read_csv(raw, "soak_memory")
    if not goals:
        return "", []
    rows, headline = [], []
    for name in dict.fromkeys(r["map"] for r in goals):
        mine = [r for r in goals if r["map"] == name]
        reached = sum(1 for r in mine if r["reached"] == "True")
        wall = sum(float(r["wall_seconds"]) for r in mine)
        sim = sum(float(r["sim_seconds"]) for r in mine)
        reasons = {}
        for r in mine:
            if r["reached"] != "True":
                why = r["reason"].split("the goal ", 1)[-1][:60] or "no plan"
                reasons[why] = reasons.get(why, 0) + 1
        rows.append([name, str(len(mine)), str(reached), mine[-1]["collisions"],
                     fmt(sim / wall if wall else float("nan")),
                     "; ".join(f"{n} x {why}" for why, n in sorted(reasons.items(),
                                                                  key=lambda i: -i[1]))])
    body = table(["map", "goals", "reached", "collisions", "sim s / wall s", "not reached: why"],
                 rows)
    growth = table(["map", "node", "goals", "RSS after warm-up [kB]", "at the end [kB]",
                    "peak [kB]", "growth [kB]", "RssAnon after warm-up [kB]",
                    "RssAnon growth [kB]"],
                   [[r["map"], r["node"], r["goals"], r["rss_warm_kb"], r["rss_end_kb"],
                     r["rss_peak_kb"], r["growth_kb"], r.get("anon_warm_kb", ""),
                     r.get("anon_growth_kb", "")] for r in memory])
    total = len(goals)
    reached = sum(1 for r in goals if r["reached"] == "True")
    worst = max((int(r["growth_kb"]) for r in memory), default=0)
    headline.append(["Soak: random goals reached", f"{reached} / {total}",
                     f"largest RSS growth of a node after warm-up: {worst} kB"])
    return f"""## Soak

Command: `bench/bench_soak.py --benchmark-dir DIR --goals 200 --real-time-factor F` (not run
by scripts/bench unless `--soak`): random goals over the three map_server maps (free and
connected in the planner's inflated map, 1.5-10 m apart, random heading, fixed seed), one
sim.launch per map, each goal through the move_base action; memory is each node's VmRSS after
the first 5 goals (warm-up) and after the last, and its anonymous part (RssAnon: heap and
stacks, without the pages of the binary and its libraries); every node's memory over the whole
run is in `soak_memory_samples.csv` (every 5 s of wall time). "sim s / wall s" is the
real-time factor the machine held over the map's goals.

{body}

{growth}
""", headline


def large_map_section(raw, _plots):
    rows = read_csv(raw, "large_map")
    if not rows:
        return "", []
    body = table(["case", "cells", "exit", "wall [s]", "roadmap [s]", "query [s]", "peak RSS [MB]",
                  "path [m]", "last lines of output"],
                 [[r["case"], f'{r["width"]} x {r["height"]}', r["exit_status"], r["wall_seconds"],
                   fmt(float(r["build_seconds"])), fmt(float(r["query_seconds"])),
                   r["peak_rss_mb"], fmt(float(r["path_length"])),
                   re.sub(r"\S*/(rooms_\S+)", r"\1", r["message"]).replace(" | ", "; ")]
                  for r in rows])
    return f"""## Maps at the limit

Command: `bench/bench_large_map.py --plan-map plan_map`: a 10000 x 10000 map_server map (0.05
m per cell, 500 m x 500 m, ten rooms joined by 2 m doors at alternating ends) through
`plan_map` (the planner library the prm_planner node runs: loading, inflation, roadmap,
query, and drawing its PNG, all in "wall") under `/usr/bin/time`; then the same map one column
wider, over the limit of 10^8 cells, which must be refused.

{body}
""", []


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--raw", required=True)
    parser.add_argument("--markdown", required=True)
    parser.add_argument("--plots", required=True)
    parser.add_argument("--commit", required=True, help="what was built, for the header")
    parser.add_argument("--source-dir", help="where the benchmarked sources were")
    parser.add_argument("--strip", action="append", default=[], help="a path to show as .")
    parser.add_argument("--total-seconds", type=int, help="wall time of the whole run")
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    for path in [args.source_dir] + args.strip:
        if path:
            STRIPPED_PATHS.extend({path, os.path.realpath(path)})
    os.makedirs(args.plots, exist_ok=True)
    sections, headline = [], []
    for section in (planner_section, trajectory_section, handover_section, controller_section,
                    driver_section, obstacles_section, end_to_end_section, node_cpu_section,
                    fuzz_section, localization_section, soak_section, large_map_section,
                    exploration_section):
        text, rows = section(args.raw, args.plots)
        sections.append(text)
        headline += rows
    summary = table(["figure", "value", "baseline, same run"], headline)
    document = "\n".join([header(args.raw, args.quick, args.commit, args.total_seconds), "## Headline\n", summary, ""] + sections
                         + ["---\n", SOURCES, ""])
    with open(args.markdown, "w") as stream:
        stream.write(document)


if __name__ == "__main__":
    main()
