#!/usr/bin/python3
"""The report of an aggregated experiment folder (aggregate.py computes it): the markdown tables
(results.md) and the Fig. 6 and Fig. 7 analogues (fig6_entropy.png, fig7_traffic.png, when
python3-matplotlib is installed)."""
import os

def fmt(v, digits=1):
    if v is None:
        return "-"
    if isinstance(v, float):
        return ("%." + str(digits) + "f") % v
    return str(v)


def markdown(result):
    lines = []
    levels = result["levels"]
    lines.append("| config | trials | " + " | ".join("%d %%" % round(100 * l) for l in levels) + " | final |")
    lines.append("|---|---|" + "---|" * len(levels) + "---|")
    for c in result["configs"]:
        row = result["table_one"][c]
        cells = []
        for l in levels:
            t = row["levels"][str(l)]
            cells.append("%.1f s" % t if t is not None else "(%.1f %%)" % row["final_percent"])
        lines.append("| %s | %d | %s | %.1f %% |" % (c, result["entropy"][c]["trials"], " | ".join(cells), row["final_percent"]))
    lines.append("")
    lines.append("Reference: %.0f bits (largest mean final reduction)." % result["reference_reduction_bits"])
    lines.append("")
    lines.append("| config | map_delta B/s | view_delta B/s | point_delta B/s | telemetry B/s | novel points (cf.) B/s | raw depth (cf.) B/s |")
    lines.append("|---|---|---|---|---|---|---|")
    for c in result["configs"]:
        m = result["traffic"][c]["mean_bytes_per_s_per_robot"]
        lines.append("| %s | %s | %s | %s | %s | %s | %s |" % (
            c, fmt(m.get("map_delta"), 0), fmt(m.get("view_delta"), 0), fmt(m.get("point_delta"), 0),
            fmt(m.get("telemetry"), 0), fmt(m.get("novel_points_bytes"), 0), fmt(m.get("raw_depth_bytes"), 0)))
    lines.append("")
    lines.append("Bytes per simulated second per robot, mean over trials (payload overheard by the monitor; cf. = counterfactual);")
    lines.append("each run's bytes over its own simulated length.")
    lines.append("")
    lines.append("| config | map_delta kB | view_delta kB | point_delta kB | telemetry kB | novel points (cf.) kB | raw depth (cf.) kB |")
    lines.append("|---|---|---|---|---|---|---|")
    for c in result["configs"]:
        m = result["traffic"][c].get("bytes_per_robot", {})
        k = lambda key: fmt(m[key] / 1000.0, 0) if isinstance(m.get(key), (int, float)) else "-"  # noqa: E731
        lines.append("| %s | %s | %s | %s | %s | %s | %s |" % (
            c, k("map_delta"), k("view_delta"), k("point_delta"), k("telemetry"), k("novel_points_bytes"),
            k("raw_depth_bytes")))
    lines.append("")
    lines.append("Bytes per robot over the whole run, mean over trials.")
    lines.append("")
    lines.append("| config | collisions (total) | simulated end s | real-time factor | wall s | robot CPU s per sim s | components per robot | views known | outcomes |")
    lines.append("|---|---|---|---|---|---|---|---|---|")
    for c in result["configs"]:
        r = result["runs"][c]
        pm = lambda k, d=1: "%s +- %s" % (fmt(r[k]["mean"], d), fmt(r[k]["se"], d)) if r.get(k, {}).get("mean") is not None else "-"  # noqa: E731
        lines.append("| %s | %d | %s | %s | %s | %s | %s | %s | %s |" % (
            c, r["collisions_total"], pm("end_s", 1), pm("real_time_factor", 2), pm("wall_s", 0),
            pm("robot_cpu_s_per_sim_s", 2), pm("components_per_robot", 0), pm("views_known", 0),
            ", ".join(str(o) for o in r["outcomes"])))
    spots = [(c, trial, g) for c in result["configs"] for trial, gs in sorted(result["runs"][c].get("collision_spots", {}).items())
             for g in gs]
    if spots:
        lines.append("")
        lines.append("| config | trial | robot | events | first s | last s | position (x, y, z) m |")
        lines.append("|---|---|---|---|---|---|---|")
        for c, trial, g in spots:
            lines.append("| %s | %s | %s | %d | %.1f | %.1f | (%.2f, %.2f, %.2f) |" % (
                c, trial, g["robot"], g["count"], g["first_s"], g["last_s"], *g["position"]))
        lines.append("")
        lines.append("Collision events (world_sim.json) grouped per robot and spot (within 0.5 m).")
    return "\n".join(lines) + "\n"


def plot(result, exp_dir, suffix=""):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    grid = result["grid_s"]
    fig, ax = plt.subplots(figsize=(8, 5))
    for c in result["configs"]:
        m = result["entropy"][c]["mean"]
        se = result["entropy"][c]["se"]
        ax.plot(grid, [v / 1e6 for v in m], label="%s (%d trials)" % (c, result["entropy"][c]["trials"]))
        ax.fill_between(grid, [(a - b) / 1e6 for a, b in zip(m, se)], [(a + b) / 1e6 for a, b in zip(m, se)], alpha=0.25)
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel("entropy reduction (Mbit)")
    ax.set_title("Fig. 6 analogue: mean entropy reduction, standard-error bands")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(exp_dir, "fig6_entropy%s.png" % suffix), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 5))
    styles = {"map_delta": ("components + supports", "-"), "view_delta": ("views", "--"),
              "point_delta": ("novel points (measured)", "-"), "raw_depth_bytes": ("raw depth (counterfactual)", ":")}
    for c in result["configs"]:
        rates = result["traffic"][c]["rate_per_robot"]
        for stream, (label, style) in styles.items():
            series = rates.get(stream)
            if not series or max(series) <= 0:
                continue
            if stream == "raw_depth_bytes" and c != result["configs"][0]:
                continue  # the same camera in every configuration
            ax.plot(grid, [v / 1000.0 if v > 0 else float("nan") for v in series], style, label="%s %s" % (c, label))
    ax.set_yscale("log")
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel("team data rate per robot (kB/s)")
    ax.set_title("Fig. 7 analogue: data rate per robot (5 s windows)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(exp_dir, "fig7_traffic%s.png" % suffix), dpi=120)
    plt.close(fig)
    return True
