"""errors.py holds (or re-exports) every error class of the package (the docstring examples run in
tests/interfaces/test_doctests.py)."""

import importlib
import inspect
import pkgutil

import pytest

import trackstab_exact
import trackstab_exact as ts
from trackstab_exact import errors


def _package_modules():
    for info in pkgutil.walk_packages(trackstab_exact.__path__, "trackstab_exact."):
        if "_generated" in info.name or info.name.endswith("__main__"):
            continue
        yield importlib.import_module(info.name)


def test_every_error_class_is_in_errors():
    defined = set()
    for mod in _package_modules():
        for name, obj in vars(mod).items():
            if inspect.isclass(obj) and issubclass(obj, BaseException) and obj.__module__ == mod.__name__:
                defined.add((name, obj))
    public = {(n, o) for n, o in defined if not n.startswith("_")}
    assert {n for n, _ in public} == set(errors.__all__)
    for name, obj in public:
        assert getattr(errors, name) is obj                  # one class, wherever it is defined


def test_top_level_names_are_the_same_classes():
    for name in ("BucklingError", "AccuracyWarning", "ResonanceCountError", "DegenerateResonanceError",
                 "PoleOnRealAxisError", "IncompleteResultError", "OnStabilityBoundary", "CrossingNotCertified"):
        assert getattr(ts, name) is getattr(errors, name)
    with pytest.raises(AttributeError):
        errors.NoSuchError  # noqa: B018
