"""The base of every configuration model: strict, frozen pydantic models that reject unknown keys,
wrong types, NaN and out-of-range values however a model is made (a file, ``Scenario(...)``,
``model_validate``), each with one ``ConfigError`` line naming the key, its value and the range;
tables laid over their defaults key by key; the value types shared by the models."""

from __future__ import annotations

from typing import Annotated, Any, Self, get_args, get_origin

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    SerializerFunctionWrapHandler,
    ValidationError,
    create_model,
    model_serializer,
    model_validator,
)

from rlv_takeoff.config.errors import ConfigError, describe

Pos = Annotated[float, Field(gt=0.0)]
NonNeg = Annotated[float, Field(ge=0.0)]
Unit = Annotated[float, Field(ge=0.0, le=1.0)]
Multiplier = Annotated[float, Field(gt=0.0, le=10.0)]


def _ordered(limits: tuple[float, float]) -> tuple[float, float]:
    if limits[0] >= limits[1]:
        raise ValueError("the low limit must be below the high one")
    return limits


Ordered = AfterValidator(_ordered)  # a (low, high) pair


def merge_tables(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    """``over`` laid onto ``base``, table by table (as a file is laid over the defaults)."""
    out = dict(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge_tables(out[key], value)
        else:
            out[key] = value
    return out


def _is_array(kind: Any) -> bool:
    return tuple in {get_origin(k) for k in (kind, *get_args(kind))}


class Strict(BaseModel):
    """Base: no unknown keys, no NaN or infinity, no conversions (``true`` is not a number nor
    "1" a switch), immutable; a table given for a key whose default is a table is laid over
    that default; a bad value is a one-line ``ConfigError``."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, strict=True)

    def __init__(self, /, **data: Any) -> None:
        try:
            super().__init__(**data)
        except ValidationError as exc:
            raise ConfigError(
                describe(exc.errors(), type(self).__name__, model=type(self))
            ) from None

    # as pydantic marks its own __init__: nested tables are validated without calling this one
    __init__.__pydantic_base_init__ = True  # type: ignore[attr-defined]

    @classmethod
    def model_validate(cls, obj: Any, **kwargs: Any) -> Self:
        """``obj`` validated; ``ConfigError`` (not ``ValidationError``) if it is not valid."""
        return cls.checked(obj, cls.__name__, **kwargs)

    @classmethod
    def checked(cls, obj: Any, origin: str, prefix: tuple[str, ...] = (), **kwargs: Any) -> Self:
        """``obj`` validated; a ``ConfigError`` starting with ``origin`` names every bad key
        (under ``prefix``) if it is not valid."""
        try:
            return super().model_validate(obj, **kwargs)
        except ValidationError as exc:
            raise ConfigError(describe(exc.errors(), origin, prefix, cls)) from None

    @model_validator(mode="before")
    @classmethod
    def _prepare(cls, data: Any) -> Any:
        """A table is laid over its default table; an array (a TOML list) is a tuple."""
        if not isinstance(data, dict):
            return data
        out = dict(data)
        for key, field in cls.model_fields.items():
            value = out.get(key)
            if isinstance(value, dict) and isinstance(field.default, BaseModel):
                out[key] = merge_tables(field.default.model_dump(), value)
            elif isinstance(value, list) and _is_array(field.annotation):
                out[key] = tuple(value)
        return out


class Partial(Strict):
    """Base of a table laid over a vehicle: every key optional (None: not given, and not
    dumped); the vehicle's own checks across keys run once it is laid over."""

    @model_serializer(mode="wrap")
    def _given(self, handler: SerializerFunctionWrapHandler) -> dict[str, Any]:
        return {key: value for key, value in handler(self).items() if value is not None}


def _partial(
    model: type[BaseModel], base: type[Partial] = Partial, name: str = ""
) -> type[Partial]:
    """``model`` as a ``Partial``; defined once, under a module-level name, so that it pickles."""
    name = name or f"{model.__name__}Partial"
    if name not in globals():
        fields: dict[str, Any] = {}
        for key, info in model.model_fields.items():
            kind = info.annotation
            kind = (
                _partial(kind)
                if isinstance(kind, type) and issubclass(kind, BaseModel)
                else info.rebuild_annotation()
            )
            fields[key] = (kind | None, None)
        globals()[name] = create_model(
            name,
            __base__=base,
            __module__=__name__,
            __doc__=f"Keys of {model.__name__}, each optional.",
            **fields,
        )
    return globals()[name]
