"""Properties of the REFLECTION step: unit length, equal angles, 2-delta beam turn, errors."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fgs_verify.errors import OpticsGeometryError
from fgs_verify.optics.reflection import intersect_plane, reflect, surface_rotation

angle = st.floats(min_value=-1.2, max_value=1.2, allow_nan=False)
small = st.floats(min_value=-0.01, max_value=0.01, allow_nan=False)
coord = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False)


def _angle_between(u, v) -> float:
    """Angle between two unit vectors, accurate for tiny angles (atan2 form)."""
    return float(np.arctan2(np.linalg.norm(np.cross(u, v)), u @ v))


def _unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


@st.composite
def incoming(draw):
    """A ray direction that meets the mirror (not grazing) and a start point above it."""
    d = np.array([draw(coord), draw(coord), -1.0])
    return _unit(d)


@settings(max_examples=200, deadline=None)
@given(angle, angle, angle, angle, incoming())
def test_reflected_direction_is_unit_and_angles_equal(theta, phi, alpha, beta, ri):
    n = surface_rotation(theta, phi, alpha, beta) @ np.array([0.0, 0.0, 1.0])
    if abs(ri @ n) < 1e-3:
        return  # grazing incidence is tested separately
    start = -3.0 * ri  # a point on the ray, 3 m before the origin where the mirror sits
    out = reflect(theta, phi, alpha, beta, np.zeros(3), start, 5.0 * ri)  # non-unit input
    assert np.linalg.norm(out.direction) == pytest.approx(1.0, abs=1e-12)
    # angle of incidence equals angle of reflection about the normal
    assert abs(out.direction @ out.normal) == pytest.approx(abs(ri @ out.normal), abs=1e-12)
    # incident ray, normal and reflected ray are coplanar: their scalar triple product (the
    # determinant of the three columns) is zero; written as a triple product because LAPACK's
    # LU of det() divides by zero on the subnormal tilts hypothesis draws (a RuntimeWarning)
    assert ri @ np.cross(out.normal, out.direction) == pytest.approx(0.0, abs=1e-12)
    # the intersection point lies on the mirror plane through the origin
    assert out.point_m @ out.normal == pytest.approx(0.0, abs=1e-12)


@settings(max_examples=200, deadline=None)
@given(st.floats(min_value=0.1, max_value=1.3), small)
def test_tilt_normal_to_plane_of_incidence_turns_beam_by_two_delta(alpha, delta):
    """Plane of incidence is y-z (ray along -z, mirror mounted about x): tilt about x by delta."""
    ri = np.array([0.0, 0.0, -1.0])
    p0 = np.zeros(3)
    r0 = reflect(0.0, 0.0, alpha, 0.0, p0, np.array([0.0, 0.0, 1.0]), ri).direction
    r1 = reflect(delta, 0.0, alpha, 0.0, p0, np.array([0.0, 0.0, 1.0]), ri).direction
    turned = _angle_between(r0, r1)
    assert turned == pytest.approx(2.0 * abs(delta), rel=1e-6, abs=1e-12)


@settings(max_examples=100, deadline=None)
@given(st.floats(min_value=0.1, max_value=1.3), small)
def test_tilt_about_in_plane_axis_turns_beam_by_two_delta_cos_i(alpha, delta):
    """Small-rotation sensitivity (Redding-Breckenridge): |δr| = 2δ·cos(i) for the local-y tilt."""
    ri = np.array([0.0, 0.0, -1.0])
    r0 = reflect(0.0, 0.0, alpha, 0.0, np.zeros(3), np.array([0.0, 0.0, 1.0]), ri).direction
    r1 = reflect(0.0, delta, alpha, 0.0, np.zeros(3), np.array([0.0, 0.0, 1.0]), ri).direction
    turned = _angle_between(r0, r1)
    assert turned == pytest.approx(2.0 * abs(delta) * np.cos(alpha), rel=1e-4, abs=1e-12)


def test_ray_parallel_to_surface_is_an_error():
    # normal = z; a ray along x never meets the plane z = 0
    with pytest.raises(OpticsGeometryError, match="parallel"):
        reflect(0.0, 0.0, 0.0, 0.0, np.zeros(3), np.array([0.0, 0.0, 1.0]),
                np.array([1.0, 0.0, 0.0]))


def test_surface_behind_the_ray_is_missed():
    with pytest.raises(OpticsGeometryError, match="misses"):
        intersect_plane(np.zeros(3), np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, 1.0]),
                        np.array([0.0, 0.0, 1.0]), "fsc")


def test_zero_direction_is_an_error():
    with pytest.raises(OpticsGeometryError, match="zero"):
        reflect(0.0, 0.0, 0.0, 0.0, np.zeros(3), np.array([0.0, 0.0, 1.0]), np.zeros(3))
