import numpy as np
import pytest

from domains.collaborative_transport import CollaborativeTransport
from egta_core.testing import SimulatorCheckError, check_simulator
from tests.egta_core.test_builder import Counter


def test_builtin_simulators_pass_the_conformance_check():
    domain = CollaborativeTransport()
    check_simulator(domain.simulator, domain.initial_state())
    check_simulator(Counter(), np.zeros(3), [2, 3])


def test_a_simulator_whose_batch_differs_from_singles_fails():
    class Leaky(Counter):
        def advance(self, states, roles, steps):
            new, costs = super().advance(states, roles, steps)
            return new, costs + len(states)  # depends on the batch size

    with pytest.raises(SimulatorCheckError, match="batch = loop of singles"):
        check_simulator(Leaky(), np.zeros(3), [2, 3])


def test_a_nondeterministic_simulator_fails():
    class Noisy(Counter):
        rng = np.random.default_rng(0)

        def advance(self, states, roles, steps):
            new, costs = super().advance(states, roles, steps)
            return new, costs + self.rng.random(costs.shape)

    with pytest.raises(SimulatorCheckError, match="determinism"):
        check_simulator(Noisy(), np.zeros(3), [2, 3])


def test_wrong_cost_shape_fails():
    class Flat(Counter):
        def advance(self, states, roles, steps):
            new, costs = super().advance(states, roles, steps)
            return new, costs.sum(axis=1)

    with pytest.raises(SimulatorCheckError, match="shapes"):
        check_simulator(Flat(), np.zeros(3), [2, 3])
