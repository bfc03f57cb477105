"""Run records and canonical content: bit-exact round trips, corruption never trusted,
digests that ignore everything but validated content."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from fgs_verify.campaign.fingerprint import digest, model_content
from fgs_verify.trace.inputs import field_changes
from fgs_verify.campaign.record import CorruptRecord, RunRecord, decode, encode

KEY = "sha256:" + "ab" * 32


def test_arrays_and_json_products_round_trip_bit_for_bit():
    special = np.array([np.nan, -0.0, np.inf, -np.inf, 5e-324, 1.0 / 3.0])
    rec = RunRecord(7, {"residual_std_mas_x": 0.1 + 0.2, "nan_metric": float("nan")},
                    {"evidence": {"t_s": [0.0, 0.5], "signals": {"x": {"unit": "mas"}}},
                     "pointing:abc": {"sigma": special.reshape(2, 3),
                                      "counts": np.arange(4, dtype=np.int32)}})
    back = decode(encode(KEY, rec), KEY)
    assert back.seed == 7 and back.metrics["residual_std_mas_x"] == 0.1 + 0.2
    assert np.isnan(back.metrics["nan_metric"])
    assert back.products["evidence"] == rec.products["evidence"]
    arrays = back.products["pointing:abc"]
    assert arrays["sigma"].shape == (2, 3) and arrays["sigma"].dtype == np.float64
    assert arrays["sigma"].tobytes() == special.tobytes()           # NaN, -0.0 and all
    assert arrays["counts"].dtype == np.int32 and arrays["counts"].tolist() == [0, 1, 2, 3]


@settings(max_examples=50, deadline=None)
@given(hnp.arrays(np.float64, hnp.array_shapes(max_dims=3, max_side=6),
                  elements=st.floats(allow_nan=True, allow_infinity=True, width=64)))
def test_any_float_array_round_trips_exactly(arr):
    back = decode(encode(KEY, RunRecord(1, {}, {"a": {"v": arr}})), KEY).products["a"]["v"]
    assert back.shape == arr.shape and back.tobytes() == arr.tobytes()


def test_encoding_is_deterministic():
    a = RunRecord(1, {"b": 1.0, "a": 2.0}, {"p": {"y": 1, "x": [1, 2]}})
    b = RunRecord(1, {"a": 2.0, "b": 1.0}, {"p": {"x": [1, 2], "y": 1}})
    assert encode(KEY, a) == encode(KEY, b)


@pytest.mark.parametrize("damage", ["truncate", "flip", "empty", "other-key", "no-digest"])
def test_damaged_records_are_rejected(damage):
    data = bytearray(encode(KEY, RunRecord(3, {"m": 1.25}, {})))
    key = KEY
    if damage == "truncate":
        data = data[:-5]
    elif damage == "flip":
        data[data.index(b"1.25") + 2] = ord("3")
    elif damage == "empty":
        data = bytearray()
    elif damage == "other-key":
        key = "sha256:" + "cd" * 32
    else:
        data = data[data.index(b"\n") + 1:]
    with pytest.raises(CorruptRecord):
        decode(bytes(data), key)


def test_a_forged_body_with_a_matching_digest_but_another_format_is_rejected():
    import hashlib

    body = json.dumps({"format": "something-else", "version": 1, "key": KEY}).encode()
    data = b"sha256:" + hashlib.sha256(body).hexdigest().encode() + b"\n" + body
    with pytest.raises(CorruptRecord, match="format"):
        decode(data, KEY)


FIELD = st.text(alphabet="ab_1", max_size=2)     # field names (no dots or spaces)
json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-5, 5) | st.text(max_size=3)
    | st.floats(allow_nan=False, allow_infinity=False),
    lambda kids: st.lists(kids, max_size=3) | st.dictionaries(FIELD, kids, max_size=3),
    max_leaves=12)


@settings(max_examples=60, deadline=None)   # deep JSON values: 60 cover the shapes
@given(json_values, json_values)
def test_field_changes_are_empty_exactly_when_contents_are_equal(a, b):
    assert (field_changes(a, b) == []) == (a == b)
    assert field_changes(a, a) == []
    if isinstance(a, dict) and isinstance(b, dict) and a != b:
        for path in field_changes(a, b):       # each path names a key that really differs
            top = path.split(" ", 1)[0].split(".", 1)[0]
            assert top in a or top in b


@settings(max_examples=40, deadline=None)
@given(st.dictionaries(st.text(max_size=4), json_values, max_size=6))  # any keys here
def test_digest_ignores_key_order(d):
    assert digest(d) == digest(dict(reversed(list(d.items()))))


def test_field_changes_name_criteria_by_id_and_nested_fields():
    old = {"statement": "s", "criteria": [{"id": "a", "threshold": "1 s"},
                                          {"id": "b", "threshold": "2 s"}],
           "sensors": {"gyro": {"arw_deg_per_sqrt_h": 0.002}}}
    new = {"statement": "s", "criteria": [{"id": "b", "threshold": "3 s"},
                                          {"id": "a", "threshold": "1 s"}],
           "sensors": {"gyro": {"arw_deg_per_sqrt_h": 0.003, "rate_hz": 300.0}}}
    assert field_changes(old, new) == ["criteria.b.threshold",
                                       "sensors.gyro.arw_deg_per_sqrt_h",
                                       "sensors.gyro.rate_hz added"]


def test_model_content_ignores_comments_quoting_and_order(tmp_path, superbit_path):
    from fgs_verify.spec import load_model

    text = superbit_path.read_text(encoding="utf-8")
    lines = text.splitlines()
    i = next(k for k, ln in enumerate(lines) if ln.startswith("schema_version:"))
    j = next(k for k, ln in enumerate(lines) if ln.startswith("name:"))
    lines[i], lines[j] = lines[j], lines[i]
    other = tmp_path / "m.yaml"
    other.write_text("# comment\n" + "\n".join(lines).replace("name: superbit",
                                                             'name: "superbit"') + "\n")
    a, b = load_model(superbit_path), load_model(other)
    assert digest(model_content(a)) == digest(model_content(b))
    changed = tmp_path / "n.yaml"
    changed.write_text(text.replace("arw_deg_per_sqrt_h: 0.002", "arw_deg_per_sqrt_h: 0.003"))
    c = load_model(changed)
    assert field_changes(model_content(a), model_content(c)) == [
        "sensors.gyro.arw_deg_per_sqrt_h"]
