"""Pickled maps and plans (the report's cPickle convention), with a safe loader.

Files are written with the standard ``pickle`` module wrapped in a small envelope
``{"schema_version": N, "kind": ..., "value": ...}``. ``load`` unpickles through an
allow-list: numpy arrays and dtypes, builtins containers, and quadnav's own value objects.
A pickle that names any other class (the usual way a tampered pickle runs code) is
refused with ``InputError``.
"""

from __future__ import annotations

import dataclasses
import enum
import io
import os
import pickle
from pathlib import Path
from typing import Any

from quadnav.errors import InputError

SCHEMA_VERSION = 1

_ALLOWED_MODULE_PREFIXES = ("quadnav.",)
_ALLOWED = {
    ("builtins", name)
    for name in (
        "dict",
        "list",
        "tuple",
        "set",
        "frozenset",
        "float",
        "int",
        "str",
        "bool",
        "complex",
        "bytes",
        "slice",
        "range",
    )
} | {
    ("numpy", "ndarray"),
    ("numpy", "dtype"),
    ("numpy.core.multiarray", "_reconstruct"),
    ("numpy._core.multiarray", "_reconstruct"),
    ("numpy.core.multiarray", "scalar"),
    ("numpy._core.multiarray", "scalar"),
    ("numpy._core.numeric", "_frombuffer"),
    ("numpy.core.numeric", "_frombuffer"),
    ("pathlib", "PosixPath"),
    ("pathlib", "WindowsPath"),
    ("pathlib", "Path"),
    ("collections", "OrderedDict"),
    ("copyreg", "_reconstructor"),
    ("builtins", "object"),
}
# numpy dtype classes are pickled by name (numpy.dtypes.Float64DType ...)
_ALLOWED_MODULES = {"numpy.dtypes"}


class _SafeUnpickler(pickle.Unpickler):
    def find_class(self, module: str, name: str) -> Any:
        if (module, name) in _ALLOWED or module in _ALLOWED_MODULES:
            return super().find_class(module, name)
        if module.startswith(_ALLOWED_MODULE_PREFIXES):
            # only quadnav's value objects (dataclasses): never a function a pickle could call
            obj = super().find_class(module, name)
            if isinstance(obj, type) and (
                dataclasses.is_dataclass(obj) or issubclass(obj, enum.Enum)
            ):
                return obj
        raise pickle.UnpicklingError(
            f"refusing to load {module}.{name}: not a numpy or quadnav type"
        )


def dump(value: Any, path: str | Path, kind: str) -> Path:
    """Pickle ``value`` to ``path`` atomically (write a temp file, then rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    with open(tmp, "wb") as f:
        pickle.dump(
            {"schema_version": SCHEMA_VERSION, "kind": kind, "value": value},
            f,
            protocol=pickle.HIGHEST_PROTOCOL,
        )
    os.replace(tmp, path)
    return path


def load(path: str | Path, kind: str | None = None) -> Any:
    """Load a quadnav pickle; InputError if it is missing, corrupt, foreign or another kind."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from exc
    try:
        envelope = _SafeUnpickler(io.BytesIO(raw)).load()
    except pickle.UnpicklingError as exc:
        raise InputError(f"{path}: {exc}") from exc
    except Exception as exc:
        raise InputError(
            f"{path}: not a readable quadnav pickle ({type(exc).__name__}: {exc})"
        ) from exc
    if not isinstance(envelope, dict) or "schema_version" not in envelope:
        raise InputError(f"{path}: not a quadnav pickle (no schema_version)")
    if envelope["schema_version"] != SCHEMA_VERSION:
        raise InputError(
            f"{path}: schema_version {envelope['schema_version']} is not {SCHEMA_VERSION}"
        )
    if kind is not None and envelope.get("kind") != kind:
        raise InputError(f"{path}: holds a {envelope.get('kind')!r}, expected {kind!r}")
    return envelope["value"]
