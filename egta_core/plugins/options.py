"""Keyword options for plugin factories: what a factory accepts, and text values converted for it.

``egta solve --solver replicator-dynamics:max_iterations=5000,tolerance=1e-9`` gives the
factory ``max_iterations=5000`` (an int, like its default) and ``tolerance=1e-9``. Names
are checked against the factory's signature — following ``**kwargs`` into base classes'
``__init__`` — before the factory is called, so a misspelt option is the user's error
(with a suggestion), while a ``TypeError`` raised *inside* a factory that accepted its
options is the plugin's bug.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable, Mapping
from typing import Any

from egta_core.errors import EgtaError, UnknownNameError

_TRUE = ("1", "true", "yes", "on")
_FALSE = ("0", "false", "no", "off")


def accepted_options(factory: Callable[..., Any]) -> dict[str, inspect.Parameter] | None:
    """The keyword options ``factory`` accepts, by name; ``None`` if it takes any (``**kwargs`` to the end)."""
    targets: list[Callable[..., Any]]
    if inspect.isclass(factory):
        targets = [c.__init__ for c in factory.__mro__ if "__init__" in vars(c) and c is not object]  # type: ignore[misc]
        if not targets:
            return {}
    else:
        targets = [factory]
    accepted: dict[str, inspect.Parameter] = {}
    for target in targets:
        try:
            signature = inspect.signature(target)
        except (TypeError, ValueError):
            return None
        open_ended = False
        for position, parameter in enumerate(signature.parameters.values()):
            if position == 0 and inspect.isclass(factory) and parameter.name == "self":
                continue
            if parameter.kind is inspect.Parameter.VAR_KEYWORD:
                open_ended = True
            elif parameter.kind in (inspect.Parameter.KEYWORD_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD):
                accepted.setdefault(parameter.name, parameter)
        if not open_ended:
            return accepted
        if not inspect.isclass(factory):
            return None
    return None  # **kwargs all the way to object: anything goes


def check_options(kind: str, name: str, factory: Callable[..., Any], options: Mapping[str, Any]) -> None:
    """Refuse option names ``factory`` does not accept (one line, with the nearest names)."""
    accepted = accepted_options(factory)
    if accepted is None:
        return
    for key in options:
        if key not in accepted:
            raise UnknownNameError(f"option of {kind} {name!r}", key, accepted)


def convert_value(text: str, default: Any) -> Any:
    """``text`` as the type of ``default`` (bool, int, float, str); untyped: int, float, bool words, else str."""
    text = text.strip()
    if isinstance(default, bool):
        if text.lower() in _TRUE:
            return True
        if text.lower() in _FALSE:
            return False
        raise ValueError(f"expected true or false, got {text!r}")
    if isinstance(default, int):
        return int(text)
    if isinstance(default, float):
        value = float(text)
        if math.isnan(value):
            raise ValueError("NaN is not a value")
        return value
    if isinstance(default, str):
        return text
    for convert in (int, float):
        try:
            return convert(text)
        except ValueError:
            pass
    if text.lower() in _TRUE + _FALSE:
        return text.lower() in _TRUE
    return text


def parse_spec(spec: str) -> tuple[str, dict[str, str]]:
    """``"name:key=value,key=value"`` -> ``("name", {"key": "value", ...})``."""
    name, _, rest = spec.partition(":")
    name = name.strip()
    if not name:
        raise EgtaError(f"--solver {spec!r}: expected NAME or NAME:key=value,...")
    options: dict[str, str] = {}
    for item in filter(None, (part.strip() for part in rest.split(","))):
        key, equals, value = item.partition("=")
        if not equals or not key.strip():
            raise EgtaError(f"--solver {spec!r}: {item!r} is not key=value")
        if key.strip() in options:
            raise EgtaError(f"--solver {spec!r}: option {key.strip()!r} given twice")
        options[key.strip()] = value
    return name, options


def convert_options(kind: str, name: str, factory: Callable[..., Any], raw: Mapping[str, str]) -> dict[str, Any]:
    """Check the names in ``raw`` and convert each text value for ``factory``."""
    check_options(kind, name, factory, raw)
    accepted = accepted_options(factory) or {}
    converted = {}
    for key, text in raw.items():
        parameter = accepted.get(key)
        default = None if parameter is None or parameter.default is inspect.Parameter.empty else parameter.default
        try:
            converted[key] = convert_value(text, default)
        except ValueError as error:
            raise EgtaError(f"{kind} {name!r}, option {key}={text!r}: {error}") from None
    return converted
