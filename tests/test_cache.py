"""The rollout cache: stable keys that tell walks apart, and entries that survive a restart."""

from __future__ import annotations

import json
import re

import pytest

from hsrwalk.experiment.cache import RolloutCache, walk_key
from hsrwalk.spec.walk import load_walk

from .conftest import ROOT


@pytest.fixture(scope="module")
def spec():
    return load_walk(ROOT / "experiments" / "walk.yaml")


def test_key_is_stable_and_short(spec):
    """The same walk and kind give the same 20-hex-digit key, also from a fresh copy of the spec."""
    key = walk_key(spec, "metrics")
    assert re.fullmatch(r"[0-9a-f]{20}", key)
    again = load_walk(ROOT / "experiments" / "walk.yaml")
    assert walk_key(again, "metrics") == key


def test_key_tells_walks_and_kinds_apart(spec):
    """Another seed, another step length, or another kind of request is another key."""
    keys = {
        walk_key(spec, "metrics"),
        walk_key(spec, "walk:runs/a:True"),
        walk_key(spec, "walk:runs/a:False"),
        walk_key(spec.model_copy(update={"seed": spec.seed + 1}), "metrics"),
        walk_key(load_walk(ROOT / "experiments" / "walk.yaml", {"gait.command.step_length": 0.05}), "metrics"),
    }  # fmt: skip
    assert len(keys) == 5


def test_put_then_get_across_instances(tmp_path):
    """What is put is got back equal, also by a new cache on the same run directory (a resumed
    run); hits and misses count gets found and puts."""
    cache = RolloutCache(tmp_path)
    assert cache.get("k1") is None
    metrics = {"f_N": 1234.5, "outcome": "completed", "fell": False, "n_steps": 7}
    cache.put("k1", metrics)
    assert (cache.hits, cache.misses) == (0, 1)
    assert cache.get("k1") == metrics
    assert cache.hits == 1
    resumed = RolloutCache(tmp_path)
    assert resumed.get("k1") == metrics
    assert json.loads((tmp_path / "rollouts" / "k1.json").read_text()) == metrics


def test_corrupt_entry_is_missing(tmp_path):
    """A truncated entry (a crash before atomic writes, or a disk error) reads as missing, not a hit."""
    cache = RolloutCache(tmp_path)
    (tmp_path / "rollouts" / "bad.json").write_text('{"f_N": 12')
    assert cache.get("bad") is None
    assert cache.hits == 0


def test_nonfinite_metrics_round_trip_through_strict_json(tmp_path):
    """A walk's NaN and infinite metrics are stored as strict JSON (null, named under the cache's
    NONFINITE key) and come back as the same floats; None stays None, finite floats bit for bit."""
    import json
    import math

    from hsrwalk.experiment.cache import NONFINITE, RolloutCache

    cache = RolloutCache(tmp_path)
    metrics = {"f_N": 0.1 + 0.2, "cpg_lag_s": math.nan, "low": -math.inf, "error": None}
    cache.put("k", metrics)
    text = (tmp_path / "rollouts" / "k.json").read_text()
    stored = json.loads(text, parse_constant=lambda c: (_ for _ in ()).throw(ValueError(c)))
    assert stored["cpg_lag_s"] is None and stored[NONFINITE] == {"cpg_lag_s": "nan", "low": "-inf"}
    back = cache.get("k")
    assert back is not None and back["f_N"] == 0.1 + 0.2 and back["error"] is None
    assert math.isnan(back["cpg_lag_s"]) and back["low"] == -math.inf and NONFINITE not in back
