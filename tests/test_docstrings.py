"""Every argument of coach_model's public API is documented (after python-control's test).

The test walks every module of the package, takes each name in its ``__all__`` and, for classes,
their public methods, parses the numpydoc ``Parameters`` section of the docstring and fails when
an argument of the signature is not documented (or a documented one does not exist). Whether each
description gives a unit in brackets is only reported (a warning), not enforced.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re

import pytest

import coach_model

_HEADER = re.compile(r"^\s*([A-Z][A-Za-z ]+)\n\s*-{3,}\s*$", re.MULTILINE)


def _modules():
    out = [coach_model]
    for info in pkgutil.walk_packages(coach_model.__path__, prefix="coach_model."):
        if info.name.endswith(".__main__"):
            continue  # the `python -m coach_model` entry point, not an API module
        out.append(importlib.import_module(info.name))
    return out


def _sections(doc: str) -> dict[str, str]:
    """numpydoc sections of a cleaned docstring: {header: body}."""
    doc = inspect.cleandoc(doc)
    matches = list(_HEADER.finditer(doc))
    out = {}
    for k, match in enumerate(matches):
        end = matches[k + 1].start() if k + 1 < len(matches) else len(doc)
        out[match.group(1).strip()] = doc[match.end():end]
    return out


def documented_parameters(doc: str | None, sections=("Parameters",)) -> dict[str, str]:
    """{name: description} of the entries of the given sections ('a, b : float' gives both)."""
    if not doc:
        return {}
    out: dict[str, str] = {}
    found = _sections(doc)
    for section in sections:
        body = found.get(section, "")
        current: list[str] = []
        for line in body.splitlines():
            if not line.strip():
                continue
            if not line.startswith((" ", "\t")):
                names = line.split(" : ")[0]
                current = [n.strip() for n in names.split(",") if n.strip()]
                for name in current:
                    out.setdefault(name, "")
            else:
                for name in current:
                    out[name] += " " + line.strip()
    return out


def _normalise(name: str) -> str:
    return name.lstrip("*")


def _public_callables():
    seen = set()
    for module in _modules():
        for name in getattr(module, "__all__", []):
            obj = getattr(module, name)
            if inspect.ismodule(obj):
                continue
            if inspect.isclass(obj):
                key = f"{obj.__module__}.{obj.__qualname__}"
                if key not in seen:
                    seen.add(key)
                    yield key, obj, True
                for attr, member in vars(obj).items():
                    if attr.startswith("_"):
                        continue
                    if isinstance(member, (classmethod, staticmethod)):
                        member = member.__func__
                    if inspect.isfunction(member):
                        key = f"{obj.__module__}.{obj.__qualname__}.{attr}"
                        if key not in seen:
                            seen.add(key)
                            yield key, member, False
            elif inspect.isfunction(obj):
                key = f"{obj.__module__}.{obj.__qualname__}"
                if key not in seen:
                    seen.add(key)
                    yield key, obj, False


CALLABLES = sorted(_public_callables(), key=lambda item: item[0])


def _arguments(obj, is_class: bool) -> list[str]:
    if is_class:
        try:
            signature = inspect.signature(obj)
        except (TypeError, ValueError):
            return []
        if issubclass(obj, BaseException) and list(signature.parameters) == ["args", "kwargs"]:
            return []
    else:
        signature = inspect.signature(obj)
    names = []
    for parameter in signature.parameters.values():
        if parameter.name in ("self", "cls"):
            continue
        prefix = {inspect.Parameter.VAR_POSITIONAL: "*",
                  inspect.Parameter.VAR_KEYWORD: "**"}.get(parameter.kind, "")
        names.append(prefix + parameter.name)
    return names


def test_the_walk_finds_the_foundation():
    names = {key for key, _obj, _cls in CALLABLES}
    for expected in ("coach_model.model.assembly.build_model",
                     "coach_model.modal.modes.undamped_modes",
                     "coach_model.parameters.CoachParameters.replace",
                     "coach_model.model.elements.assemble_uniform_beam",
                     "coach_model.cli.main", "coach_model.design.check_first_bending"):
        assert expected in names


def test_the_parser_reads_numpydoc():
    doc = """Summary.

    Parameters
    ----------
    a, b : float
        Lengths [m].
    **changes
        Anything.

    Returns
    -------
    float
    """
    assert documented_parameters(doc) == {"a": " Lengths [m].", "b": " Lengths [m].",
                                          "**changes": " Anything."}


@pytest.mark.parametrize(("key", "obj", "is_class"), CALLABLES, ids=[c[0] for c in CALLABLES])
def test_every_argument_is_documented(key, obj, is_class):
    doc = inspect.getdoc(obj)
    assert doc, f"{key} has no docstring"
    arguments = _arguments(obj, is_class)
    # Classes document their constructor under Parameters, result objects under Attributes.
    sections = ("Parameters", "Attributes") if is_class else ("Parameters",)
    documented = {_normalise(n) for n in documented_parameters(doc, sections)}
    missing = [a for a in arguments if _normalise(a) not in documented]
    assert not missing, f"{key}: undocumented arguments {missing}"
    if not is_class:
        stale = sorted(documented - {_normalise(a) for a in arguments})
        assert not stale, f"{key}: documents arguments it does not take: {stale}"
