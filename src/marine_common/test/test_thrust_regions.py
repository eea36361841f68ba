import math

import numpy as np
import pytest

from marine_common.thrust_regions import (
    PolygonRegion,
    RegionError,
    SegmentRegion,
    convex_hull,
    disk_vertices,
    nearest_piece,
    sector_vertices,
)
from marine_common.thruster_geometry import (
    configuration_matrix,
    direction_to_paper_angle,
    paper_angle_to_direction,
)
from marine_common.vessel import default_vessel_path, load_vessel


def test_paper_angle_convention():
    # Section 4.2: 0 deg toward the stern, counter-clockwise seen from above (z down).
    np.testing.assert_allclose(paper_angle_to_direction(0.0), [-1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(paper_angle_to_direction(90.0), [0.0, 1.0], atol=1e-15)  # starboard
    np.testing.assert_allclose(paper_angle_to_direction(180.0), [1.0, 0.0], atol=1e-15)  # ahead
    np.testing.assert_allclose(paper_angle_to_direction(270.0), [0.0, -1.0], atol=1e-15)  # port
    for a in (0.0, 35.0, 90.0, 145.0, 180.0, 251.0, 359.0):
        assert direction_to_paper_angle(*paper_angle_to_direction(a)) == pytest.approx(a, abs=1e-9)


def test_configuration_matrix_columns():
    b = configuration_matrix(np.array([[1.14, 0.0], [-0.54, 0.075]]))
    # Unit u_x of a thruster at (Lx, Ly): X = 1, Y = 0, N = -Ly; unit u_y: X = 0, Y = 1, N = Lx (eq. 30).
    np.testing.assert_allclose(b[:, 0], [1.0, 0.0, 0.0])
    np.testing.assert_allclose(b[:, 1], [0.0, 1.0, 1.14])
    np.testing.assert_allclose(b[:, 2], [1.0, 0.0, -0.075])
    np.testing.assert_allclose(b[:, 3], [0.0, 1.0, -0.54])


def test_segment_is_eq32():
    seg = SegmentRegion("fixed", 90.0, -6.62, 6.76)
    a, b = seg.inequalities()
    np.testing.assert_allclose(a, [[1, 0], [-1, 0], [0, 1], [0, -1]], atol=1e-15)
    np.testing.assert_allclose(b, [0, 0, 6.76, 6.62])
    assert seg.violation(np.array([0.0, 5.0])) == 0.0
    assert seg.violation(np.array([0.0, 7.76])) == pytest.approx(1.0)
    assert seg.violation(np.array([0.5, 0.0])) == pytest.approx(0.5)
    np.testing.assert_allclose(seg.project(np.array([3.0, -9.0])), [0.0, -6.62])
    assert seg.thrust(np.array([0.0, -2.0])) == pytest.approx(-2.0)
    with pytest.raises(RegionError, match="not ordered"):
        SegmentRegion("bad", 0.0, 1.0, -1.0)


def test_polygon_is_eq35_ccw_half_planes():
    square = PolygonRegion("sq", np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]))
    a, b = square.inequalities()
    # Edge (0,0)->(1,0): a1 = y2 - y1 = 0, a2 = x1 - x2 = -1, b = 0: -u_y <= 0.
    np.testing.assert_allclose(a[0], [0.0, -1.0])
    assert b[0] == pytest.approx(0.0)
    assert square.contains(np.array([0.5, 0.5]))
    assert not square.contains(np.array([1.5, 0.5]))
    np.testing.assert_allclose(square.project(np.array([2.0, 2.0])), [1.0, 1.0])
    assert square.violation(np.array([1.5, 0.5])) == pytest.approx(0.5)
    assert square.constraint_violation(np.array([1.5, 0.5])) == pytest.approx(0.5)


@pytest.mark.parametrize(
    "vertices, message",
    [
        ([[0, 0], [0, 1], [1, 1], [1, 0]], "counter-clockwise"),
        ([[0, 0], [2, 0], [1, 0.2], [2, 2], [0, 2]], "not convex"),
        ([[0, 0], [1, 0]], "N >= 3"),
        ([[0, 0], [1, 0], [1, 0], [0, 1]], "repeated"),
        ([[0, 0], [1, float("nan")], [0, 1]], "non-finite"),
    ],
)
def test_polygon_refuses_bad_vertices(vertices, message):
    with pytest.raises(RegionError, match=message):
        PolygonRegion("bad", np.array(vertices, dtype=float))


def test_sector_error_is_stated_and_met():
    vertices, error = sector_vertices(180.0, 35.0, 8.0, 0.05)
    region = PolygonRegion("forward", vertices, error)
    assert error <= 0.05
    # Every direction in the sector: the polygon reaches within `error` of the arc and never beyond it.
    for theta in np.radians(np.linspace(-35.0, 35.0, 141)):
        d = np.array([math.cos(theta), math.sin(theta)])
        lo, hi = 0.0, 9.0
        for _ in range(50):  # bisection for the polygon's reach in direction d
            lo, hi = ((lo + hi) / 2, hi) if region.contains((lo + hi) / 2 * d, 1e-12) else (lo, (lo + hi) / 2)
        reach = lo
        assert 8.0 - error - 1e-3 <= reach <= 8.0 + 1e-9
    assert not region.contains(np.array([-0.1, 0.0]))  # no astern force in forward mode
    with pytest.raises(RegionError):
        sector_vertices(180.0, 120.0, 8.0, 0.05)  # would not be convex


def test_disk_and_nearest_piece():
    vertices, error = disk_vertices(5.0, 0.01)
    disk = PolygonRegion("azimuth", vertices, error)
    assert disk.contains(np.array([4.9, 0.0])) and not disk.contains(np.array([5.1, 0.0]))
    pieces = (
        PolygonRegion("forward", *sector_vertices(180.0, 35.0, 8.0, 0.05)),
        SegmentRegion("reverse", 0.0, 0.0, 5.5),
    )
    index, point, dist = nearest_piece(pieces, np.array([-3.0, 0.1]))
    assert index == 1 and dist == pytest.approx(0.1)
    np.testing.assert_allclose(point, [-3.0, 0.0], atol=1e-12)


def test_sector_vertices_by_hand():
    # 70 deg of arc, R = 8 N, max error 0.05 N: a chord may span at most 2 acos(1 - 0.05 / 8) =
    # 12.82 deg, so ceil(70 / 12.82) = 6 chords of 11.667 deg; error 8 (1 - cos(5.833 deg)) = 0.0414 N.
    vertices, error = sector_vertices(180.0, 35.0, 8.0, 0.05)
    assert vertices.shape == (8, 2)  # the apex and 7 arc points
    np.testing.assert_array_equal(vertices[0], [0.0, 0.0])
    thetas = np.degrees(np.arctan2(vertices[1:, 1], vertices[1:, 0]))
    np.testing.assert_allclose(thetas, np.linspace(-35.0, 35.0, 7), atol=1e-12)  # ahead is +x, counter-clockwise
    np.testing.assert_allclose(np.hypot(vertices[1:, 0], vertices[1:, 1]), 8.0, rtol=1e-15)
    assert error == pytest.approx(8.0 * (1.0 - math.cos(math.radians(70.0 / 12.0))), rel=1e-12)
    # Around "starboard" (90 deg) the arc is centred on +y (body FRD); one chord for a narrow sector.
    side, side_error = sector_vertices(90.0, 5.0, 2.0, 0.5)
    assert side.shape == (3, 2) and side[1:, 1].min() > 1.99
    assert side_error == pytest.approx(2.0 * (1.0 - math.cos(math.radians(5.0))), rel=1e-12)


@pytest.mark.parametrize(
    "args, message",
    [
        ((180.0, 0.0, 8.0, 0.05), "half width"),
        ((180.0, 91.0, 8.0, 0.05), "half width"),
        ((180.0, 35.0, 0.0, 0.05), "positive"),
        ((180.0, 35.0, 8.0, 0.0), "positive"),
        ((180.0, 35.0, 8.0, 8.0), "smaller than the radius"),
        ((float("nan"), 35.0, 8.0, 0.05), "non-finite"),
    ],
)
def test_sector_refuses_bad_input(args, message):
    with pytest.raises(RegionError, match=message):
        sector_vertices(*args)


def test_disk_vertices_by_hand():
    # R = 5, max error 0.01: a side may span 2 acos(1 - 0.002) = 7.248 deg, so ceil(360 / 7.248) = 50 sides.
    vertices, error = disk_vertices(5.0, 0.01)
    assert vertices.shape == (50, 2)
    np.testing.assert_allclose(vertices[0], [5.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(np.hypot(vertices[:, 0], vertices[:, 1]), 5.0, rtol=1e-15)
    assert error == pytest.approx(5.0 * (1.0 - math.cos(math.pi / 50)), rel=1e-12) and error <= 0.01
    assert disk_vertices(1.0, 0.9)[0].shape == (3, 2)  # never fewer than a triangle
    for bad in ((0.0, 0.01), (5.0, 0.0), (5.0, 5.0), (float("inf"), 0.01)):
        with pytest.raises(RegionError):
            disk_vertices(*bad)


def test_segment_off_the_axes():
    # A 45 deg axis (paper convention: astern-starboard), so that both direction components matter.
    seg = SegmentRegion("diagonal", 45.0, -1.0, 2.0)
    d = seg.direction
    np.testing.assert_allclose(d, [-math.sqrt(0.5), math.sqrt(0.5)], atol=1e-15)
    off = np.array([0.3, 0.5])  # 0.5657 N off the line, thrust along it 0.1414 N
    assert seg.thrust(off) == pytest.approx(0.2 * math.sqrt(0.5))
    assert seg.violation(off) == pytest.approx(0.8 * math.sqrt(0.5))
    beyond = 3.0 * d + np.array([0.1, 0.1])  # 1 N beyond t_max, 0.1414 N off the line
    assert seg.violation(beyond) == pytest.approx(math.hypot(1.0, 0.1 * math.sqrt(2)))
    np.testing.assert_allclose(seg.project(beyond), 2.0 * d, atol=1e-12)
    assert SegmentRegion("point", 0.0, 0.0, 0.0).violation(np.zeros(2)) == 0.0  # t_min == t_max is a point


@pytest.mark.parametrize(
    "args, message",
    [
        ((float("nan"), 0.0, 1.0), "non-finite"),
        ((0.0, float("-inf"), 1.0), "non-finite"),
        ((0.0, 0.0, float("inf")), "non-finite"),
        ((0.0, 2.0, 1.0), "not ordered"),
    ],
)
def test_segment_refuses_bad_input(args, message):
    with pytest.raises(RegionError, match=f"segment 'bad'.*{message}|{message}"):
        SegmentRegion("bad", *args)


def test_polygon_shape_checks_name_the_polygon():
    for vertices in ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [0.0, 1.0, 2.0]):
        with pytest.raises(RegionError, match="polygon 'bad'"):
            PolygonRegion("bad", np.array(vertices, dtype=float))
    # The rows are the paper's eq. (35) from consecutive vertices, scaled to unit normals.
    tri = PolygonRegion("tri", np.array([[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]]))
    a, b = tri.inequalities()
    np.testing.assert_allclose(a, [[0.0, -1.0], [math.sqrt(0.5), math.sqrt(0.5)], [-1.0, 0.0]], atol=1e-15)
    np.testing.assert_allclose(b, [0.0, math.sqrt(2.0), 0.0], atol=1e-15)
    np.testing.assert_allclose(tri.project(np.array([2.0, 2.0])), [1.0, 1.0])  # onto the hypotenuse
    np.testing.assert_allclose(tri.project(np.array([-1.0, -1.0])), [0.0, 0.0])  # onto a vertex


def test_nearest_pieces_of_small_regions_and_of_a_failed_thruster_match_nearest_piece():
    # Edges shorter than 1 N and a piece that is one point (a failed thruster: the origin) are
    # projected onto as any other: the stacked projection gives what nearest_piece gives one by one.
    from marine_common.thrust_regions import NearestPieces, PolygonRegion, SegmentRegion, nearest_piece

    small = (
        PolygonRegion("square", np.array([[0.0, 0.0], [0.3, 0.0], [0.3, 0.3], [0.0, 0.3]])),
        SegmentRegion("short", 90.0, -0.2, 0.4),
    )
    point = (SegmentRegion("failed", 0.0, 0.0, 0.0),)
    unions = [small, point]
    nearest = NearestPieces(unions)
    for u in np.random.default_rng(3).normal(0.0, 1.0, size=(300, 2, 2)):
        pieces, points, distances = nearest(u)
        for i, regions in enumerate(unions):
            piece, expected, distance = nearest_piece(regions, u[i])
            np.testing.assert_allclose(points[i], expected, atol=1e-12)
            assert distances[i] == pytest.approx(distance, abs=1e-12)
            assert regions[pieces[i]].violation(u[i]) == pytest.approx(distance, abs=1e-12)
        assert points[1].tolist() == [0.0, 0.0]


CYBERSHIP = load_vessel(default_vessel_path())


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda: SegmentRegion("s", math.nan, 0.0, 1.0), r"^segment 's': non-finite value nan$"),
        (
            lambda: PolygonRegion("p", np.array([[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]])),
            r"^polygon 'p': vertices are not counter-clockwise \(signed area -1\)$",
        ),
        (
            lambda: PolygonRegion("p", np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])),
            r"^polygon 'p': vertices are not counter-clockwise \(signed area 0\)$",
        ),
        (
            # a dent at vertex 2, small (a cross product of -0.02): no tolerance lets it through
            lambda: PolygonRegion("p", 0.1 * np.array([[0.0, 0.0], [2.0, 0.0], [1.0, 0.5], [2.0, 2.0], [0.0, 2.0]])),
            r"^polygon 'p': not convex \(a reflex vertex at index 2\)$",
        ),
        (
            lambda: PolygonRegion("p", np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]])),
            r"^polygon 'p': repeated consecutive vertex$",
        ),
        (lambda: sector_vertices(math.nan, 35.0, 8.0, 0.1), r"^sector: non-finite value nan$"),
        (lambda: sector_vertices(0.0, math.inf, 8.0, 0.1), r"^sector: non-finite value inf$"),
        (lambda: sector_vertices(0.0, 35.0, math.nan, 0.1), r"^sector: non-finite value nan$"),
        (lambda: sector_vertices(0.0, 35.0, 8.0, math.nan), r"^sector: non-finite value nan$"),
        (lambda: sector_vertices(0.0, 0.0, 8.0, 0.1), r"^sector: half width must be in \(0, 90\] deg, got 0\.0$"),
        (lambda: sector_vertices(0.0, 90.5, 8.0, 0.1), r"^sector: half width must be in \(0, 90\] deg, got 90\.5$"),
        (lambda: sector_vertices(0.0, 35.0, 0.0, 0.1), r"^sector: radius and max error must be positive$"),
        (lambda: sector_vertices(0.0, 35.0, 8.0, 8.0), r"^sector: max error must be smaller than the radius$"),
        (lambda: disk_vertices(math.nan, 0.1), r"^disk: non-finite value nan$"),
        (lambda: disk_vertices(1.0, math.nan), r"^disk: non-finite value nan$"),
        (lambda: disk_vertices(1.0, 2.0), r"^disk: need radius > 0 and 0 < max error < radius$"),
    ],
)
def test_a_bad_region_says_what_is_wrong(make, message):
    with pytest.raises(RegionError, match=message):
        make()


def test_regions_at_the_edges_of_what_is_allowed_are_accepted():
    # a vertex on an edge (a cross product of 0), a polygon of small area, a half width of 90 deg,
    # radii under 1 N; vertices given as lists come out as float arrays
    square = PolygonRegion("p", [[0, 0], [0.1, 0], [0.2, 0], [0.2, 0.2], [0, 0.2]])
    assert isinstance(square.vertices, np.ndarray) and square.vertices.dtype == float
    assert square.contains(np.array([0.1, 0.1]))
    vertices, error = sector_vertices(0.0, 90.0, 0.5, 0.01)
    assert error <= 0.01 and np.allclose(np.hypot(*vertices[1:].T), 0.5)
    assert len(sector_vertices(0.0, 0.5, 8.0, 0.1)[0]) == 3  # a half width under 1 deg: one chord
    assert len(disk_vertices(0.5, 0.01)[0]) >= 3


def test_the_hull_of_pieces_on_one_axis_is_the_segment_they_span():
    tunnel = CYBERSHIP.thrusters[0].regions[0]
    reverse = SegmentRegion("reverse", tunnel.axis_angle_deg, -3.0, 0.0)
    line = convex_hull((tunnel, reverse))
    assert (line.planar, line.mode) == (False, "hull")
    np.testing.assert_allclose(line.direction, tunnel.direction, atol=1e-12)
    assert (line.t_min, line.t_max) == pytest.approx((min(tunnel.t_min, -3.0), tunnel.t_max))
    forward, back = CYBERSHIP.thrusters[1].regions
    assert convex_hull((forward, back)).mode == "hull"


def test_a_pair_in_two_pieces_belongs_to_the_first():
    # The origin is in a propeller's forward sector and in its reverse segment: the first piece.
    forward, reverse = CYBERSHIP.thrusters[1].regions
    piece, point, distance = nearest_piece((forward, reverse), np.zeros(2))
    assert (piece, point.tolist(), distance) == (0, [0.0, 0.0], 0.0)


def test_piece_residuals_are_each_pieces_largest_half_plane_residual():
    from marine_common.thrust_regions import NearestPieces

    vessel = load_vessel(default_vessel_path())
    unions = [t.regions for t in vessel.thrusters]
    nearest = NearestPieces(unions)
    rng = np.random.default_rng(3)
    for _ in range(200):
        u = rng.uniform(-3.0, 3.0, size=(len(unions), 2))
        got = nearest.piece_residuals(u)
        want = []
        for i, regions in enumerate(unions):
            for region in regions:
                a, b = region.inequalities()
                want.append(float(np.max(a @ u[i] - b)))
        assert len(got) == len(want) == sum(len(p) for p in nearest.pieces_of)
        np.testing.assert_allclose(got, want, rtol=0.0, atol=1e-12)
        # each thruster's entries are its own pieces, in order
        for i, own in enumerate(nearest.pieces_of):
            inside = [k for k, g in enumerate(own) if got[g] <= 1e-9]
            assert inside == [k for k, r in enumerate(unions[i]) if r.violation(u[i]) <= 1e-9]


def test_a_max_error_equal_to_an_n_gons_error_gives_that_n_gon():
    # Asked for exactly the error that k chords (or sides) leave, the sampling gives k, not k + 1: the
    # quotient span / max chord angle is k up to rounding, which may land just above k.
    above = 0
    for k in range(1, 40):
        error_k = 8.0 * (1.0 - math.cos(math.radians(70.0) / (2 * k)))
        vertices, error = sector_vertices(180.0, 35.0, 8.0, error_k)
        assert vertices.shape == (k + 2, 2), k  # the apex and k + 1 arc points
        assert error == pytest.approx(error_k, rel=1e-12)
        above += math.radians(70.0) / (2.0 * math.acos(1.0 - error_k / 8.0)) > k
    for n in range(3, 60):
        error_n = 5.0 * (1.0 - math.cos(math.pi / n))
        assert disk_vertices(5.0, error_n)[0].shape == (n, 2), n
    assert above > 0  # the rounding this guards against does occur among these
