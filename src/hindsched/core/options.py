"""Plugin options: each plugin owns a pydantic model; unknown keys are refused."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from pydantic import BaseModel, ConfigDict, ValidationError

from hindsched.core.errors import ConfigError

__all__ = ["PluginOptions", "coerce_options", "format_validation_error"]


class PluginOptions(BaseModel):
    """Base of every plugin's options model: frozen, no unknown keys."""

    model_config = ConfigDict(extra="forbid", frozen=True)


OptionsT = TypeVar("OptionsT", bound=PluginOptions)


def format_validation_error(err: ValidationError, prefix: str = "") -> str:
    """One readable line from a pydantic error: ``where.key: what is wrong``."""
    parts = []
    for e in err.errors()[:3]:
        loc = ".".join(str(x) for x in e["loc"])
        where = ".".join(p for p in (prefix, loc) if p)
        msg = e["msg"]
        if e["type"] == "extra_forbidden":
            msg = "unknown key"
        parts.append(f"{where}: {msg}" if where else msg)
    more = len(err.errors()) - 3
    if more > 0:
        parts.append(f"and {more} more")
    return "; ".join(parts)


def coerce_options(
    model: type[OptionsT], options: OptionsT | Mapping[str, Any] | None, where: str = ""
) -> OptionsT:
    """Validate ``options`` against ``model``; a mapping is checked, a model instance kept."""
    if isinstance(options, model):
        return options
    if isinstance(options, BaseModel):
        options = options.model_dump()
    try:
        return model.model_validate(dict(options or {}))
    except ValidationError as err:
        raise ConfigError(format_validation_error(err, where)) from None
