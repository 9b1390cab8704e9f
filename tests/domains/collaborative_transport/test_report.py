"""The trajectory figure's role timeline: one bar per run of steps in one role, in that role's colour."""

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
