"""The plugin manager: built-ins and entry points of group ``hindsched``, one registry.

Built-in plugins are registered exactly like third-party ones. Loading is
idempotent; :func:`registry` collects what the ``register_*`` hooks register and
refuses a name used twice within a kind.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import pluggy

from hindsched.core import hookspecs
from hindsched.core.errors import PluginError

__all__ = [
    "DEFAULT_PLUGINS",
    "ENTRY_POINT_GROUP",
    "KINDS",
    "PluginInfo",
    "get_plugin",
    "new_plugin_manager",
    "plugin_manager",
    "registry",
]

ENTRY_POINT_GROUP = "hindsched"
KINDS = ("domain", "solver", "search")
_HOOKS = {"domain": "register_domains", "solver": "register_solvers", "search": "register_searches"}
DEFAULT_PLUGINS = (
    "hindsched.plugins.builtin_solvers",
    "hindsched.plugins.builtin_domains",
    "hindsched.plugins.builtin_searches",
)

_pm: pluggy.PluginManager | None = None


def plugin_manager() -> pluggy.PluginManager:
    """The process-wide plugin manager, loaded once."""
    global _pm
    if _pm is None:
        _pm = new_plugin_manager()
    return _pm


def new_plugin_manager() -> pluggy.PluginManager:
    """A fresh manager with the built-ins and every installed entry point loaded."""
    pm = pluggy.PluginManager("hindsched")
    pm.add_hookspecs(hookspecs)
    for name in DEFAULT_PLUGINS:
        pm.register(importlib.import_module(name), name)
    try:
        pm.load_setuptools_entrypoints(ENTRY_POINT_GROUP)
    except Exception as err:  # a broken third-party package must fail loudly, in one line
        raise PluginError(
            f"a plugin of entry-point group '{ENTRY_POINT_GROUP}' failed to load: "
            f"{type(err).__name__}: {err}"
        ) from None
    try:
        pm.check_pending()
    except pluggy.PluginValidationError as err:
        raise PluginError(f"plugin {err.plugin!r} implements an unknown hook: {err}") from None
    return pm


@dataclass(frozen=True)
class PluginInfo:
    """One registered class: its kind, name, the plugin module and where it comes from."""

    kind: str
    name: str
    cls: type[Any]
    plugin: str
    source: str

    def to_json(self) -> dict[str, str]:
        """The ``hindsched plugins --json`` row."""
        doc = (self.cls.__doc__ or "").strip().splitlines()
        return {
            "kind": self.kind,
            "name": self.name,
            "plugin": self.plugin,
            "source": self.source,
            "class": f"{self.cls.__module__}.{self.cls.__qualname__}",
            "summary": doc[0] if doc else "",
        }


def registry(pm: pluggy.PluginManager | None = None) -> dict[str, dict[str, PluginInfo]]:
    """Every registered class by kind and name; a duplicate name is a :class:`PluginError`."""
    pm = pm or plugin_manager()
    sources = _sources(pm)
    found: dict[str, dict[str, PluginInfo]] = {kind: {} for kind in KINDS}
    for kind in KINDS:
        caller = getattr(pm.hook, _HOOKS[kind])
        for impl in caller.get_hookimpls():
            plugin_name = impl.plugin_name
            register = _registrar(kind, plugin_name, sources.get(plugin_name, "?"), found[kind])
            impl.function(**({"register": register} if "register" in impl.argnames else {}))
    return found


def _registrar(
    kind: str, plugin: str, source: str, into: dict[str, PluginInfo]
) -> Callable[[type[Any]], None]:
    def register(cls: type[Any]) -> None:
        name = getattr(cls, "name", "")
        if not isinstance(name, str) or not name:
            raise PluginError(f"plugin {plugin} registers a {kind} class {cls!r} without a name")
        if name in into:
            other = into[name]
            raise PluginError(
                f"{kind} name '{name}' is registered twice: by {other.plugin} ({other.source}) "
                f"and by {plugin} ({source})"
            )
        into[name] = PluginInfo(kind, name, cls, plugin, source)

    return register


def _sources(pm: pluggy.PluginManager) -> dict[str, str]:
    dist_of = {id(plugin): dist for plugin, dist in pm.list_plugin_distinfo()}
    sources = {}
    for name, plugin in pm.list_name_plugin():
        if plugin is None:
            continue
        dist = dist_of.get(id(plugin))
        if dist is not None:
            sources[name] = f"{dist.project_name} {dist.version} (entry point)"
        elif name in DEFAULT_PLUGINS:
            sources[name] = "built-in"
        else:
            sources[name] = "registered at run time"
    return sources


def get_plugin(kind: str, name: str) -> type[Any]:
    """The class registered under ``name``; an unknown name lists the names that exist."""
    known = registry()[kind]
    if name not in known:
        names = ", ".join(sorted(known)) or "(none)"
        raise PluginError(f"unknown {kind} '{name}'; known {kind}s: {names}")
    return known[name].cls
