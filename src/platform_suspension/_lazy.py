"""A package's names that load their module on first use (a module ``__getattr__``, PEP 562).

A package whose modules import the compiled models (seconds) exports their names this way, so
that importing one light module of it (reading a file, checking a path) loads nothing else.
"""

from __future__ import annotations

import importlib
from typing import Mapping


def lazy_names(package: str, namespace: dict, modules: Mapping[str, tuple[str, ...]],
               aliases: Mapping[str, tuple[str, str]] | None = None):
    """The ``__getattr__`` of `package`: each name of ``modules[module]`` (and each alias, ``name ->
    (module, attribute)``) is taken from that submodule on first use and kept in `namespace` (the
    package's ``globals()``), where later uses find it."""
    where = {name: (module, name) for module, names in modules.items() for name in names}
    where.update(aliases or {})

    def __getattr__(name: str):
        if name not in where:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        module, attribute = where[name]
        value = getattr(importlib.import_module(f".{module}", package), attribute)
        namespace[name] = value
        return value

    return __getattr__
