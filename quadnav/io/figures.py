"""The figures of one run (``figures/*.png``) and of a sweep (``quadnav-report --plots``).

Per run, ``write_figures(out_dir, state)`` draws what the run made (``state`` is the
pipeline's RunState; any field may be None):

- ``cost_map.png``: height map and cost map, start and goal, the body path, and the
  footholds in one colour per leg (when maps exist): side by side, or for a long, narrow
  world (x extent over ``WIDE_ASPECT`` times the y extent) one above the other, each as wide
  as the figure, so the terrain stays legible;
- ``stability_margin.png``: the margin over motion time, IK failures and self
  collisions marked (when a motion exists);
- ``foot_heights.png``: each foot's commanded height over motion time (when a motion exists).

Figures are drawn on ``matplotlib.figure.Figure`` with the Agg canvas, never pyplot, so
nothing global is touched and any number of runs can draw in one process.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from quadnav.io.trace_topics import LEG_COLORS
from quadnav.robot.spec import LIMB_NAMES

DPI = 110
WIDE_ASPECT = 2.0  # maps longer than this times their width are drawn one above the other
LEG_MARKERS = ("^", "v", "s", "o")  # limbs 1 FL, 2 FR, 3 BR, 4 BL


def _figure(w: float, h: float, ncols: int = 1, nrows: int = 1):
    fig = Figure(figsize=(w, h), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, squeeze=False)
    return fig, axes.ravel()


def _save(fig: Figure, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return path


def write_figures(out_dir: str | Path, state) -> list[Path]:
    """Draw the run's figures into ``out_dir``; returns the files written (maybe none)."""
    out_dir = Path(out_dir)
    written = []
    if getattr(state, "maps", None) is not None:
        written.append(cost_map_figure(out_dir / "cost_map.png", state))
    motion = getattr(state, "motion", None)
    if motion is not None and motion.n_ticks > 0:
        written.append(stability_figure(out_dir / "stability_margin.png", motion))
        written.append(foot_heights_figure(out_dir / "foot_heights.png", motion))
    return written


def _extent(grid) -> tuple[float, float, float, float]:
    xmin, ymin, xmax, ymax = grid.bounds
    h = 0.5 * grid.resolution
    return (xmin - h, xmax + h, ymin - h, ymax + h)


def map_layout(grid) -> tuple[float, float, int, int]:
    """(width, height, ncols, nrows) of the map figure: two panels side by side, or for a long,
    narrow map (aspect > WIDE_ASPECT) stacked, the figure's height following the map's aspect."""
    xmin, xmax, ymin, ymax = _extent(grid)
    aspect = (xmax - xmin) / max(ymax - ymin, 1e-9)
    if aspect <= WIDE_ASPECT:
        return 12.0, 5.0, 2, 1
    panel = float(np.clip(10.0 / aspect, 1.2, 5.0))  # a 10 in wide map panel, at equal scales
    return 12.0, 2 * (panel + 0.9) + 0.4, 1, 2


def cost_map_figure(path: Path, state) -> Path:
    maps = state.maps
    w, h, ncols, nrows = map_layout(maps.height)
    fig, (ax_h, ax_c) = _figure(w, h, ncols=ncols, nrows=nrows)
    shrink = 0.8 if nrows == 1 else 1.0
    # origin="lower": data[iy, ix] has y growing with the row, as the world's y axis
    im = ax_h.imshow(maps.height.data, origin="lower", extent=_extent(maps.height), cmap="terrain")
    fig.colorbar(im, ax=ax_h, label="height (m)", shrink=shrink)
    ax_h.set_title("height map")
    cost = np.where(np.isfinite(maps.cost.data), maps.cost.data, np.nan)
    top = np.nanmax(cost) if np.isfinite(cost).any() else 1.0
    vmax = 1.0 if top <= 1.0 else float(top)  # normalised costs: keep 0..1 so maps compare
    im = ax_c.imshow(
        cost, origin="lower", extent=_extent(maps.cost), cmap="magma_r", vmin=0.0, vmax=vmax
    )
    fig.colorbar(im, ax=ax_c, label="foothold cost", shrink=shrink)
    ax_c.set_title("foothold cost map")
    for ax in (ax_h, ax_c):
        _overlay(ax, state)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_aspect("equal")
    handles, labels = ax_c.get_legend_handles_labels()
    if handles:  # below the maps, so it hides nothing
        fig.legend(handles, labels, loc="outside lower center", ncols=len(handles), fontsize=8)
    world = getattr(state, "world", None)
    if world is not None:
        fig.suptitle(f"world: {world.name}")
    return _save(fig, path)


def _overlay(ax, state) -> None:
    """Start and goal, body path, and footholds (one colour per leg) on one axis."""
    path = getattr(state, "body_path", None)
    if path is not None and len(path.poses):
        ax.plot(path.poses[:, 0], path.poses[:, 1], "-", color="gold", lw=1.5, label="body path")
    steps = getattr(state, "footsteps", None)
    if steps is not None:
        initial = np.asarray(steps.initial)
        legs = np.asarray(steps.legs)
        targets = np.asarray(steps.targets).reshape(-1, 3)
        for limb in range(1, 5):
            pts = np.vstack([initial[limb - 1 : limb], targets[legs == limb]])
            ax.scatter(
                pts[:, 0],
                pts[:, 1],
                s=16,
                marker=LEG_MARKERS[
                    limb - 1
                ],  # feet retrace each other's footholds: shape tells them apart
                color=LEG_COLORS[limb - 1][:3],
                edgecolors="k",
                lw=0.3,
                alpha=0.85,
                label=f"{limb} {LIMB_NAMES[limb].replace('_', ' ')}",
                zorder=3,
            )
    world = getattr(state, "world", None)
    if world is not None:
        for (x, y, yaw), marker, name in ((world.start, "o", "start"), (world.goal, "*", "goal")):
            ax.plot(
                [x],
                [y],
                marker,
                color="cyan" if name == "start" else "red",
                ms=10,
                mec="k",
                label=name,
                zorder=4,
            )
            ax.annotate(
                "",
                (x + 0.25 * np.cos(yaw), y + 0.25 * np.sin(yaw)),
                (x, y),
                arrowprops={"arrowstyle": "->", "color": "k"},
            )


def _mark_ticks(ax, times: np.ndarray, flags: np.ndarray, color: str, label: str) -> None:
    """Shade the runs of consecutive ticks where ``flags`` is set (one span per run)."""
    flags = np.asarray(flags, bool)
    if not flags.any():
        return
    dt = times[1] - times[0] if len(times) > 1 else 1.0
    edges = np.diff(np.concatenate([[0], flags.astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    for i, (a, b) in enumerate(zip(starts, ends, strict=False)):
        ax.axvspan(
            times[a] - dt / 2,
            times[b] + dt / 2,
            color=color,
            alpha=0.3,
            lw=0,
            label=label if i == 0 else None,
        )


def stability_figure(path: Path, motion) -> Path:
    fig, (ax,) = _figure(9, 3.5)
    t = motion.times
    ax.plot(t, motion.stability_margin, color="tab:blue", lw=1.2, label="stability margin")
    ax.axhline(0.0, color="k", lw=0.8)
    _mark_ticks(ax, t, ~np.asarray(motion.ik_ok, bool), "red", "IK failure")
    _mark_ticks(ax, t, motion.self_collision, "orange", "self collision")
    _mark_ticks(ax, t, motion.env_collision, "purple", "environment collision")
    ax.set_xlabel("motion time (s)")
    ax.set_ylabel("margin (m)")
    ax.set_title("stability margin (negative: CoM outside the support polygon)")
    ax.legend(loc="best", fontsize=8)
    return _save(fig, path)


def foot_heights_figure(path: Path, motion) -> Path:
    fig, (ax,) = _figure(9, 3.5)
    t = motion.times
    feet = np.asarray(motion.feet)
    for limb in range(1, 5):
        ax.plot(
            t,
            feet[:, limb - 1, 2],
            color=LEG_COLORS[limb - 1][:3],
            lw=1.2,
            label=f"{limb} {LIMB_NAMES[limb].replace('_', ' ')}",
        )
    ax.set_xlabel("motion time (s)")
    ax.set_ylabel("foot height (m)")
    ax.set_title("commanded foot heights")
    ax.legend(loc="best", fontsize=8, ncols=4)
    return _save(fig, path)


# ---- sweep figures (quadnav-report --plots) --------------------------------------------------


def sweep_figures(df, out_dir: str | Path) -> list[Path]:
    """Search time per world and body planner, and success rate, from the report's DataFrame."""
    out_dir = Path(out_dir)
    written = []
    if df.empty:
        return written
    planner = df["planner_body"].fillna("?") if "planner_body" in df else "?"
    data = df.assign(planner_body=planner, world=df["world"].fillna("?"))
    worlds = sorted(data["world"].unique())
    planners = sorted(data["planner_body"].unique())
    width = 0.8 / max(len(planners), 1)
    x = np.arange(len(worlds))

    fig, axes = _figure(11, 4, ncols=2)
    for ax, col, title in zip(
        axes,
        ("hl_search_s", "step_search_s"),
        ("HL trajectory search", "step sequence search"),
        strict=False,
    ):
        for i, p in enumerate(planners):
            sub = data[data["planner_body"] == p]
            g = (
                sub.groupby("world")[col].agg(["mean", "std"]).reindex(worlds)
                if col in sub
                else None
            )
            if g is None:
                continue
            ax.bar(
                x + (i - (len(planners) - 1) / 2) * width,
                g["mean"],
                width,
                yerr=g["std"].fillna(0.0),
                capsize=3,
                label=p,
            )
        ax.set_xticks(x, worlds)
        ax.set_ylabel("search time (s)")
        ax.set_title(title)
        ax.legend(title="planner/body", fontsize=8)
    written.append(_save(fig, out_dir / "search_time.png"))

    fig, (ax,) = _figure(6, 4)
    from quadnav.io.tables import succeeded  # (pandas: only sweep figures need it)

    ok = data.assign(success=succeeded(data).astype(float))
    for i, p in enumerate(planners):
        rate = ok[ok["planner_body"] == p].groupby("world")["success"].mean().reindex(worlds)
        ax.bar(x + (i - (len(planners) - 1) / 2) * width, rate, width, label=p)
    ax.set_xticks(x, worlds)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("success rate (clean walks)")
    ax.legend(title="planner/body", fontsize=8)
    written.append(_save(fig, out_dir / "success_rate.png"))
    return written


# ---- rejection reasons (quadnav-report --reasons) ---------------------------------------------

REASON_UNITS = {
    "body": "candidate torso states turned down",
    "steps": "candidate footholds turned down",
    "crawl": "failed ticks (unstable: runs)",
}


def reasons_figure(table, path: str | Path) -> Path:
    """The table of ``quadnav.io.reasons.reasons_table``: a panel per stage (body planner,
    step planner, crawl), a group of bars per reason, one bar per world (and planner, when a
    world ran several), each count summed over the world's runs. A panel whose nonzero
    counts span more than a hundredfold is drawn on a log scale (a zero bar is then absent)."""
    from quadnav.io.reasons import STAGES, stage_reasons

    stages = [s for s in STAGES if len(table) and (table["stage"] == s).any()]
    fig, axes = _figure(5.0 * max(len(stages), 1), 4.2, ncols=max(len(stages), 1))
    if not stages:
        axes[0].text(0.5, 0.5, "no runs", ha="center", va="center", transform=axes[0].transAxes)
        axes[0].set_axis_off()
    for ax, stage in zip(axes, stages, strict=False):
        rows = table[table["stage"] == stage]
        reasons = stage_reasons(table, stage)
        several = rows.groupby("world")["planner"].nunique().max() > 1
        x = np.arange(len(reasons))
        width = 0.8 / max(len(rows), 1)
        values = []
        for i, (_, r) in enumerate(rows.iterrows()):
            v = np.array([float(r[c]) for c in reasons])
            values.append(v)
            label = f"{r['world']} / {r['planner']}" if several else str(r["world"])
            ax.bar(x + (i - (len(rows) - 1) / 2) * width, v, width, label=label)
        every = np.concatenate(values) if values else np.zeros(0)
        positive = every[every > 0]
        if len(positive) and positive.max() > 100 * positive.min():
            ax.set_yscale("log")
        elif not len(positive):  # nothing to draw: say why rather than show an empty axis
            ax.set_ylim(0, 1)
            none = "no run has these counts" if rows["counted"].sum() == 0 else "all 0"
            ax.text(0.5, 0.5, none, ha="center", va="center", transform=ax.transAxes)
        ax.set_xticks(x, reasons, rotation=30, ha="right")
        ax.set_ylabel(f"{REASON_UNITS.get(stage, 'count')}, summed")
        ax.set_title(STAGES[stage][0].split(":")[0] + f" ({STAGES[stage][1]})")
        ax.legend(title="world / planner" if several else "world", fontsize=7, title_fontsize=8)
    return _save(fig, Path(path))
