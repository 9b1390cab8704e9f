"""The trajectory figure's role timeline (a bar per run of steps in one role, in its colour) and the animation."""

import numpy as np
import pytest

pytest.importorskip("matplotlib")


def test_the_role_timeline_draws_one_bar_per_run_of_one_role():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import to_rgba

    from egtakit_domains.collaborative_transport import CollaborativeTransport
    from egtakit_domains.collaborative_transport.experiment import run_random
    from egtakit_domains.collaborative_transport.report import ROLE_COLOURS, _draw_roles

    domain, episode = run_random(CollaborativeTransport, seed=3, cadence=5)
    fig, ax = plt.subplots()
    _draw_roles(ax, domain, episode)
    bars = {}  # (robot row, colour) -> [(start, width)]
    for collection in ax.collections:
        colour = tuple(np.round(collection.get_facecolor()[0], 6))
        for path in collection.get_paths():
            x, y = path.vertices[:, 0], path.vertices[:, 1]
            bars.setdefault((round(float(y.mean())), colour), []).append((float(x.min()), float(x.max() - x.min())))
    plt.close(fig)
    for i in range(2):
        roles = episode.roles[: episode.steps, i]
        runs = np.split(np.arange(episode.steps), np.flatnonzero(np.diff(roles)) + 1)
        expected = {}
        for run in runs:
            colour = tuple(np.round(to_rgba(ROLE_COLOURS[domain.roles[i][roles[run[0]]]]), 6))
            expected.setdefault(colour, []).append((float(run[0]), float(len(run))))
        got = {c: sorted(v) for (row, c), v in bars.items() if row == i}
        assert got == {c: sorted(v) for c, v in expected.items()}
        assert len(runs) > 2  # the seed switches roles: more than one run per robot


def test_the_animation_has_a_frame_every_four_steps_and_the_last_step_at_five_a_second(tmp_path):
    from PIL import Image, ImageSequence

    from egtakit_domains.collaborative_transport import CollaborativeTransport
    from egtakit_domains.collaborative_transport.experiment import run_static
    from egtakit_domains.collaborative_transport.report import animate_trajectory

    domain, episode = run_static(CollaborativeTransport, (0, 1), horizon=10)
    animate_trajectory(domain, episode, tmp_path / "run.gif", "static L/F")
    with Image.open(tmp_path / "run.gif") as gif:
        frames = [frame.convert("RGB") for frame in ImageSequence.Iterator(gif)]
        assert gif.info["duration"] == 200 and gif.info["loop"] == 0
    assert len(frames) == len([0, 4, 8, 10]) and frames[0].size == (544, 368)  # 6.8 x 4.6 in at 80 dpi
    first, last = (np.asarray(f, dtype=int) for f in (frames[0], frames[-1]))
    assert np.abs(first - last).sum() > 0  # the rod moved between the first frame and the last
