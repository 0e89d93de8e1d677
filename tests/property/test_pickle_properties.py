"""The pickle loader (``io/pickles.py``) refuses every global that is not allow-listed and
loads every value that is built only of allow-listed ones."""

from __future__ import annotations

import collections
import contextlib
import importlib
import inspect
import pickle
import pkgutil
from pathlib import Path, PurePosixPath

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import quadnav
from quadnav.errors import InputError
from quadnav.io import pickles
from quadnav.maps.grid_map import GridMap
from quadnav.maps.report_cost import ReportCostModel
from quadnav.maps.scatter import ScatterList

FAST = settings(max_examples=60, deadline=None, database=None)

# the usual ways a tampered pickle runs code, and library functions that read or write files
DANGEROUS = [
    ("os", "system"),
    ("posix", "system"),
    ("os", "execv"),
    ("subprocess", "Popen"),
    ("subprocess", "check_output"),
    ("builtins", "eval"),
    ("builtins", "exec"),
    ("builtins", "compile"),
    ("builtins", "getattr"),
    ("builtins", "setattr"),
    ("builtins", "__import__"),
    ("builtins", "open"),
    ("builtins", "type"),
    ("importlib", "import_module"),
    ("shutil", "rmtree"),
    ("pickle", "loads"),
    ("marshal", "loads"),
    ("types", "FunctionType"),
    ("types", "CodeType"),
    ("functools", "partial"),
    ("operator", "attrgetter"),
    ("operator", "methodcaller"),
    ("codecs", "decode"),
    ("runpy", "run_path"),
    ("numpy", "load"),
    ("numpy", "fromfile"),
    ("numpy", "frombuffer"),
    ("numpy.testing", "run_module_suite"),
    ("numpy.lib.npyio", "load"),
    ("pathlib", "PurePosixPath"),  # harmless, but not on the list
    ("collections", "namedtuple"),
    ("copyreg", "__newobj__"),
    ("builtins", "print"),
]


def _quadnav_globals() -> list[tuple[str, str]]:
    """Every public function and every class of quadnav's modules that is not a dataclass
    (a planner, a cost model, the unpickler itself ...): none is a value object."""
    found: set[tuple[str, str]] = set()
    for info in pkgutil.walk_packages(quadnav.__path__, "quadnav."):
        if info.name.startswith(
            ("quadnav.app", "quadnav.conf", "quadnav.worlds", "quadnav.robots")
        ):
            continue
        try:
            module = importlib.import_module(info.name)
        except Exception:  # an optional backend that is not installed
            continue
        for name, obj in vars(module).items():
            if getattr(obj, "__module__", None) != module.__name__:
                continue
            if inspect.isfunction(obj) or (
                inspect.isclass(obj) and not pickles.dataclasses.is_dataclass(obj)
            ):
                found.add((module.__name__, name))
    return sorted(found)


QUADNAV = _quadnav_globals()


def test_quadnav_has_classes_that_are_not_value_objects():
    """Not vacuous: the pool holds quadnav classes and functions of every kind."""
    names = {f"{m}.{n}" for m, n in QUADNAV}
    assert "quadnav.maps.report_cost.ReportCostModel" in names  # a class, not a dataclass
    assert "quadnav.io.pickles._SafeUnpickler" in names
    assert "quadnav.io.pickles.dump" in names and len(QUADNAV) > 100


def _global_pickle(module: str, name: str, protocol: int) -> bytes:
    """A pickle that calls ``module.name("x")``: GLOBAL (protocol 0) or STACK_GLOBAL (4)."""
    if protocol == 0:
        return f"c{module}\n{name}\n(S'x'\ntR.".encode()
    m, n = module.encode(), name.encode()
    return (
        b"\x80\x04\x8c" + bytes([len(m)]) + m + b"\x8c" + bytes([len(n)]) + n + b"\x93"
        b"\x8c\x01x\x85R."
    )


identifier = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,15}", fullmatch=True)


@FAST
@given(
    target=st.one_of(
        st.sampled_from(DANGEROUS),
        st.sampled_from(QUADNAV),
        st.tuples(st.sampled_from(["os", "sys", "numpy", "builtins", "torch", "x.y"]), identifier),
    ),
    protocol=st.sampled_from([0, 4]),
)
def test_every_global_that_is_not_allow_listed_is_refused(tmp_path_factory, target, protocol):
    module, name = target
    if (module, name) in pickles._ALLOWED or module in pickles._ALLOWED_MODULES:
        return  # a random identifier that happens to be allowed (builtins.int ...)
    path = tmp_path_factory.mktemp("evil") / "cost.pkl"
    path.write_bytes(_global_pickle(module, name, protocol))
    with pytest.raises(InputError) as info:
        pickles.load(path)
    message = str(info.value)
    assert message.startswith(f"{path}: ")
    exists = False
    with contextlib.suppress(Exception):
        exists = hasattr(importlib.import_module(module), name)
    if exists or not module.startswith("quadnav."):
        # refused by name, before anything is called
        assert f"refusing to load {module}.{name}: not a numpy or quadnav type" in message
    else:  # a quadnav name that does not exist: refused as unreadable
        assert "not a readable quadnav pickle" in message


def test_a_quadnav_object_that_is_not_a_value_object_is_refused_inside_an_envelope(tmp_path):
    """A well-formed envelope whose value is a cost model (a quadnav class, not a
    dataclass): refused by name, in every protocol (0 and 1 name
    ``copy_reg`` first, refused too)."""
    for protocol in range(pickle.HIGHEST_PROTOCOL + 1):
        path = tmp_path / f"cost{protocol}.pkl"
        envelope = {"schema_version": pickles.SCHEMA_VERSION, "kind": "cost"}
        envelope["value"] = ReportCostModel()
        path.write_bytes(pickle.dumps(envelope, protocol=protocol))
        name = "quadnav.maps.report_cost.Report" if protocol >= 2 else "copy_reg"
        with pytest.raises(InputError, match=f"refusing to load {name}"):
            pickles.load(path)


# ---- what is allowed loads, in every protocol ---------------------------------------------
scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(),
    st.floats(allow_nan=False),
    st.complex_numbers(allow_nan=False),
    st.text(max_size=5),
    st.binary(max_size=5),
)
arrays = st.builds(
    lambda values, dtype: np.array(values, dtype=dtype),
    st.lists(st.integers(-100, 100), max_size=6),
    st.sampled_from(["float64", "float32", "int64", "int8", "bool", "complex128"]),
)
leaves = st.one_of(
    scalars,
    arrays,
    st.sampled_from([np.float64(1.5), np.int32(3), np.dtype("float32"), np.dtype("int64")]),
    st.builds(Path, st.sampled_from(["a", "maps/cost.pkl", "/tmp"])),
    st.builds(lambda a, b: slice(a, b), st.integers(0, 5), st.integers(5, 9)),
    st.builds(range, st.integers(0, 9)),
)
values = st.recursive(
    leaves,
    lambda inner: st.one_of(
        st.lists(inner, max_size=3),
        st.tuples(inner, inner),
        st.dictionaries(st.text(max_size=3), inner, max_size=3),
        st.builds(collections.OrderedDict, st.dictionaries(st.text(max_size=3), inner, max_size=3)),
        st.frozensets(st.integers(), max_size=3),
        st.sets(st.text(max_size=3), max_size=3),
    ),
    max_leaves=8,
)


def _same(a, b) -> bool:
    if isinstance(a, np.ndarray):
        return isinstance(b, np.ndarray) and a.dtype == b.dtype and np.array_equal(a, b)
    if isinstance(a, dict):
        return type(a) is type(b) and a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list | tuple):
        return type(a) is type(b) and len(a) == len(b) and all(map(_same, a, b))
    return type(a) is type(b) and a == b


@FAST
@given(value=values, protocol=st.integers(3, pickle.HIGHEST_PROTOCOL))
def test_values_of_allowed_types_load_back_equal(tmp_path_factory, value, protocol):
    """Protocols 3 and up (quadnav writes the highest): protocols 0-2 name the builtins
    ``__builtin__``, which the allow-list does not know, so a set is refused there."""
    path = tmp_path_factory.mktemp("ok") / "v.pkl"
    envelope = {"schema_version": pickles.SCHEMA_VERSION, "kind": "v", "value": value}
    path.write_bytes(pickle.dumps(envelope, protocol=protocol))
    assert _same(pickles.load(path, kind="v"), value)


@pytest.mark.parametrize("protocol", range(3, pickle.HIGHEST_PROTOCOL + 1))
def test_quadnav_value_objects_load_back_in_every_protocol_from_3(tmp_path, protocol):
    grid = GridMap(np.arange(12.0).reshape(3, 4), (1.0, -2.0), 0.5, name="height")
    scatter = ScatterList(np.arange(8.0).reshape(2, 4), 0.1)
    for kind, value in (("height", grid), ("scatter", scatter)):
        path = tmp_path / f"{kind}.pkl"
        envelope = {"schema_version": pickles.SCHEMA_VERSION, "kind": kind, "value": value}
        path.write_bytes(pickle.dumps(envelope, protocol=protocol))
        back = pickles.load(path, kind=kind)
        assert type(back) is type(value)
    assert np.array_equal(back.points, scatter.points) and back.granularity == 0.1
    assert pickles.load(tmp_path / "height.pkl") == grid


def test_the_envelope_is_checked(tmp_path):
    """Each broken envelope is refused with its own message (and a good one loads)."""
    cases = {
        "missing.pkl": None,
        "corrupt.pkl": b"\x80\x04not a pickle",
        "empty.pkl": b"",
        "list.pkl": pickle.dumps([1, 2]),
        "no_version.pkl": pickle.dumps({"kind": "cost", "value": 1}),
        "v2.pkl": pickle.dumps({"schema_version": 2, "kind": "cost", "value": 1}),
    }
    for name, raw in cases.items():
        if raw is not None:
            (tmp_path / name).write_bytes(raw)
    expect = {
        "missing.pkl": r"missing.pkl: cannot read \(No such file or directory\)",
        "corrupt.pkl": r"corrupt.pkl: invalid load key, 'n'",
        "empty.pkl": r"empty.pkl: not a readable quadnav pickle \(EOFError: Ran out of input\)",
        "list.pkl": r"list.pkl: not a quadnav pickle \(no schema_version\)",
        "no_version.pkl": r"no_version.pkl: not a quadnav pickle \(no schema_version\)",
        "v2.pkl": r"v2.pkl: schema_version 2 is not 1",
    }
    for name, pattern in expect.items():
        with pytest.raises(InputError, match=pattern):
            pickles.load(tmp_path / name)
    path = pickles.dump({"a": 1}, tmp_path / "deep" / "er" / "cost.pkl", kind="cost")
    assert path == tmp_path / "deep" / "er" / "cost.pkl"
    assert sorted(p.name for p in path.parent.iterdir()) == ["cost.pkl"]  # no temp file left
    assert pickles.load(path) == {"a": 1} and pickles.load(str(path), kind="cost") == {"a": 1}
    raw = pickle.loads(path.read_bytes())
    assert raw == {"schema_version": 1, "kind": "cost", "value": {"a": 1}}
    assert path.read_bytes()[1] == pickle.HIGHEST_PROTOCOL
    with pytest.raises(InputError, match=r"cost.pkl: holds a 'cost', expected 'height'"):
        pickles.load(path, kind="height")
    assert PurePosixPath(path.name).suffix == ".pkl"
