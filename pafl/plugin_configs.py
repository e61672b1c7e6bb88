"""Config groups shipped by plugin packages, on Hydra's search path.

A plugin declares the entry-point group ``pafl.configs`` (:data:`pafl.registry.CONFIG_GROUP`) whose value is
an importable package holding config group folders (``reward/<option>.yaml``, ``experiment/<name>.yaml``...).
:class:`PluginConfigs` appends ``pkg://<that package>`` to Hydra's search path for every such entry point, after
pafl's own ``configs/`` (pafl's files win a name clash), so ``reward=<plugin option>`` and
``experiment=<plugin experiment>`` work after ``pip install``. :func:`register` hands the class to Hydra; both
ways pafl composes (``hydra.main`` behind every ``pafl-*`` command, and :func:`pafl.compose.compose`) call it
first.
"""

from __future__ import annotations

import importlib
from importlib.metadata import entry_points

from hydra.core.config_search_path import ConfigSearchPath
from hydra.core.plugins import Plugins
from hydra.plugins.search_path_plugin import SearchPathPlugin

from pafl.registry import CONFIG_GROUP, RegistryError


def plugin_config_packages() -> dict[str, str]:
    """Entry-point name -> config package of every installed ``pafl.configs`` entry point; a package that does
    not import fails here with a message that names it (Hydra would skip it with a warning)."""
    out = {}
    for ep in sorted(entry_points(group=CONFIG_GROUP), key=lambda e: e.name):
        try:
            importlib.import_module(ep.value)
        except Exception as e:
            raise RegistryError(f"plugin configs '{ep.name}' ({ep.value}) of group {CONFIG_GROUP} failed to "
                                f"import: {e}") from e
        out[ep.name] = ep.value
    return out


class PluginConfigs(SearchPathPlugin):
    """Adds every plugin's config package to the search path (after pafl's own ``configs/``)."""

    def manipulate_search_path(self, search_path: ConfigSearchPath) -> None:
        for name, package in plugin_config_packages().items():
            search_path.append(provider=f"pafl-plugin-{name}", path=f"pkg://{package}")


def register() -> None:
    """Make Hydra use :class:`PluginConfigs` in this process (idempotent); fails now, naming it, on a plugin
    config package that does not import."""
    plugin_config_packages()
    Plugins.instance().register(PluginConfigs)
