"""Each option file's values are the code's defaults: one source of truth for every parameter.

The YAML documents the parameters and lets a user override them; the class's constructor
holds the same defaults, so code that builds a stage without a config (a notebook, a test, a
plugin's subclass) gets exactly what `quadnav` runs. A YAML value that differs from the
constructor's default fails here, naming both. Interpolations (``${seed}``) are skipped.
"""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest
import yaml
from hydra.utils import get_class

from quadnav.paths import CONF_DIR

SKIP_GROUPS = {"experiment", "preset"}  # overlays, not options with a class
IDENTITY = {"name", "spec"}  # what an option selects (robot=a1 is spec a1), not a default


def _option_files() -> list[Path]:
    return sorted(
        p
        for p in CONF_DIR.rglob("*.yaml")
        if p.parent != CONF_DIR and p.relative_to(CONF_DIR).parts[0] not in SKIP_GROUPS
    )


def _drift(cls, values: dict, prefix: str) -> list[str]:
    params = inspect.signature(cls.__init__).parameters
    out = []
    for key, value in values.items():
        if key.startswith("_") or key not in params or key in IDENTITY:
            continue
        default = params[key].default
        if default is inspect.Parameter.empty:
            continue  # required: the YAML is the only source
        if isinstance(value, str) and "${" in value:
            continue
        if isinstance(value, dict) and default is None:
            continue  # a nested block whose defaults live in its own class
        if isinstance(value, list) and isinstance(default, tuple):
            default = list(default)
        if value != default:
            out.append(f"{prefix}.{key}: YAML {value!r} != code {default!r}")
    return out


@pytest.mark.parametrize(
    "path", _option_files(), ids=[str(p.relative_to(CONF_DIR)) for p in _option_files()]
)
def test_yaml_values_are_the_code_defaults(path):
    values = yaml.safe_load(path.read_text()) or {}
    target = values.get("_target_")
    assert target, f"{path} names no _target_"
    cls = get_class(target)
    group = str(path.relative_to(CONF_DIR).parent).replace("/", ".")
    assert _drift(cls, values, group) == []


def test_validators_word_every_key_alike():
    from quadnav.errors import ConfigError
    from quadnav.validate import grid_cells, integer, number, one_of, positive

    cases = [
        (
            lambda: positive("fine", "heightmap.resolution", "metres per cell"),
            "heightmap.resolution='fine': must be a number > 0 (metres per cell)",
        ),
        (
            lambda: number(1.5, "world.roughness", gt=0, le=1),
            "world.roughness=1.5: must be a number > 0 and <= 1",
        ),
        (lambda: number(float("nan"), "k"), "k=nan: must be a number"),
        (
            lambda: integer(True, "world.octaves", ge=1),
            "world.octaves=True: must be an integer >= 1",
        ),
        (
            lambda: one_of("x", "gait.com", ("torso", "links")),
            "gait.com='x': must be one of torso, links",
        ),
        (
            lambda: grid_cells((10, 6), 1e-4, "heightmap.resolution", 20_000_000),
            "heightmap.resolution=0.0001: a grid of 6e+09 cells over 10 x 6 m",
        ),
    ]
    for call, message in cases:
        with pytest.raises(ConfigError) as info:
            call()
        assert str(info.value).startswith(message), str(info.value)
    assert positive(0.5, "k") == 0.5 and integer(3, "k", ge=1, le=12) == 3
    assert grid_cells((10, 6), 0.02, "k", 20_000_000) == 501 * 301
