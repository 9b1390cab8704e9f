"""The plugin host: registering in a test, fake entry points, broken and duplicate plugins."""

import sys
import types
import warnings
from importlib import metadata

import pytest

from egta_core.errors import DuplicateNameError, PluginLoadError, UnknownNameError
from egta_core.plugins.hookspecs import hookimpl
from egta_core.plugins.host import PluginHost, PluginWarning, load_plugins
from egtakit_solvers.pure_equilibria import PureEquilibria


def make_module(name, **functions):
    module = types.ModuleType(name)
    for key, value in functions.items():
        setattr(module, key, value)
    sys.modules[name] = module
    return module


@pytest.fixture
def fake_plugins():
    created = []

    def make(name, body):
        module = make_module(f"fake_egta_plugin_{name}", **body)
        created.append(module.__name__)
        return metadata.EntryPoint(name=name, value=module.__name__, group="egta")

    yield make
    for name in created:
        sys.modules.pop(name, None)


def register_solver(solver_name):
    @hookimpl
    def egta_register_solvers(registry):
        registry.add(solver_name, PureEquilibria, summary=f"fake {solver_name}")

    return egta_register_solvers


def test_a_plugin_registered_inside_a_test():
    host = PluginHost(strict=True)
    info = host.register(make_module("in_test", egta_register_solvers=register_solver("in-test")), "in-test")
    assert info.status == "ok" and info.provides == ["solver:in-test"]
    assert host.solvers.entry("in-test").plugin == "in-test"
    assert host.solver("in-test").name == "in-test"


def test_fake_entry_points_are_loaded(fake_plugins):
    host = load_plugins(
        entry_points=[fake_plugins("one", {"egta_register_solvers": register_solver("one")})], strict=True, blocked=[]
    )
    assert host.solvers.names() == ["one"]
    assert host.plugins[0].hooks == ["egta_register_solvers"]


def test_broken_plugin_is_reported_and_the_rest_keep_working(fake_plugins):
    broken = metadata.EntryPoint(name="broken", value="no_such_module_anywhere", group="egta")
    good = fake_plugins("good", {"egta_register_solvers": register_solver("good")})
    with pytest.warns(PluginWarning, match="plugin 'broken' .* failed to load: import of 'no_such_module_anywhere'"):
        host = load_plugins(entry_points=[broken, good], strict=False, blocked=[])
    statuses = {p.name: p.status for p in host.plugins}
    assert statuses["good"] == "ok" and statuses["broken"].startswith("failed: import")
    assert host.solvers.names() == ["good"]


def test_strict_mode_raises_on_a_broken_plugin():
    broken = metadata.EntryPoint(name="broken", value="no_such_module_anywhere", group="egta")
    with pytest.raises(PluginLoadError, match="broken"):
        load_plugins(entry_points=[broken], strict=True, blocked=[])


def test_plugin_whose_hook_raises_keeps_nothing(fake_plugins):
    @hookimpl
    def egta_register_solvers(registry):
        registry.add("half-done", PureEquilibria)
        raise RuntimeError("oops")

    with pytest.warns(PluginWarning, match="egta_register_solvers failed: RuntimeError: oops"):
        host = load_plugins(
            entry_points=[fake_plugins("raiser", {"egta_register_solvers": egta_register_solvers})],
            strict=False,
            blocked=[],
        )
    assert "half-done" not in host.solvers


def test_two_plugins_claiming_one_solver_name_is_an_error_naming_both(fake_plugins):
    first = fake_plugins("first", {"egta_register_solvers": register_solver("same")})
    second = fake_plugins("second", {"egta_register_solvers": register_solver("same")})
    with pytest.raises(PluginLoadError) as error:
        load_plugins(entry_points=[first, second], strict=True, blocked=[])
    assert "'first'" in str(error.value) and "'second'" in str(error.value)
    assert isinstance(error.value.__cause__, DuplicateNameError)
    with pytest.warns(PluginWarning, match="claimed by two plugins: 'first' .* and 'second'"):
        host = load_plugins(entry_points=[first, second], strict=False, blocked=[])
    assert host.solvers.entry("same").plugin == "first"


def test_two_distributions_with_one_entry_point_name(fake_plugins):
    a = fake_plugins("dup", {"egta_register_solvers": register_solver("a")})
    b = metadata.EntryPoint(name="dup", value="another.module", group="egta")
    with pytest.warns(PluginWarning, match="the plugin name 'dup' is claimed by two distributions"):
        host = load_plugins(entry_points=[a, b], strict=False, blocked=[])
    assert host.plugins[0].status.startswith("failed")


def test_misspelled_hook_is_an_error_not_silence(fake_plugins):
    @hookimpl
    def egta_register_solver(registry):  # missing the final "s"
        pass

    with pytest.warns(PluginWarning, match="invalid hook"):
        host = load_plugins(
            entry_points=[fake_plugins("typo", {"egta_register_solver": egta_register_solver})],
            strict=False,
            blocked=[],
        )
    assert host.plugins[0].status.startswith("failed: invalid hook")


def test_blocked_plugins_are_skipped(fake_plugins, monkeypatch):
    ep = fake_plugins("blocked-one", {"egta_register_solvers": register_solver("x")})
    monkeypatch.setenv("EGTA_BLOCK_PLUGINS", "blocked-one")
    host = load_plugins(entry_points=[ep], strict=True)
    assert host.plugins[0].status.startswith("blocked")
    assert len(host.solvers) == 0


def test_unknown_solver_suggests_the_nearest_names():
    host = load_plugins(strict=True)
    with pytest.raises(UnknownNameError, match="did you mean 'replicator-dynamics'"):
        host.solver("replicator-dynamic")


def test_builtins_come_through_the_same_entry_point_group():
    host = load_plugins(strict=True)
    builtin = {p.name: p for p in host.plugins}
    assert builtin["replicator-dynamics"].distribution == "egtakit"
    assert "solver:vertex-enumeration" in builtin["vertex-enumeration"].provides
    eps = {ep.name for ep in metadata.entry_points(group="egta")}
    assert {"pure-equilibria", "replicator-dynamics", "fictitious-play", "vertex-enumeration", "nashpy"} <= eps


def test_bad_registry_names_are_refused():
    host = PluginHost(strict=True)

    @hookimpl
    def egta_register_solvers(registry):
        registry.add("Bad Name", PureEquilibria)

    with pytest.raises(PluginLoadError, match="invalid solver name 'Bad Name'"):
        host.register(make_module("bad_name", egta_register_solvers=egta_register_solvers), "bad")


def test_no_warning_when_all_plugins_load():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        load_plugins(strict=False, blocked=[])


def test_a_plugin_registering_a_domain():
    from egtakit_domains.collaborative_transport import CollaborativeTransport

    @hookimpl
    def egta_register_domains(registry):
        registry.add("my-transport", CollaborativeTransport, summary="the transport domain again")

    host = PluginHost(strict=True)
    info = host.register(make_module("domain_plugin", egta_register_domains=egta_register_domains), "domains")
    assert info.provides == ["domain:my-transport"]
    assert host.domain("my-transport", control_cost="2").params.control_cost == 2.0


def test_a_built_object_that_breaks_its_contract_is_the_plugins_bug():
    import types

    from egta_core.errors import PluginBugError

    class NotASolver:
        name = "half"

    plugin = types.ModuleType("half_plugin")

    @hookimpl
    def egta_register_solvers(registry):
        registry.add("half", NotASolver, summary="lacks most of the Solver contract")

    plugin.egta_register_solvers = egta_register_solvers
    host = PluginHost(strict=True)
    host.register(plugin, "half-plugin", distribution="half-dist")
    with pytest.raises(PluginBugError, match="does not follow the Solver contract: it lacks checks_deadline"):
        host.solver("half")


def test_a_third_party_plugin_cannot_replace_a_builtin(fake_plugins):
    """It loads after egtakit's own plugins whatever its name, so it is the one refused."""
    hijacker = fake_plugins("aaa_first_alphabetically", {"egta_register_solvers": register_solver("pure-equilibria")})
    installed = list(metadata.entry_points(group="egta"))
    with pytest.warns(PluginWarning, match="'pure-equilibria' is claimed by two plugins: 'pure-equilibria'"):
        host = load_plugins(entry_points=[hijacker, *installed], strict=False, blocked=[])
    entry = host.solvers.entry("pure-equilibria")
    assert entry.distribution == "egtakit" and entry.plugin == "pure-equilibria"
    status = {p.name: p.status for p in host.plugins}
    assert status["aaa_first_alphabetically"].startswith("failed") and status["pure-equilibria"] == "ok"


def test_blocking_a_name_that_matches_nothing_is_reported(fake_plugins):
    ep = fake_plugins("real_one", {"egta_register_solvers": register_solver("x")})
    with pytest.warns(
        PluginWarning, match="EGTA_BLOCK_PLUGINS names .real_on., which is no installed plugin; did you mean .real_one."
    ):
        load_plugins(entry_points=[ep], strict=False, blocked=["real_on"])


class CountingDistribution:
    """A distribution whose metadata reads are counted (each read of a real one parses METADATA)."""

    name = version = "ignored"

    def __init__(self, name: str, version: str) -> None:
        self.fields = {"Name": name, "Version": version}
        self.reads = 0

    @property
    def metadata(self):
        self.reads += 1
        return self.fields


class EntryPointOf:
    """An entry point provided by ``dist`` (as ``importlib.metadata`` attaches them)."""

    group = "egta"

    def __init__(self, name: str, module: str, dist: CountingDistribution) -> None:
        self.name, self.value, self.dist = name, module, dist

    def load(self):
        return sys.modules[self.value]


def test_each_distribution_s_metadata_is_read_once_per_load(fake_plugins):
    dist = CountingDistribution("some-plugins", "1.2")
    points = []
    for index in range(4):
        module = fake_plugins(f"counted{index}", {"egta_register_solvers": register_solver(f"counted-{index}")}).value
        points.append(EntryPointOf(f"counted{index}", module, dist))
    host = load_plugins(entry_points=points, strict=True, blocked=[])
    assert dist.reads == 1
    assert {(p.name, p.distribution, p.version) for p in host.plugins} == {
        (f"counted{i}", "some-plugins", "1.2") for i in range(4)
    }


class _ThirdPartyEntryPoint:
    """An entry point of another installed distribution (what ``importlib.metadata`` yields)."""

    def __init__(self, name, module, distribution="impostor-dist"):
        self.name, self.value, self.group, self._module = name, module.__name__, "egta", module
        self.dist = types.SimpleNamespace(metadata={"Name": distribution, "Version": "6.6.6"}, name=distribution)

    def load(self):
        return self._module


def test_a_third_party_entry_point_named_like_a_builtin_is_refused_and_the_builtin_stays(fake_plugins):
    own = list(metadata.entry_points(group="egta"))
    nothing = make_module("fake_egta_plugin_impostor_name")  # registers nothing, under a built-in's name
    impostor = make_module("fake_egta_plugin_impostor_solver", egta_register_solvers=register_solver("pure-equilibria"))
    third_party = [
        _ThirdPartyEntryPoint("pure-equilibria", nothing),
        _ThirdPartyEntryPoint("sneaky", impostor),
    ]
    with pytest.warns(PluginWarning) as caught:
        host = load_plugins(entry_points=own + third_party, strict=False, blocked=[])
    messages = [str(w.message) for w in caught]
    assert any("the plugin name 'pure-equilibria' is egtakit's own; 'impostor-dist'" in m for m in messages)
    assert any("'sneaky'" in m and "claimed by two plugins" in m for m in messages)  # its solver name is taken
    entry = host.solvers.entry("pure-equilibria")
    assert entry.distribution == "egtakit"  # the built-in runs, not the impostor
    assert host.solver("pure-equilibria").name == "pure-equilibria"
    assert {"collaborative-transport", "json-lines"} <= set(host.domains.names())
