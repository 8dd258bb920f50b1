"""Spec plumbing shared by every spec family: the frozen base model, safe YAML loading, exact errors.

Every spec model derives from :class:`SpecModel` (frozen, ``extra="forbid"``, no NaN or infinity) and
declares its fields with :func:`field`, which puts the unit into the description and the JSON Schema.
:func:`load_yaml` reads a file with ``yaml.safe_load`` semantics only, refusing object-constructing tags
and alias bombs; :func:`validate` turns a pydantic ``ValidationError`` into a one-line
:class:`~hsrwalk.errors.SpecError` naming the YAML path and the bad value.
"""

from __future__ import annotations

import math
import types
import typing
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ConfigDict, Field, Tag, ValidationError

from hsrwalk.errors import SpecError

M = TypeVar("M", bound=BaseModel)

#: Files larger than this are refused before parsing [bytes].
MAX_SPEC_BYTES = 1 << 20
#: YAML documents with more alias references than this are refused (billion-laughs guard).
MAX_ALIASES = 64


class SpecModel(BaseModel):
    """Base of all spec models: frozen, unknown keys forbidden, NaN and infinity refused."""

    model_config = ConfigDict(
        frozen=True, extra="forbid", allow_inf_nan=False, validate_default=True
    )


def field(description: str, unit: str | None = None, **kwargs: Any) -> Any:
    """A pydantic ``Field`` whose description ends with its unit, e.g. ``"Thigh length [m]."``.

    Args:
        description: What the field means, one sentence.
        unit: SI unit (``"m"``, ``"kg"``, ``"s"``, ``"N*m"``, ``"rad"``, ``"1"`` for dimensionless).
        **kwargs: Passed to ``pydantic.Field`` (``default``, ``gt``, ``ge``, ...).
    """
    text = f"{description} [{unit}]." if unit else f"{description}."
    extra: dict[str, Any] | None = {"unit": unit} if unit else None
    return Field(description=text, json_schema_extra=extra, **kwargs)


def _empty(values: tuple[float, ...]) -> bool:
    return len(values) == 0


def drawn_values(description: str, unit: str) -> Any:
    """A tuple field of per-part values a model replicate draws (empty by default), left out of
    the dumps (and so of the cache keys) while empty, so that specs dump as they did without it."""
    return field(description, unit, default=(), exclude_if=_empty)


class _BoundedSafeLoader(yaml.SafeLoader):
    """SafeLoader that counts alias references, so that a "billion laughs" document is refused."""

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._aliases = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > MAX_ALIASES:
                raise SpecError(f"more than {MAX_ALIASES} YAML aliases: refused (alias bomb?)")
        return super().compose_node(parent, index)


def load_yaml(path: str | Path) -> dict[str, Any]:
    """Read a YAML mapping from ``path`` safely.

    Args:
        path: The file.

    Returns:
        The top-level mapping.

    Raises:
        SpecError: The file is missing, a directory, unreadable, binary, too large, not YAML,
            empty, not a mapping, or uses object-constructing tags or too many aliases.
    """
    p = Path(path)
    if not p.exists():
        raise SpecError(f"{p}: no such file")
    if p.is_dir():
        raise SpecError(f"{p}: is a directory, not a YAML file")
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise SpecError(f"{p}: cannot read: {exc.strerror}") from None
    if len(raw) > MAX_SPEC_BYTES:
        raise SpecError(
            f"{p}: {len(raw)} bytes, larger than the {MAX_SPEC_BYTES} allowed for a spec"
        )
    if b"\x00" in raw:
        raise SpecError(f"{p}: binary file, not YAML")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise SpecError(f"{p}: not UTF-8 text") from None
    try:
        loader = _BoundedSafeLoader(text)
        try:
            data = loader.get_single_data()
        finally:
            loader.dispose()
    except SpecError as exc:
        raise SpecError(f"{p}: {exc}") from None
    except yaml.constructor.ConstructorError as exc:
        tag = getattr(exc, "problem", "") or "unsupported tag"
        raise SpecError(f"{p}: refused YAML tag: {tag.strip()}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or "invalid syntax"
        raise SpecError(f"{p}: not valid YAML{where}: {problem}") from None
    if data is None:
        raise SpecError(f"{p}: empty file, expected a mapping")
    if not isinstance(data, dict):
        raise SpecError(f"{p}: expected a mapping at the top level, got {type(data).__name__}")
    return data


def _fmt_value(value: Any) -> str:
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    text = repr(value) if isinstance(value, str) else str(value)
    if isinstance(value, dict | list):
        text = yaml.safe_dump(value, default_flow_style=True, width=10_000).strip()
    return text if len(text) <= 60 else text[:57] + "..."


def _num(x: Any) -> str:
    return str(int(x)) if isinstance(x, float) and x.is_integer() else str(x)


def _is_model(t: Any) -> bool:
    return isinstance(t, type) and issubclass(t, BaseModel)


def _next_type(annotation: Any) -> Any:
    """The model class or container inside an annotation (Optional/Union/Annotated unpacked)."""
    origin = typing.get_origin(annotation)
    if origin in (typing.Union, types.UnionType):
        for arg in typing.get_args(annotation):
            t = _next_type(arg)
            if _is_model(t) or typing.get_origin(t) in (list, tuple, dict):
                return t
        return None
    if origin is typing.Annotated:
        return _next_type(typing.get_args(annotation)[0])
    return annotation


def _members(annotation: Any) -> list[tuple[Any, list[Any]]]:
    """The models of a discriminated union with their tags: a member's ``Tag`` (a callable
    discriminator's) or else the values of its ``kind`` field; [] if ``annotation`` is no union."""
    if typing.get_origin(annotation) is typing.Annotated:
        return _members(typing.get_args(annotation)[0])
    if typing.get_origin(annotation) not in (typing.Union, types.UnionType):
        return []
    out: list[tuple[Any, list[Any]]] = []
    for arg in typing.get_args(annotation):
        tags: list[Any] = []
        if typing.get_origin(arg) is typing.Annotated:
            arg, *meta = typing.get_args(arg)
            tags = [m.tag for m in meta if isinstance(m, Tag)]
        kind = arg.model_fields.get("kind") if _is_model(arg) else None
        if kind is not None and not tags:
            tags = list(typing.get_args(kind.annotation))
        if _is_model(arg):
            out.append((arg, tags))
    return out


def _tagged(annotation: Any, tag: Any) -> Any:
    """The member of a union of models whose tag is ``tag`` (a discriminated union's member,
    which pydantic names in an error's location), else None."""
    return next((arg for arg, tags in _members(annotation) if tag in tags), None)


def _tags(annotation: Any) -> list[str]:
    """The tags of a discriminated union of models, in order."""
    return [str(t) for _, tags in _members(annotation) for t in tags]


def _walk(model: type[BaseModel], loc: tuple[Any, ...]) -> tuple[Any, Any]:
    """Follow ``loc`` through ``model``: (the type reached, the FieldInfo of the last key or None)."""
    cur: Any = model
    info = None
    raw: Any = None
    for key in loc:
        member = _tagged(raw, key)
        if member is not None:
            cur, raw = member, None
            continue
        if typing.get_origin(cur) in (list, tuple, dict):
            args = [a for a in typing.get_args(cur) if a is not Ellipsis]
            raw = args[-1] if args else None
            cur = _next_type(raw) if args else None
            continue
        if not _is_model(cur) or not isinstance(key, str) or key not in cur.model_fields:
            return None, None
        info = cur.model_fields[key]
        raw = info.annotation
        cur = _next_type(raw)
    return cur, info


def _untagged(model: type[BaseModel], loc: tuple[Any, ...]) -> tuple[Any, ...]:
    """``loc`` without the discriminated unions' tags (``terrain.rough.amplitude`` is the YAML's
    ``terrain.amplitude``)."""
    out: list[Any] = []
    for i, key in enumerate(loc):
        if i and _tagged(_raw_at(model, loc[:i]), key) is not None:
            continue
        out.append(key)
    return tuple(out)


def _raw_at(model: type[BaseModel], loc: tuple[Any, ...]) -> Any:
    """The annotation of the field at ``loc`` (None where it is no field)."""
    _, info = _walk(model, loc)
    return None if info is None or not loc or not isinstance(loc[-1], str) else info.annotation


def _unit_of(model: type[BaseModel], loc: tuple[Any, ...]) -> str:
    _, info = _walk(model, loc)
    extra = getattr(info, "json_schema_extra", None)
    if isinstance(extra, dict) and extra.get("unit") and extra["unit"] != "1":
        return f" {extra['unit']}"
    return ""


def format_validation_error(exc: ValidationError, model: type[BaseModel], prefix: str = "") -> str:
    """One line for the first error of ``exc``: ``path.to.field: message, got value``.

    Args:
        exc: The pydantic error.
        model: The model that was validated (to find units and allowed keys).
        prefix: YAML path of the model's root, e.g. ``"robot"``.
    """
    errors = exc.errors(include_url=False)
    err = errors[0]
    loc = tuple(err["loc"])
    shown = _untagged(model, loc)
    path = ".".join(str(p) for p in ((prefix,) if prefix else ()) + shown) or "<root>"
    kind = err["type"]
    ctx = err.get("ctx", {}) or {}
    value = err.get("input")
    unit = _unit_of(model, loc)
    got = f", got {_fmt_value(value)}"
    if kind == "greater_than":
        msg = f"must be > {_num(ctx['gt'])}{unit}{got}"
    elif kind == "greater_than_equal":
        msg = f"must be >= {_num(ctx['ge'])}{unit}{got}"
    elif kind == "less_than":
        msg = f"must be < {_num(ctx['lt'])}{unit}{got}"
    elif kind == "less_than_equal":
        msg = f"must be <= {_num(ctx['le'])}{unit}{got}"
    elif kind == "extra_forbidden":
        owner, _ = _walk(model, loc[:-1])
        allowed = ", ".join(owner.model_fields) if _is_model(owner) else ""
        msg = f"unknown key{got}" + (f" (allowed: {allowed})" if allowed else "")
    elif kind == "missing":
        msg = "required key is missing"
    elif kind == "finite_number":
        msg = f"must be a finite number{unit}{got}"
    elif kind in ("float_parsing", "float_type", "int_parsing", "int_type", "int_from_float"):
        what = "an integer" if kind.startswith("int") else "a number"
        msg = f"must be {what}{unit}{got}"
    elif kind in ("model_type", "dict_type", "model_attributes_type"):
        msg = f"must be a mapping{got}"
    elif kind in ("list_type", "tuple_type"):
        msg = f"must be a list{got}"
    elif kind == "robot_kind" and isinstance(value, dict):  # spec.imported's discriminator
        path += ".kind"
        msg = f"{err['msg']}, got {_fmt_value(value.get('kind'))}"
    elif kind in ("union_tag_invalid", "union_tag_not_found"):
        tags = ", ".join(_tags(_raw_at(model, loc)))
        path += "." + str(ctx.get("discriminator", "kind")).strip("'")
        tag = ctx.get("tag")
        msg = f"must be one of {tags}" + (f", got {_fmt_value(tag)}" if tag is not None else "")
    elif kind == "value_error":
        msg = str(ctx.get("error", err["msg"])).removeprefix("Value error, ")
        if "got" not in msg:
            msg += got
    else:
        text = err["msg"]
        msg = text[0].lower() + text[1:] + got
    more = f" (and {len(errors) - 1} more errors)" if len(errors) > 1 else ""
    if path == "<root>" and kind == "value_error":
        return f"{msg}{more}"  # a whole-spec check names its own fields
    return f"{path}: {msg}{more}"


def validate(model: type[M], data: Any, prefix: str = "") -> M:
    """Validate ``data`` against ``model``, raising a one-line :class:`SpecError` on failure."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise SpecError(format_validation_error(exc, model, prefix)) from None


def to_yaml(model: BaseModel) -> str:
    """The model as YAML, in field order (what a resolved spec looks like on disk)."""
    return yaml.safe_dump(model.model_dump(mode="json"), sort_keys=False, width=100)


def set_path(data: dict[str, Any], path: list[str], value: object) -> None:
    """Set ``data[path[0]][path[1]]... = value``, creating missing mappings.

    A non-mapping met on the way is left as it is, so that validation names it.
    """
    node: Any = data
    for key in path[:-1]:
        if node.get(key) is None:
            node[key] = {}
        node = node[key]
        if not isinstance(node, dict):
            return
    node[path[-1]] = value


#: Keys of a spec file that may hold a path to another YAML file (relative to the file) to inline.
INCLUDES = ("robot", "cpg")


#: Per key of a spec file, what makes its value's paths absolute: a function of the value and the
#: directory of the file that holds it (e.g. :data:`hsrwalk.spec.imported.ROBOT_PATHS`).
Resolvers = Mapping[str, Callable[[Any, Path], Any]]


def load_spec(
    model: type[M],
    path: str | Path,
    overrides: dict[str, Any] | None = None,
    includes: tuple[str, ...] = INCLUDES,
    resolve: Resolvers | None = None,
) -> M:
    """Load a spec file: ``includes`` keys may hold paths (relative to the file) to other YAML files.

    Args:
        model: The spec model.
        path: The YAML file.
        overrides: Values to set after loading, by dotted YAML path (``{"gait.n_steps": 2}``).
        includes: Keys whose string value is a path to inline.
        resolve: Per key, the function that makes its value's own paths absolute (:func:`load_data`).
    """
    data = load_data(path, includes, resolve)
    for key, value in (overrides or {}).items():
        set_path(data, key.split("."), value)
    return validate(model, data)


def load_data(
    path: str | Path, includes: tuple[str, ...] = INCLUDES, resolve: Resolvers | None = None
) -> dict[str, Any]:
    """A spec file's mapping with the ``includes`` keys that hold paths (relative to the file)
    replaced by those files' mappings; not validated. The paths inside the value of a key of
    ``resolve`` (an imported robot's) are made absolute against the YAML that holds them."""
    p, resolvers = Path(path), resolve or {}
    data = load_yaml(p)
    base = p.resolve().parent
    for key in includes:
        value = data.get(key)
        if isinstance(value, str):
            try:
                data[key] = load_yaml((base / value).resolve())
            except SpecError as exc:
                raise SpecError(f"{key}: {exc}") from None
            if key in resolvers:
                data[key] = resolvers[key](data[key], (base / value).resolve().parent)
        elif key in resolvers and key in data:
            data[key] = resolvers[key](value, base)
    return data


def check_order(low: float, high: float, names: tuple[str, str]) -> None:
    """Raise the spec's one-line error unless ``low < high`` (e.g. joint limits, search bounds)."""
    if not low < high:
        a, b = names
        raise ValueError(f"{a} must be < {b}, got {a}={low}, {b}={high}")
