"""The disturbance scenario set (issue 22): amplitude scale, extra lines, transients.

Oracles: an inactive entry gives the same bits and the same run-key content as no entry;
an extra line's variance and PSD against the closed form of a second-order resonance; the
kick's and the gust's energy and peak against their closed forms; the uncertainty entries
resolve and change the run content only when they make something active; bad values are
located errors.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from fgs_verify.campaign.fingerprint import digest, model_simulation_content
from fgs_verify.disturbance.jitter import generate_jitter, jitter_model
from fgs_verify.disturbance.transients import (gust_energy, kick_energy, kick_peak,
                                               transient_source)
from fgs_verify.errors import SpecError
from fgs_verify.spec.disturbance import DisturbanceSpec
from fgs_verify.spec.loader import load_model
from fgs_verify.spec.overrides import parse_set

ROOT = Path(__file__).resolve().parents[1]
GIGABIT = ROOT / "models" / "gigabit.yaml"
RATE = 100.0


@pytest.fixture(scope="module")
def model():
    return load_model(GIGABIT)


@pytest.fixture(scope="module")
def base(model) -> dict:
    """gigabit's disturbance without any varied-disturbance entry (the pre-issue-22 form)."""
    data = model.spec.disturbance.model_dump()
    for k in ("amplitude_scale", "extra_lines", "transients"):
        data.pop(k)
    return data


def _spec(base: dict, **extra) -> DisturbanceSpec:
    return DisturbanceSpec.model_validate({**base, **extra})


def _gen(spec, *, seed=7, duration_s=300.0, elevation_deg=None):
    return generate_jitter(spec, duration_s=duration_s, rate_hz=RATE,
                           elevation_deg=elevation_deg, rng=np.random.default_rng(seed))


def _same_bits(a, b) -> bool:
    return all(np.array_equal(getattr(a, k), getattr(b, k)) for k in
               ("focal_plane_arcsec", "rate_arcsec_per_s", "field_rotation_arcsec",
                "gondola_arcsec"))


@pytest.mark.parametrize("normalisation", ["expected", "exact"])
def test_inactive_entries_give_the_same_bits_as_none(model, base, normalisation):
    plain = _spec(base, rms_normalisation=normalisation)
    shipped = _spec(model.spec.disturbance.model_dump(), rms_normalisation=normalisation)
    assert shipped.extra_lines and shipped.transients          # present, at amplitude 0
    assert _same_bits(_gen(plain), _gen(shipped))
    assert _same_bits(_gen(plain, elevation_deg=20.0), _gen(shipped, elevation_deg=20.0))
    # ... and the same content in the JSON form (content digests, run keys)
    assert plain.model_dump(mode="json") == shipped.model_dump(mode="json")
    assert shipped.model_dump()["extra_lines"][0]["rms_arcsec"]["yaw"] == 0.0   # Python form


def test_the_shipped_model_has_the_run_content_of_the_model_without_the_entries(model, base):
    doc = model.document.data
    stripped = {**doc, "disturbance": {k: v for k, v in doc["disturbance"].items()
                                       if k not in ("amplitude_scale", "extra_lines",
                                                    "transients")}}
    from fgs_verify.spec.model import ModelSpec

    ref = ModelSpec.model_validate(stripped)
    assert digest(model_simulation_content(model)) == digest(model_simulation_content(ref))


def test_every_disturbance_uncertainty_resolves_and_activates_only_when_nonzero(model):
    from fgs_verify.spec.uncertainty import value_at_path

    entries = [p for p in model.spec.uncertainty.parameters if p.path.startswith("disturbance.")]
    paths = {p.path for p in entries}
    assert {"disturbance.amplitude_scale", "disturbance.lines.0.frequency_hz",
            "disturbance.lines.0.quality_factor", "disturbance.extra_lines.0.rms_arcsec.yaw",
            "disturbance.extra_lines.0.frequency_hz", "disturbance.transients.0.start_s",
            "disturbance.transients.0.amplitude_arcsec.yaw",
            "disturbance.transients.1.duration_s"} <= paths
    assert all(p.source for p in entries)
    nominal = digest(model_simulation_content(model))
    on = load_model(GIGABIT, overrides=[parse_set("disturbance.extra_lines.0.rms_arcsec.yaw=0.1")])
    assert digest(model_simulation_content(on)) != nominal
    off = load_model(GIGABIT, overrides=[parse_set("disturbance.transients.1.start_s=200")])
    assert digest(model_simulation_content(off)) == nominal   # amplitude 0: still inactive
    dump = model.spec.model_dump()
    for u in (0.001, 0.999):                 # both ends of every range: a valid model
        ovs = [parse_set(f"{p.path}={p.value_at(u, value_at_path(dump, p.key_path))!r}")
               for p in entries]
        varied = load_model(GIGABIT, overrides=ovs).spec.disturbance
        assert varied.extra_lines[0].active and all(t.active for t in varied.transients)


def test_an_extra_line_has_the_variance_and_psd_of_a_second_order_resonance(base):
    from scipy.signal import welch

    f0, q, rms = 1.0, 5.0, 0.3
    spec = _spec(base, extra_lines=[{"name": "extra", "frequency_hz": f0, "quality_factor": q,
                                     "rms_arcsec": {"pitch": rms}}])
    # the same seed without the line: the calibrated part is the same draws, so the
    # difference is the line alone (drawn after every calibrated component)
    d = (_gen(spec, duration_s=10_000.0).gondola_arcsec
         - _gen(_spec(base), duration_s=10_000.0).gondola_arcsec)
    assert np.max(np.abs(d[:, [0, 2]])) < 1e-12                 # pitch only
    line = d[:, 1]
    # stationary from sample 0: E[mean x^2] = rms^2, relative sd sqrt(tau_c / T) = 1.3 %
    # (tau_c = Q / (pi f0) = 1.6 s, T = 10^4 s)
    assert np.mean(line ** 2) == pytest.approx(rms ** 2, rel=0.06)
    f, s = welch(line, fs=RATE, nperseg=int(100 * RATE))
    # continuous band-pass |H|^2 = 1 / (1 + Q^2 (f/f0 - f0/f)^2), noise bandwidth pi f0 / (2Q)
    h2 = 1.0 / (1.0 + q ** 2 * (f[1:] / f0 - f0 / f[1:]) ** 2)
    closed = np.concatenate([[0.0], rms ** 2 * h2 / (math.pi * f0 / (2.0 * q))])
    smooth = np.convolve(s, np.ones(11) / 11, mode="same")   # +-0.05 Hz, half the -3 dB width
    assert abs(f[np.argmax(smooth)] - f0) <= 0.02
    for fr in (f0, f0 * (1 + 0.5 / q), f0 * (1 - 0.5 / q)):    # peak and -3 dB points
        i = int(np.argmin(np.abs(f - fr)))
        band = slice(i - 2, i + 3)
        assert np.mean(s[band]) == pytest.approx(np.mean(closed[band]), rel=0.15)


def test_the_kick_and_the_gust_match_their_closed_forms(base):
    line = next(ln for ln in base["lines"] if ln["name"] == "pendulation")
    f, q = line["frequency_hz"], line["quality_factor"]
    tau = q / (math.pi * f)
    kick = _spec(base, transients=[{"kind": "pendulation_kick", "name": "k",
                                    "line": "pendulation", "start_s": 40.0,
                                    "amplitude_arcsec": {"yaw": 0.8}}])
    gust = _spec(base, transients=[{"kind": "gust", "name": "g", "start_s": 50.0,
                                    "duration_s": 6.0, "amplitude_arcsec": {"pitch": 0.5}}])
    ref = _gen(_spec(base), duration_s=600.0)
    dk = _gen(kick, duration_s=600.0).gondola_arcsec - ref.gondola_arcsec
    dt = 1.0 / RATE
    assert np.sum(dk[:, 0] ** 2) * dt == pytest.approx(kick_energy(0.8, f, tau), rel=1e-3)
    u_peak, peak = kick_peak(0.8, f, tau)
    i = int(np.argmax(dk[:, 0]))
    assert dk[i, 0] == pytest.approx(peak, rel=1e-3)
    assert i * dt - 40.0 == pytest.approx(u_peak, abs=dt)
    # nothing before the kick (the not-a-knot spline's reach decays ~4x per base sample)
    assert np.max(np.abs(dk[: int(35.0 * RATE), 0])) < 1e-12
    dg = _gen(gust, duration_s=600.0).gondola_arcsec - ref.gondola_arcsec
    assert np.sum(dg[:, 1] ** 2) * dt == pytest.approx(gust_energy(0.5, 6.0), rel=1e-4)
    assert np.max(dg[:, 1]) == pytest.approx(0.5, rel=1e-6)
    assert np.argmax(dg[:, 1]) * dt == pytest.approx(53.0, abs=dt)
    # on the focal plane the elevation axis x is -pitch: the same energy
    fx = _gen(gust, duration_s=600.0).focal_plane_arcsec[:, 0] - ref.focal_plane_arcsec[:, 0]
    assert np.sum(fx ** 2) * dt == pytest.approx(gust_energy(0.5, 6.0), rel=1e-4)
    # an explicit decay_s replaces the line's Q
    fast = _spec(base, transients=[{"kind": "pendulation_kick", "name": "k", "line":
                                    "pendulation", "start_s": 0.0, "decay_s": 5.0,
                                    "amplitude_arcsec": {"yaw": 1.0}}])
    assert jitter_model(fast, RATE).transients[0][4] == 5.0
    assert jitter_model(kick, RATE).transients[0][4] == pytest.approx(tau)


def test_transient_shapes_are_zero_outside_their_support():
    t = np.linspace(0.0, 20.0, 2001)
    g = transient_source((("gust", 5.0, np.array([0.0, 2.0, 0.0]), None, None, 4.0),), t)
    assert np.all(g[(t < 5.0) | (t > 9.0)] == 0.0) and g[:, 1].max() == pytest.approx(2.0)
    k = transient_source((("pendulation_kick", 5.0, np.ones(3), 0.5, 3.0, None),), t)
    assert np.all(k[t < 5.0] == 0.0) and np.allclose(k[:, 0], k[:, 2])


def test_the_amplitude_scale_scales_the_calibrated_source(base):
    a, b = _gen(_spec(base)), _gen(_spec(base, amplitude_scale=2.0))
    np.testing.assert_allclose(b.focal_plane_arcsec, 2.0 * a.focal_plane_arcsec, rtol=1e-12,
                               atol=1e-15)
    exact = {"rms_normalisation": "exact"}
    c, d = _gen(_spec(base, **exact)), _gen(_spec(base, amplitude_scale=0.5, **exact))
    np.testing.assert_allclose(d.focal_plane_arcsec, 0.5 * c.focal_plane_arcsec, rtol=1e-12,
                               atol=1e-15)


def test_exact_normalisation_calibrates_the_model_spectrum_only(base):
    exact = {"rms_normalisation": "exact"}
    extra = [{"name": "extra", "frequency_hz": 2.0, "quality_factor": 5.0,
              "rms_arcsec": {"yaw": 0.2}}]
    a = _gen(_spec(base, **exact))
    b = _gen(_spec(base, extra_lines=extra, **exact))
    assert a.gains == b.gains                        # the added line is outside the calibration
    assert np.std(b.focal_plane_arcsec[:, 1]) > np.std(a.focal_plane_arcsec[:, 1])


WRITE_BAD = [
    ("      start_s: 150.0", "      start_s: -5.0",
     "disturbance.transients[1].start_s': must be within [0, 100000] s"),
    ("      line: pendulation", "      line: pendulum",
     "transient 'kick' kicks line 'pendulum', which is not in 'lines' (valid: pendulation"),
    ("      duration_s: 10.0", "      decay_s: 10.0", "a gust needs 'duration_s'"),
    ("  amplitude_scale: 1.0", "  amplitude_scale: -1.0",
     "disturbance.amplitude_scale': must be within [0, 100]"),
    ("      frequency_hz: 0.15", "      frequency_hz: 0.4108\n      quality_factor: 1.0e+4",
     "quality_factor"),
]


@pytest.mark.parametrize("old, new, message", WRITE_BAD)
def test_bad_values_are_located_errors(tmp_path, old, new, message):
    text = GIGABIT.read_text()
    assert old in text
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace(old, new, 1))
    with pytest.raises(SpecError) as err:
        load_model(bad)
    lines = [i.format() for i in err.value.issues]
    assert any(message in line and str(bad) in line for line in lines), lines
    assert all(":" in line.split(str(bad), 1)[1][:8] for line in lines if str(bad) in line)
