"""Lazy re-exports for package namespaces (PEP 562).

A package's ``__init__`` re-exports what users call, but importing every
module of ``feederplan.readwrite`` (or ``feederplan.studies``) to read one
part file would slow every command's start-up. :func:`lazy_exports` gives the
package a module ``__getattr__`` that imports a name's module on first use.

Examples
--------
>>> import feederplan.readwrite as rw
>>> rw.sweep_table.__module__
'feederplan.readwrite.sweep_report'
"""

from __future__ import annotations

import importlib
import sys

__all__ = ["lazy_exports"]


def lazy_exports(package: str, exports: dict):
    """``(__getattr__, __dir__, __all__)`` of a package whose names load on first use.

    Parameters
    ----------
    package : str
        The package's dotted name (its ``__name__``).
    exports : dict
        Public name -> the module of ``package`` that defines it.
    """
    def __getattr__(name: str):
        module = exports.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f"{package}.{module}"), name)
        setattr(sys.modules[package], name, value)   # later look-ups skip this function
        return value

    def __dir__():
        return sorted(set(vars(sys.modules[package])) | set(exports))

    return __getattr__, __dir__, sorted(exports)
