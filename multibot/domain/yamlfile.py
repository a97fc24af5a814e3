"""The one way a YAML file becomes a typed object: ``yaml.safe_load``, then a pydantic model.

Used by the competency library, the configuration and world files. An error is one
``ConfigError`` line naming the file and each bad field (``obstacles.0.yaw: ...``), with a
"did you mean" hint for an unknown key.
"""

from __future__ import annotations

import difflib
import types
import typing
from pathlib import Path
from typing import Any, TypeVar

import pydantic
import yaml
from pydantic import BaseModel

from multibot.domain.errors import ConfigError
from multibot.domain.textsafe import escape_controls

M = TypeVar("M", bound=BaseModel)


def read_yaml(path: str | Path, what: str) -> Any:
    """The data of a YAML (or JSON) file; ``ConfigError`` if it cannot be read or parsed."""
    path = Path(path)
    try:
        return yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise ConfigError(f"{path}: cannot read {what}: {exc}") from None


def _hint(model: Any, loc: tuple[Any, ...]) -> str:
    """A "did you mean" hint for an unknown key, from the allowed names at its level."""
    for part in loc[:-1]:
        while typing.get_origin(model) in (typing.Union, types.UnionType):
            model = next(a for a in typing.get_args(model) if a is not type(None))
        if isinstance(model, type) and issubclass(model, BaseModel):
            model = model.model_fields[str(part)].annotation
        else:  # a dict[str, Model] or list[Model] level: step into the value type
            model = typing.get_args(model)[-1]
    while typing.get_origin(model) in (typing.Union, types.UnionType):
        model = next(a for a in typing.get_args(model) if a is not type(None))
    if not (isinstance(model, type) and issubclass(model, BaseModel)):
        return ""
    close = difflib.get_close_matches(str(loc[-1]), list(model.model_fields), n=1, cutoff=0.5)
    return f" (did you mean {close[0]!r}?)" if close else ""


def validate(model: type[M], data: Any, source: str, what: str) -> M:
    """``data`` as a ``model``; ``ConfigError`` naming every bad field of ``source``."""
    try:
        return model.model_validate(data)
    except pydantic.ValidationError as exc:
        lines = []
        for err in exc.errors():
            path = ".".join(str(p) for p in err["loc"]) or "<root>"
            hint = _hint(model, err["loc"]) if err["type"] == "extra_forbidden" else ""
            msg = err["msg"].removeprefix("Value error, ")  # a validator's own sentence
            lines.append(escape_controls(f"{path}: {msg}{hint}"))  # a key may hold a newline
        raise ConfigError(f"{source}: invalid {what}: {'; '.join(lines)}") from None


def load_yaml(model: type[M], path: str | Path, what: str) -> M:
    """A YAML file read and validated as ``model``."""
    return validate(model, read_yaml(path, what), str(path), what)
