"""Turn an episode of the transport domain into a summary, a trajectory table and figures."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from egta_core.atomic import write_bytes_atomic, write_text_atomic
from egta_core.planning.episode import Episode
from egta_core.planning.episode_files import NO_MATPLOTLIB, matplotlib_available

from .simulator import DONE

#: Each role's colour (colour-blind-safe pairs: red/blue for the paper's roles, orange/purple for the others).
ROLE_COLOURS = {"leader": "#d62728", "follower": "#1f77b4", "yield": "#ff7f0e", "detour": "#9467bd"}
HUMAN_COLOURS = ("#e6b800", "#2ca02c", "#9467bd")


#: The evaluation horizon T the failure penalty bounds (the paper's T = 100).
EVALUATION_HORIZON = 100


def failure_penalty(domain, final_state, horizon: int = EVALUATION_HORIZON) -> tuple[list[float], float]:
    """What a run that has not reached the goal is charged on top of its costs: ``([robot 1, ..., robot N], team)``.

    Two parts, documented in docs/collaborative_transport.md, each with robot ``i``'s own
    weights ``p^i`` (the team's: their mean):

    - the time cost of the way left at the nominal speed, ``p1 * d / (terminal_speed * dt)``
      (the cost-to-go of the planners' look-ahead), so getting closer is better;
    - a fixed charge equal to the most an arriving run can pay in the other terms over the
      whole horizon — ``T (p2 / d_min + p3 * max_force)`` per robot, ``T p2 / d_min`` for the
      team — so a run that never arrives can never score cheaper than one that does.
    """
    p = domain.params
    steps_left = float(np.hypot(final_state[0] - p.goal_x, final_state[1] - p.goal_y)) / (p.terminal_speed * p.dt)
    per_robot = [
        p1 * steps_left + horizon * p2 / p.min_distance + horizon * p3 * force
        for p1, p2, p3, force in zip(
            p.team("time_cost"), p.team("proximity_cost"), p.team("control_cost"), p.team("max_force"), strict=True
        )
    ]
    return per_robot, p.time_cost * steps_left + horizon * p.proximity_cost / p.min_distance


def summarize(domain, episode: Episode, horizon: int = EVALUATION_HORIZON) -> dict:
    """The ``summary.json`` dictionary of an episode.

    ``team_cost`` is the paper's team objective: the time and collision-avoidance terms
    summed over the steps taken (no control term), ``sum_t p1 + p2 / d_h``, with the two
    robots' weights averaged when they differ.
    ``scored_player_costs`` / ``scored_team_cost`` add :func:`failure_penalty` to a run that
    has not reached the goal (and equal the raw costs for one that has).
    """
    p = domain.params
    before = episode.states[:-1]
    distance = domain.simulator.human_distance(before) if len(before) else np.zeros(0)
    all_distance = domain.simulator.human_distance(episode.states)
    team = float(np.sum(p.time_cost + p.proximity_cost / np.maximum(distance, p.min_distance)))
    inside = all_distance < p.collision_distance
    entries = int(inside[0]) + int(np.sum(inside[1:] & ~inside[:-1]))
    success = bool(episode.states[-1, DONE] > 0.5)
    player_penalty, team_penalty = (
        failure_penalty(domain, episode.states[-1], horizon) if not success else ([0.0] * len(domain.players), 0.0)
    )
    time_to_goal = float(episode.steps * p.dt) if success else float("nan")
    return {
        "player_costs": [float(c) for c in episode.player_costs],
        "team_cost": team,
        "scored_player_costs": [float(c) + x for c, x in zip(episode.player_costs, player_penalty, strict=True)],
        "scored_team_cost": team + team_penalty,
        "failure_penalty": [*player_penalty, team_penalty],
        "time_to_goal": time_to_goal,
        "success": success,
        "steps": int(episode.steps),
        "collisions": entries,
        "collision_steps": int(inside.sum()),
        "min_human_distance": float(all_distance.min()),
        "plan_seconds": [float(s) for s in episode.plan_seconds],
        "roles": episode.switches,
    }


def trajectory_csv(domain, episode: Episode) -> str:
    """``trajectory.csv``: one row per step (state before it, roles, costs) and a last row for the final state."""
    robots = domain.simulator.robot_positions(episode.states)
    distance = domain.simulator.human_distance(episode.states)
    players = domain.players
    header = [
        "step",
        "time",
        "rod_x",
        "rod_y",
        "rod_angle",
        *(f"robot{i + 1}_{axis}" for i in range(len(players)) for axis in "xy"),
        *(f"human{h + 1}_{axis}" for h in range(domain.simulator.humans) for axis in "xy"),
        "human_distance",
    ]
    header += [f"role:{p}" for p in players] + [f"cost:{p}" for p in players]
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    dt = domain.params.dt
    for t, state in enumerate(episode.states):
        row = [
            t,
            repr(round(t * dt, 10)),
            *(repr(float(v)) for v in (state[0], state[1], state[4])),
            *(repr(float(v)) for v in robots[t].ravel()),
            *(repr(float(state[6 + 4 * h + axis])) for h in range(domain.simulator.humans) for axis in (0, 1)),
            repr(float(distance[t])),
        ]
        if t < episode.steps:
            row += [domain.roles[i][r] for i, r in enumerate(episode.roles[t])]
            row += [repr(float(c)) for c in episode.costs[t]]
        else:
            row += [""] * (2 * len(players))
        writer.writerow(row)
    return buffer.getvalue()


GOAL_COLOUR = "#7f7f7f"  # no role uses grey
ROD_COLOUR = "black"


def _snapshots(upto: int) -> list[int]:
    every = max(1, upto // 12)
    return sorted(set(range(0, upto + 1, every)) | {upto})


def _draw(ax, domain, episode: Episode, upto: int, title: str) -> None:
    """Rod snapshots (robots coloured by role) with each human drawn at the same instants, fading with age."""
    from matplotlib.lines import Line2D

    p = domain.params
    sim = domain.simulator
    robots = sim.robot_positions(episode.states[: upto + 1])
    ax.set_aspect("equal")
    # the whole episode's extent (fixed over an animation's frames), at least the paper's 10 m square
    points = np.concatenate(
        [
            sim.robot_positions(episode.states).reshape(-1, 2),
            sim.human_positions(episode.states).reshape(-1, 2),
            sim.human_goals,
            sim.robot_goals,
            [[0.0, 0.0], [10.0, 10.0]],
        ]
    )
    low, high = points.min(axis=0) - 0.5, points.max(axis=0) + 0.5
    ax.set_xlim(low[0], high[0])
    ax.set_ylim(low[1], high[1])
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(alpha=0.2)
    snapshots = _snapshots(upto)
    fade = {t: 0.15 + 0.85 * (k + 1) / len(snapshots) for k, t in enumerate(snapshots)}  # older = fainter
    for i, colour in enumerate(HUMAN_COLOURS[: sim.humans]):
        column = 6 + 4 * i
        path = episode.states[: upto + 1, column : column + 2]
        ax.plot(path[:, 0], path[:, 1], color=colour, lw=0.8, alpha=0.4)
        for t in snapshots:  # the human where it was when the rod was drawn
            ax.plot(*path[t], "o", color=colour, ms=4 if t != upto else 9, alpha=fade[t])
        ax.add_patch(_circle(path[-1], p.collision_distance, colour))
        ax.plot(*sim.human_goals[i], "x", color=colour, ms=9, mew=2)
    team = len(domain.players)
    for i in range(team):
        ax.plot(robots[:, i, 0], robots[:, i, 1], color="#8c564b", lw=0.8, alpha=0.4)
    ax.plot(*sim.goal, "*", color=GOAL_COLOUR, ms=14, mec="black", mew=0.5)
    for i in range(team):
        ax.plot(*sim.robot_goals[i], "x", color=GOAL_COLOUR, ms=9, mew=2)
    for t in snapshots:
        ax.plot(robots[t, :, 0], robots[t, :, 1], color=ROD_COLOUR, lw=2, alpha=fade[t])
        row = min(t, episode.steps - 1)
        if episode.steps:
            for i in range(team):
                role = domain.roles[i][episode.roles[row, i]]
                ax.plot(*robots[t, i], "o", color=ROLE_COLOURS[role], ms=5 if t != upto else 8, alpha=fade[t])
    handles = [
        Line2D([], [], color=ROD_COLOUR, lw=2, label="rod; fainter = earlier"),
        *(
            Line2D([], [], marker="o", ls="", color=ROLE_COLOURS[role], label=f"robot end, {role}")
            for role in domain.roles[0]
        ),
        *(
            Line2D([], [], marker="o", ls="", color=c, label=f"human {i + 1}, same instants")
            for i, c in enumerate(HUMAN_COLOURS[: sim.humans])
        ),
        Line2D([], [], marker="x", ls="", color=HUMAN_COLOURS[0], mew=2, label="human goal (its colour)"),
        Line2D([], [], marker="*", ls="", color=GOAL_COLOUR, ms=12, label="rod goal"),
        Line2D([], [], marker="x", ls="", color=GOAL_COLOUR, mew=2, label="robot end goal"),
    ]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7, frameon=False)
    ax.set_title(title, fontsize=10)


def _draw_roles(ax, domain, episode: Episode, steps_per_role: int | None = None) -> None:
    """Each robot's role at each step, period boundaries marked."""
    from matplotlib.patches import Patch

    team = len(domain.players)
    for i in range(team):
        # one bar per run of steps in one role (a bar per step made this figure take a second to draw)
        held = np.asarray(episode.roles[: episode.steps, i])
        if not len(held):
            continue
        starts = np.flatnonzero(np.r_[True, held[1:] != held[:-1]])
        ends = np.r_[starts[1:], len(held)]
        for index in np.unique(held):
            runs = [(int(a), int(b - a)) for a, b in zip(starts, ends, strict=True) if held[a] == index]
            colour = ROLE_COLOURS[domain.roles[i][int(index)]]
            ax.broken_barh(runs, (i - 0.4, 0.8), facecolors=colour, edgecolor="none")
    for switch in episode.switches:
        ax.axvline(switch["step"], color="black", lw=0.5, alpha=0.5)
    ax.set_yticks(list(range(team)), list(domain.players), fontsize=8 if team > 4 else None)
    ax.set_xlim(0, max(episode.steps, 1))
    ax.set_xlabel(f"step (dt = {domain.params.dt:g} s; thin lines: role switches)")
    ax.legend(
        handles=[Patch(color=ROLE_COLOURS[r], label=r) for r in domain.roles[0]],
        fontsize=7,
        loc="upper left",
        bbox_to_anchor=(1.02, 1.0),
        frameon=False,
    )


def _circle(centre, radius, colour):
    from matplotlib.patches import Circle

    return Circle(tuple(centre), radius, color=colour, alpha=0.15)


def plot_trajectory(domain, episode: Episode, path: Path, title: str = "") -> None:
    """The paper's Figure 1/2, with a role timeline under it: rod and robots by role, humans in time, goals."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    extra = max(0, len(domain.players) - 2)  # a taller timeline for a team
    fig, (ax, roles) = plt.subplots(
        2,
        1,
        figsize=(8.4, 7.4 + 0.2 * extra),
        dpi=120,
        gridspec_kw={"height_ratios": [6, 1 + 0.3 * extra]},
    )
    # a fixed layout (inches from the edges: the legends' column on the right, the two-line title on top);
    # constrained_layout gave the same picture at 40 % of the figure's drawing time
    width, height = fig.get_size_inches()
    fig.subplots_adjust(
        left=0.75 / width, right=1 - 2.1 / width, top=1 - 0.55 / height, bottom=0.55 / height, hspace=0.9 / height * 2.5
    )
    summary = summarize(domain, episode)
    caption = (
        f"{title}\nsteps {summary['steps']}, success {summary['success']}, collisions "
        f"{summary['collisions']}, min distance {summary['min_human_distance']:.2f} m"
    )
    _draw(ax, domain, episode, episode.steps, caption.strip())
    _draw_roles(roles, domain, episode)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    plt.close(fig)
    write_bytes_atomic(path, buffer.getvalue())


def animate_trajectory(domain, episode: Episode, path: Path, title: str = "", frame_every: int = 4) -> None:
    """An animated GIF of the episode: a frame every ``frame_every`` steps, 5 frames a second.

    Each frame is drawn once and read from the canvas (matplotlib's ``FuncAnimation.save`` drew every
    frame three times), and the layout is computed on the first frame and kept: later frames differ only
    in what the axes show and the step in the title.
    """
    import matplotlib

    matplotlib.use("Agg")
    import io

    import matplotlib.pyplot as plt
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    fig, ax = plt.subplots(figsize=(6.8, 4.6), dpi=80, constrained_layout=True)  # room for the legend
    canvas = FigureCanvasAgg(fig)  # drawn and read as pixels, whatever backend pyplot has
    steps = list(range(0, episode.steps + 1, frame_every))
    if steps[-1] != episode.steps:
        steps.append(episode.steps)
    frames = []
    try:
        for t in steps:
            ax.clear()
            _draw(ax, domain, episode, t, f"{title} step {t}".strip())
            canvas.draw()
            if t == steps[0]:
                fig.set_layout_engine("none")  # keep the first frame's layout for the rest
            pixels = Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba(), "raw", "RGBA", 0, 1)
            frames.append(pixels.convert("RGB"))  # opaque: RGB quantises to the GIF palette better
    finally:
        plt.close(fig)
    data = io.BytesIO()
    frames[0].save(data, format="GIF", save_all=True, append_images=frames[1:], duration=200, loop=0)
    write_bytes_atomic(path, data.getvalue())


def write_episode(domain, episode: Episode, out: Path, title: str = "", gif: bool = True, figure: bool = True) -> dict:
    """Write ``trajectory.csv``, ``summary.json``, ``trajectory.png`` (unless ``figure=False``) and
    ``trajectory.gif`` (with ``gif``) to ``out``."""
    import json

    out.mkdir(parents=True, exist_ok=True)
    summary = summarize(domain, episode)
    write_text_atomic(out / "trajectory.csv", trajectory_csv(domain, episode))
    write_text_atomic(out / "summary.json", json.dumps(summary, indent=1) + "\n")
    if not figure:
        return summary
    if not matplotlib_available():
        return {**summary, "notes": [NO_MATPLOTLIB]}
    plot_trajectory(domain, episode, out / "trajectory.png", title)
    if gif:
        animate_trajectory(domain, episode, out / "trajectory.gif", title)
    return summary
