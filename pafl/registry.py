"""One small registry class, one instance per kind of swappable component.

Components are chosen by name from YAML (``dynamics: analytic``); their parameters sit beside the
name and are checked against the signature of the registered callable before anything runs, so a
typo fails at construction time with a message that names the key and the allowed ones.

A module's entries register when it is imported; this module imports none of them (it is the ground floor every
component stands on). Whoever builds from a registry loads what it builds first: a module that builds a kind of
component imports the modules that register its built-ins (``pafl.experiment`` imports the worlds, dynamics,
curricula... it builds), :mod:`pafl.components` imports every built-in (``pafl-list``, ``pafl-bench``, the tests),
and :func:`load_plugins` imports the plugins: external packages that declare the entry-point group
``pafl.plugins``, whose import runs their ``register`` decorators (see ``docs/plugins.md``). The experiment
builder and every ``pafl-*`` command call it before they build.
"""

from __future__ import annotations

import copy
import dataclasses
import inspect
from collections.abc import Callable, Iterable, Iterator, Mapping
from importlib.metadata import entry_points
from typing import Any

PLUGIN_GROUP = "pafl.plugins"  # entry points whose import registers components
CONFIG_GROUP = "pafl.configs"  # entry points naming a package of config group folders (pafl.plugin_configs)


class RegistryError(KeyError):
    """An unknown name or a parameter that does not fit the registered callable."""

    def __str__(self) -> str:  # KeyError quotes its message; keep it readable.
        return str(self.args[0])


class Registry:
    """A name -> callable map for one kind of component.

    Args:
        kind: What the entries are, used in error messages (``"dynamics"``, ``"reward"``...).
    """

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self._entries: dict[str, Callable[..., Any]] = {}

    def register(self, name: str) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
        """Decorator that registers a class or function under ``name``."""

        def deco(obj: Callable[..., Any]) -> Callable[..., Any]:
            if name in self._entries and self._entries[name] is not obj:
                raise RegistryError(f"{self.kind} '{name}' is registered twice")
            self._entries[name] = obj
            return obj

        return deco

    def get(self, name: str) -> Callable[..., Any]:
        """The callable registered under ``name``; the error lists the registered names."""
        if name not in self._entries:
            raise RegistryError(
                f"unknown {self.kind} '{name}'; registered: {', '.join(sorted(self._entries)) or '(none)'}"
            )
        return self._entries[name]

    def check_params(self, name: str, params: Mapping[str, Any], provided: tuple[str, ...] = ()) -> None:
        """Fail unless ``params`` (plus the ``provided`` names the caller passes) fit ``name``'s signature."""
        sig = inspect.signature(self.get(name))
        accepted = [
            p for p in sig.parameters.values()
            if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY) and p.name != "self"
        ]
        names = {p.name for p in accepted}
        unknown = sorted((set(params) - names) | (set(params) & set(provided)))
        if unknown:
            raise RegistryError(
                f"{self.kind} '{name}' has no parameter(s) {unknown}; it takes: {sorted(names - set(provided))}"
            )
        missing = sorted(
            p.name for p in accepted
            if p.default is p.empty and p.name not in params and p.name not in provided
        )
        if missing:
            raise RegistryError(f"{self.kind} '{name}' is missing parameter(s) {missing}")

    def build(self, name: str, /, **params: Any) -> Any:
        """Check ``params`` against the signature, then call the entry with them."""
        self.check_params(name, params)
        return self.get(name)(**params)

    def check_section(self, section: Mapping[str, Any] | None, where: str, provided: Iterable[str] = (),
                      key: str = "name") -> tuple[str, dict[str, Any]]:
        """Check a config section ``{key: name, **params}`` (None: the entry ``none``) against the entry's signature
        less the ``provided`` names pafl passes; returns ``(name, params)``, deep copies of the section's values."""
        name, params = split_section(section, where, key)
        self.check_params(name, params, provided=tuple(provided))
        return name, params

    def build_section(self, section: Mapping[str, Any] | None, where: str, key: str = "name", **provided: Any) -> Any:
        """Build the entry a config section names: :meth:`check_section`, then call it with ``provided`` and the
        section's parameters. The one way pafl turns a config section into a component."""
        name, params = self.check_section(section, where, provided, key)
        return self.get(name)(**provided, **params)

    def parameters(self, name: str) -> dict[str, Any]:
        """Parameter name -> default (``inspect.Parameter.empty`` when required)."""
        sig = inspect.signature(self.get(name))
        return {k: p.default for k, p in sig.parameters.items() if k != "self"}

    def names(self) -> list[str]:
        return sorted(self._entries)

    def __contains__(self, name: str) -> bool:
        return name in self._entries

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())


def split_section(section: Mapping[str, Any] | None, where: str, key: str = "name") -> tuple[str, dict[str, Any]]:
    """``{key: n, **params}`` -> ``(n, params)`` without touching the caller's mapping; None -> ``("none", {})``."""
    if section is None:
        return "none", {}
    if not isinstance(section, Mapping) or key not in section:
        raise RegistryError(f"config '{where}' needs a '{key}' key (a registered {where})")
    params = {k: copy.deepcopy(v) for k, v in section.items() if k != key}
    return str(section[key]), params


def check_keys(section: Mapping[str, Any] | None, allowed: Iterable[str], where: str,
               error: type[Exception] = RegistryError) -> None:
    """The one unknown-key check: fail with ``error`` naming the keys of ``section`` outside ``allowed``."""
    allowed = set(allowed)
    unknown = set(section or {}) - allowed
    if unknown:
        raise error(f"{where}: unknown key(s) {sorted(unknown)}; allowed: {sorted(allowed)}")


def field_names(cls: type) -> set[str]:
    """The keys a dataclass-backed section takes."""
    return {f.name for f in dataclasses.fields(cls)}


def from_section(cls: type, section: Mapping[str, Any] | None, where: str, error: type[Exception] = RegistryError,
                 **provided: Any) -> Any:
    """A dataclass-backed section, strictly: its keys must be fields of ``cls`` (less the ``provided`` ones pafl
    sets); absent keys take the dataclass's defaults. The caller's mapping is not touched."""
    check_keys(section, field_names(cls) - set(provided), where, error)
    return cls(**copy.deepcopy(dict(section or {})), **provided)


_plugins_loaded = False


def load_plugins() -> None:
    """Import every entry point of the group ``pafl.plugins`` once (runs their decorators). A plugin imports the
    pafl modules it extends itself, so the built-ins it stands on register before its own entries."""
    global _plugins_loaded
    if _plugins_loaded:
        return
    _plugins_loaded = True
    for ep in entry_points(group=PLUGIN_GROUP):
        try:
            ep.load()
        except Exception as e:  # a broken plugin must not vanish silently
            _plugins_loaded = False
            raise RegistryError(f"plugin '{ep.name}' ({ep.value}) of group {PLUGIN_GROUP} failed to import: {e}") from e


DYNAMICS = Registry("dynamics")
REWARDS = Registry("reward term")
CURRICULA = Registry("curriculum")
ENCODERS = Registry("encoder")
DISTILLERS = Registry("distiller")
WORLDS = Registry("world")
GUARDS = Registry("guard")
SENSORS = Registry("sensor")
BENCHMARKS = Registry("benchmark")
CASE_SAMPLERS = Registry("case sampler")
STUDENTS = Registry("student")
LOGGERS = Registry("logger")  # rsl-rl log writers (logger.type; pafl.logging)
POLICIES = Registry("policy")  # non-learned policies flown like a checkpoint (policy=classical)
CONTROLLERS = Registry("controller")  # tracking controllers of those policies
GENERATORS = Registry("world generator")  # procedural layout families of drawn worlds (pafl.worlds.families)
OBSERVATIONS = Registry("observation")  # the teacher's observation sets (env.observation; pafl.env.observations)
ACTIONS = Registry("action")  # how the policy's commands reach the vehicle (env.action; pafl.env.actions)

ALL: dict[str, Registry] = {
    r.kind: r for r in (DYNAMICS, REWARDS, CURRICULA, ENCODERS, DISTILLERS, WORLDS, GUARDS, SENSORS, BENCHMARKS,
                        CASE_SAMPLERS, STUDENTS, LOGGERS, POLICIES, CONTROLLERS, GENERATORS, OBSERVATIONS, ACTIONS)
}
