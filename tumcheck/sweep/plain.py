"""Task specifications and results as plain data: checks, canonical text, store keys, seeds.

A spec is plain data (dicts of ``str``, ``int``, ``float``, ``bool``,
``None``, lists and dicts); :func:`canonical_spec` is its canonical JSON,
:func:`spec_key` the store key hashed from it, and :func:`task_seed` /
:func:`seeded_specs` give each task a seed from its parameters.
:func:`to_plain` turns a task's result into JSON-ready plain data.  The checks
of the parameters the built-in sweeps share (positive integers, box shapes)
live here too, at the bottom of the package's import order.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from collections.abc import Iterable
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from tumcheck.errors import InputError


def to_plain(value: Any, path: str = "result") -> Any:
    """``value`` as JSON-ready plain data, or ``TypeError`` naming the offending item.

    numpy scalars and arrays become Python numbers and lists, tuples and sets
    lists (sets sorted), ``Fraction`` its exact string ``"p/q"``, ``Path`` a
    string, a dataclass the dict of its fields; non-finite floats become the
    strings ``"nan"``, ``"inf"``, ``"-inf"`` (strict JSON has no such numbers).
    Dict keys must be strings (integer keys are turned into strings).

    >>> to_plain({"det": np.int64(-2), "x": np.array([0.5, 1.0]), "v": Fraction(1, 3), "k": (1, 2)})
    {'det': -2, 'x': [0.5, 1.0], 'v': '1/3', 'k': [1, 2]}
    >>> to_plain({"f": open})
    Traceback (most recent call last):
    ...
    TypeError: result['f'] of type builtin_function_or_method is not plain data
    """
    if value is None or isinstance(value, bool | str):
        return value
    if isinstance(value, int):
        return int(value)
    if isinstance(value, float):
        return value if math.isfinite(value) else repr(value)
    if isinstance(value, np.generic):
        return to_plain(value.item(), path)
    if isinstance(value, np.ndarray):
        return to_plain(value.tolist(), path)
    if isinstance(value, Fraction):
        return str(value)
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            if isinstance(k, int | np.integer) and not isinstance(k, bool):
                k = str(int(k))
            if not isinstance(k, str):
                raise TypeError(f"{path} has a key {k!r} of type {type(k).__name__}; keys must be strings")
            out[k] = to_plain(v, f"{path}[{k!r}]")
        return out
    if isinstance(value, list | tuple):
        return [to_plain(v, f"{path}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, set | frozenset):
        return [to_plain(v, f"{path}[{i}]") for i, v in enumerate(sorted(value))]
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: to_plain(getattr(value, f.name), f"{path}.{f.name}") for f in dataclasses.fields(value)}
    raise TypeError(f"{path} of type {type(value).__name__} is not plain data")


def _check_spec_data(value: Any, path: str) -> Any:
    """A spec's plain data, strictly: no conversion beyond numpy scalars and tuples."""
    if value is None or isinstance(value, bool | str):
        return value
    if isinstance(value, int | np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        if not math.isfinite(value):
            raise InputError(f"{path} = {value!r} is not a finite number")
        return float(value)
    if isinstance(value, list | tuple):
        return [_check_spec_data(v, f"{path}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, dict):
        for k in value:
            if not isinstance(k, str):
                raise InputError(f"{path} has a key {k!r} of type {type(k).__name__}; keys must be strings")
        return {k: _check_spec_data(v, f"{path}[{k!r}]") for k, v in value.items()}
    raise InputError(
        f"{path} of type {type(value).__name__} is not plain data (str, int, float, bool, None, list, dict)"
    )


def canonical_spec(spec: dict, name: str = "spec") -> str:
    """The canonical JSON text of a task spec: sorted keys, no spaces, tuples as lists.

    Raises :class:`InputError` naming the offending item if ``spec`` is not a
    dict of plain data.

    >>> canonical_spec({"seed": 3, "shape": (1, 1, 0)})
    '{"seed":3,"shape":[1,1,0]}'
    """
    if not isinstance(spec, dict):
        raise InputError(f"{name} is a {type(spec).__name__}, not a dict")
    plain = _check_spec_data(spec, name)
    return json.dumps(plain, sort_keys=True, separators=(",", ":"), ensure_ascii=True)


def spec_key(spec: dict) -> str:
    """The store key of a task spec: the first 32 hex digits of SHA-256 of :func:`canonical_spec`.

    It depends only on the spec's content, not on key order:

    >>> spec_key({"a": 1, "b": [2, 3]}) == spec_key({"b": (2, 3), "a": 1})
    True
    >>> spec_key({"a": 1})
    '015abd7f5cc57a2dd94b7590f04ad808'
    """
    return _key_of_canonical(canonical_spec(spec))


def _key_of_canonical(text: str) -> str:
    return hashlib.sha256(text.encode("ascii")).hexdigest()[:32]


def task_seed(params: dict, base_seed: int) -> int:
    """A task's seed in ``[0, 2**32)``, derived from its parameters and a base seed.

    The seed is a hash of ``(base_seed, params)``, so it does not depend on
    where the task stands in the sweep, and different tasks get unrelated seeds.

    >>> task_seed({"n": 1}, 0) == task_seed({"n": 1}, 0), task_seed({"n": 1}, 0) == task_seed({"n": 2}, 0)
    (True, False)
    """
    if isinstance(base_seed, bool) or not isinstance(base_seed, int | np.integer):
        raise InputError(f"base seed {base_seed!r} must be an integer")
    text = canonical_spec({"base_seed": int(base_seed), "params": params}, "params")
    return int(hashlib.sha256(text.encode("ascii")).hexdigest()[:8], 16)


def seeded_specs(params_list: Iterable[dict], base_seed: int) -> list[dict]:
    """Each parameter dict with its own ``"seed"`` from :func:`task_seed` added.

    >>> [sorted(s) for s in seeded_specs([{"n": 1}, {"n": 2}], base_seed=0)]
    [['n', 'seed'], ['n', 'seed']]
    """
    out = []
    for i, params in enumerate(params_list):
        if not isinstance(params, dict):
            raise InputError(f"task parameters #{i} are a {type(params).__name__}, not a dict")
        if "seed" in params:
            raise InputError(f"task parameters #{i} already have a 'seed'")
        out.append({**params, "seed": task_seed(params, base_seed)})
    return out


# ------------------------------------------------------ parameter checks
def _positive_int(value: Any, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
        raise InputError(f"{name}={value!r} must be a positive integer")
    return int(value)


def _shape(value: Any, name: str = "shape") -> list[int]:
    if isinstance(value, str):  # "NXxNYxNZ", as on the command line
        parts = value.lower().split("x")
        if len(parts) != 3 or not all(part.strip().isdigit() for part in parts):
            raise InputError(f"{name}={value!r} must be NXxNYxNZ, e.g. 2x2x1")
        value = [int(part) for part in parts]
    try:
        shape = [int(n) for n in value]
    except (TypeError, ValueError):
        raise InputError(f"{name}={value!r} must be three non-negative integers") from None
    if len(shape) != 3 or min(shape) < 0 or any(int(n) != n for n in value):
        raise InputError(f"{name}={value!r} must be three non-negative integers")
    return shape
