"""Frame drawing nodes of the reduced structure: `Foundation.polylines` from `reduce_structure`."""


import numpy as np
import pytest

from simmount.structure import load_structure, reduce_structure
from simmount.structure.eigen import lowest_modes
from tests.test_structure_model import ATTACH, RESPONSE, STRUCTURE

NAMED = (*ATTACH, *RESPONSE)


@pytest.fixture(scope="module")
def fe():
    return load_structure(STRUCTURE, ATTACH, RESPONSE)


@pytest.fixture(scope="module", params=["none", "residual"])
def fnd(fe, request):
    return reduce_structure(fe, 24, request.param)


def test_named_points_first_and_unchanged(fe, fnd):
    assert fnd.point_names[: len(NAMED)] == NAMED
    np.testing.assert_array_equal(fnd.points[: len(ATTACH)], np.array(list(ATTACH.values())))
    np.testing.assert_array_equal(fnd.points[len(ATTACH)], RESPONSE["passenger_centre"])
    assert len(set(fnd.point_names)) == len(fnd.point_names)
    # no named point is on a drawn line: the core looks them up by name only
    drawn = np.concatenate(fnd.polylines)
    assert drawn.min() >= len(NAMED) and drawn.max() < len(fnd.point_names)
    assert all(n.startswith("frame/") for n in fnd.point_names[len(NAMED) :])
    assert set(drawn) == set(range(len(NAMED), len(fnd.point_names)))  # every drawing node on a line


def test_attach_shapes_are_the_fe_modes(fe):
    """Independent of `point_ops`: the first 24 modes from `lowest_modes`, read at
    the attach DOFs. Tolerance: eigenvectors are unique up to sign; the same solver
    on the same matrices gives them to round-off (1e-9 of a unit-mass shape ~ 1e-2)."""
    _, phi = lowest_modes(fe.k, fe.m, 24)
    fnd = reduce_structure(fe, 24)
    for i, d in enumerate(fe.attach_dofs):
        ref = phi[d]  # (3, 24)
        got = fnd.phi[i]
        sign = np.sign(np.sum(ref * got, axis=0))
        np.testing.assert_allclose(got * sign, ref, atol=1e-9)


def test_polylines_follow_the_frame(fe, fnd):
    names = fnd.point_names
    h = fe.params.frame.rail_half_spacing
    # a cross-member starts and ends on rail nodes (shared, named by the rail): its inner nodes say what it is
    rails = [p for p in fnd.polylines if names[p[1]].startswith("frame/rail_")]
    cross = [p for p in fnd.polylines if names[p[1]].startswith("frame/cross_")]
    assert len(rails) == 2 and len(cross) == len(fe.params.frame.cross_members)
    for p in rails:
        x = fnd.points[p, 0]
        assert np.all(np.diff(x) < 0)  # front (+x) to rear, strictly along the rail
        assert np.ptp(fnd.points[p, 1]) == 0 and abs(fnd.points[p[0], 1]) == pytest.approx(h)
        assert x[0] == pytest.approx(fe.params.frame.x_front) and x[-1] == pytest.approx(
            fe.params.frame.x_rear
        )
    rail_nodes = set(np.concatenate(rails))
    for p in cross:
        y = fnd.points[p, 1]
        assert np.all(np.diff(y) < 0)  # left (+y) to right
        assert np.ptp(fnd.points[p, 0]) == 0
        assert p[0] in rail_nodes and p[-1] in rail_nodes  # joined to both rails, no duplicate nodes


def test_drawing_shapes_are_node_translations(fe, fnd):
    """Each drawing point's shape is the FE node's translation DOFs of the reduced
    basis; the node is found by its coordinates (not the module's bookkeeping).
    The shapes are copied, so the match is exact."""
    from simmount.structure.reduction import residual_modes

    n = fnd.n_modes
    if n == 24:
        _, psi = lowest_modes(fe.k, fe.m, 24)
    else:
        _, psi = residual_modes(fe, lowest_modes(fe.k, fe.m, 24)[1])
    for i in range(len(NAMED), len(fnd.point_names)):
        j = int(np.argmin(np.linalg.norm(fe.nodes - fnd.points[i], axis=1)))
        ref = psi[6 * j + np.arange(3)]
        sign = np.sign(np.sum(ref * fnd.phi[i], axis=0))
        sign[sign == 0] = 1
        # same solver, same matrices: round-off only (sign of each eigenvector free)
        np.testing.assert_allclose(fnd.phi[i] * sign, ref, atol=1e-9)
    # frame nodes of rails and cross-members, counted from the element table
    frame_el = fe.elements[fe.element_group != "bracket"]
    assert len(fnd.point_names) - len(NAMED) == np.unique(frame_el).size


def test_truncated_and_retuned_keep_polylines(fnd):
    assert fnd.truncated(5).polylines is fnd.polylines
    assert fnd.with_frequency(0, 3.0).polylines is fnd.polylines
