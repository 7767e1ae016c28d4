from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import pytest

from hindsched.core.errors import PluginError
from hindsched.core.hookspecs import hookimpl
from hindsched.core.plugins import get_plugin, new_plugin_manager, plugin_manager, registry
from hindsched.core.solver import Solver
from hindsched.solvers.dispatch import dispatch_schedule


class EchoSolver(Solver):
    """A test solver: the dispatching rule under another name."""

    name = "echo"

    def _solve(self, problem, warm_start, time_limit_s):
        return dispatch_schedule(problem, "eft")


class EchoPlugin:
    @hookimpl
    def register_solvers(self, register):
        register(EchoSolver)


def test_builtins_are_registered_through_the_hooks():
    reg = registry()
    assert {"cpsat", "dispatch"} <= set(reg["solver"])
    assert reg["solver"]["cpsat"].source == "built-in"
    assert reg["solver"]["cpsat"].plugin == "hindsched.plugins.builtin_solvers"
    for name in ("expectation", "consensus", "regret", "prevent-all", "static-hedge"):
        assert reg["search"][name].plugin == "hindsched.plugins.builtin_searches"


def test_a_plugin_registered_at_run_time_is_found_and_removed():
    pm = plugin_manager()
    pm.register(EchoPlugin(), "echo-plugin")
    try:
        assert get_plugin("solver", "echo") is EchoSolver
        assert registry()["solver"]["echo"].source == "registered at run time"
    finally:
        pm.unregister(name="echo-plugin")
    assert "echo" not in registry()["solver"]


def test_unknown_name_lists_the_known_ones():
    with pytest.raises(PluginError, match=r"unknown solver 'nope'; known solvers: .*cpsat"):
        get_plugin("solver", "nope")


def test_a_duplicate_name_is_an_error_naming_both_plugins():
    class Clash:
        @hookimpl
        def register_solvers(self, register):
            register(type("Dup", (EchoSolver,), {"name": "cpsat"}))

    pm = plugin_manager()
    pm.register(Clash(), "clash-plugin")
    try:
        with pytest.raises(PluginError, match=r"registered twice.*builtin_solvers.*clash-plugin"):
            registry()
    finally:
        pm.unregister(name="clash-plugin")


def write_distribution(root, module_source, name="fakeplug"):
    (root / f"{name}.py").write_text(textwrap.dedent(module_source))
    info = root / f"{name}-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(f"[hindsched]\n{name} = {name}\n")


PLUGIN_SOURCE = """
    from hindsched import Solver, hookimpl
    from hindsched.solvers.dispatch import dispatch_schedule

    class SptSolver(Solver):
        '''Shortest processing time, from a third-party package.'''
        name = "third-party-spt"

        def _solve(self, problem, warm_start, time_limit_s):
            return dispatch_schedule(problem, "spt")

    @hookimpl
    def register_solvers(register):
        register(SptSolver)
"""


def test_an_entry_point_plugin_is_loaded_with_its_distribution(tmp_path, monkeypatch):
    write_distribution(tmp_path, PLUGIN_SOURCE)
    monkeypatch.syspath_prepend(str(tmp_path))
    info = registry(new_plugin_manager())["solver"]["third-party-spt"]
    assert info.source == "fakeplug 1.0 (entry point)"
    assert info.plugin == "fakeplug"


def test_cli_lists_an_installed_entry_point_plugin(tmp_path):
    write_distribution(tmp_path, PLUGIN_SOURCE)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(tmp_path), *sys.path])}
    out = subprocess.run(
        [sys.executable, "-m", "hindsched", "plugins", "--json"],
        capture_output=True,
        text=True,
        env=env,
        check=True,
    )
    rows = {r["name"]: r for r in json.loads(out.stdout)}
    assert rows["third-party-spt"]["source"] == "fakeplug 1.0 (entry point)"
    assert rows["cpsat"]["kind"] == "solver"


def test_a_misspelled_hook_fails_loudly(tmp_path, monkeypatch):
    write_distribution(
        tmp_path,
        """
        from hindsched import hookimpl

        @hookimpl
        def register_solver(register):
            pass
    """,
        name="typoplug",
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(PluginError, match="unknown hook"):
        new_plugin_manager()


def test_a_broken_entry_point_fails_loudly(tmp_path, monkeypatch):
    write_distribution(tmp_path, "raise ImportError('missing backend')\n", name="brokenplug")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(PluginError, match="failed to load: ImportError: missing backend"):
        new_plugin_manager()
