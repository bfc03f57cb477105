"""The chained LOS ray trace of the shipped SuperBIT layout against the paper's J."""

from __future__ import annotations

import numpy as np
import pytest

from fgs_verify.errors import OpticsGeometryError
from fgs_verify.optics.los import build_los_model
from fgs_verify.spec import load_model
from fgs_verify.units import ARCSEC_PER_RAD

PAPER_J_M_PER_RAD = np.diag([0.337915, 0.220074])  # paper, Eq. (linearised model)
PAPER_J_ARCSEC_PER_RAD = np.array([13141.0, 8558.0])  # paper, Table


@pytest.fixture(scope="module")
def superbit(superbit_path):
    return load_model(superbit_path).spec


def test_jacobian_reproduces_paper_values(superbit):
    jac = build_los_model(superbit.los).jacobian_m_per_rad()
    np.testing.assert_allclose(np.diag(jac), np.diag(PAPER_J_M_PER_RAD), rtol=0, atol=5e-7)
    assert np.max(np.abs(jac - np.diag(np.diag(jac)))) < 1e-8


def test_jacobian_arcsec_form_is_derived_from_plate_scale(superbit):
    los = build_los_model(superbit.los)
    np.testing.assert_allclose(los.jacobian_arcsec_per_rad(),
                               los.jacobian_m_per_rad() * 38888.5, rtol=1e-15)
    # the paper's Table value, within the rounding of its two printed forms (< 0.01 %)
    np.testing.assert_allclose(np.diag(los.jacobian_arcsec_per_rad()), PAPER_J_ARCSEC_PER_RAD,
                               rtol=1e-4)


def test_focal_length_reading_of_plate_scale(superbit):
    ps = superbit.los.plate_scale.model_copy(update={"reading": "focal_length"})
    los = build_los_model(superbit.los.model_copy(update={"plate_scale": ps}))
    assert los.plate_scale_arcsec_per_m == pytest.approx(ARCSEC_PER_RAD / 5.5)
    # 3.6 % below the paper-table reading (domain-notes §3.3)
    j = np.diag(los.jacobian_arcsec_per_rad())
    np.testing.assert_allclose(j, [12672.7, 8253.4], rtol=2e-5)


def test_jacobian_matches_small_rotation_closed_form(superbit):
    """J_x = 2L and J_y = 2L cos(i) for the calibrated layout (domain-notes §3.1-3.2)."""
    pts = [np.array(s.point_m) for s in superbit.los.surfaces]
    path_length = np.linalg.norm(pts[1] - pts[0]) + np.linalg.norm(pts[2] - pts[1])
    incidence = np.radians(superbit.los.surfaces[0].mount_deg.alpha)
    jac = build_los_model(superbit.los).jacobian_m_per_rad()
    assert jac[0, 0] == pytest.approx(2 * path_length, rel=1e-7)
    assert jac[1, 1] == pytest.approx(2 * path_length * np.cos(incidence), rel=1e-7)


def test_nonlinearity_is_small_and_quadratic(superbit):
    los = build_los_model(superbit.los)
    full = los.nonlinearity(2e-3)
    half = los.nonlinearity(1e-3)
    assert max(full.full_scale_fraction) < 5e-3  # < 0.5 % of full scale
    assert 0.1 < full.max_um < 5.0
    # the leading error term is second order in the angles: halving the range quarters it
    assert full.max_um / half.max_um == pytest.approx(4.0, rel=0.05)
    # brute-force check of the reported maximum at the reported grid point
    c = los.centroid_m(*full.at_rad)
    lin = los.jacobian_m_per_rad() @ np.array(full.at_rad)
    assert np.linalg.norm(c - lin) * 1e6 == pytest.approx(full.max_um, rel=1e-12)


def test_centroid_is_zero_at_rest_and_odd_to_first_order(superbit):
    los = build_los_model(superbit.los)
    np.testing.assert_allclose(los.centroid_m(0.0, 0.0), [0.0, 0.0], atol=1e-15)
    q = np.array([1e-6, -2e-6])
    np.testing.assert_allclose(los.centroid_m(*q), -los.centroid_m(*(-q)), rtol=1e-4)


def test_detector_that_is_missed_is_an_error(superbit):
    surfaces = list(superbit.los.surfaces)
    det = surfaces[-1]
    # move the detector behind the pick-off mirror along the outgoing ray
    behind = det.model_copy(update={"point_m": [-0.05, det.point_m[1], det.point_m[2]]})
    bad = superbit.los.model_copy(update={"surfaces": surfaces[:-1] + [behind]})
    with pytest.raises(OpticsGeometryError, match="misses fsc"):
        build_los_model(bad)
