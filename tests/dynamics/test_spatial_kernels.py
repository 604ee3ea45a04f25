"""The compiled stages of the 3-D step (dynamics/spatial_kernels.py,
spatial_collision_kernels.py) against the readable step they copy (dynamics/spatial_step.py,
spatial_collision.py): the same contact rows for random placements of every exact pair, the
same island LCP, and the same trajectories to 1e-12 on a stack of cubes, the shipped mug
dropped on a table (a static solid: its narrow phase in Python) and a sphere launched
sliding. The general convex pairs run the same GJK/EPA kernels on both paths
(dynamics/spatial_convex_kernels.py, tested in test_spatial_convex.py). The closed forms
these scenes obey are tested in tests/dynamics/test_spatial_step.py and test_spatial_mug.py,
which run the compiled stages (``engine="auto"``)."""

from __future__ import annotations

from dataclasses import replace
from importlib import resources

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.dynamics.settings import StepSettings
from contactmech.dynamics.simulate import simulate
from contactmech.dynamics.spatial_bodies import SpatialBody, SpatialShape, SpatialStatic
from contactmech.dynamics.spatial_collision import Placed3, collide_pair, shape_plane
from contactmech.dynamics.spatial_collision_kernels import (
    boxes_apart_kernel,
    pair_kernel,
    shape_plane_kernel,
)
from contactmech.dynamics.spatial_convex import Core
from contactmech.dynamics.spatial_kernels import (
    contact_rows_kernel,
    detect_kernel,
    inverse_mass_kernel,
    pack_spatial,
    pyramid_lcp_kernel,
)
from contactmech.dynamics.spatial_manifold_kernels import convex_pair_kernel
from contactmech.dynamics.spatial_simulate import SpatialScene
from contactmech.dynamics.spatial_step import (
    SpatialState,
    contact_rows,
    detect,
    detect_packed,
    spatial_step,
)
from contactmech.dynamics.velocity_lcp import contact_bias, friction_directions, friction_lcp
from contactmech.files.scene_file import load_scene
from contactmech.spatial import quaternion_to_matrix, rotvec_to_quaternion

SHAPES = {
    "sphere": SpatialShape.sphere(0.05),
    "box": SpatialShape.box([0.1, 0.06, 0.04]),
    "capsule": SpatialShape.capsule(0.03, 0.1),
    "cylinder": SpatialShape.cylinder(0.04, 0.08),
}
#: A hexagonal prism as a convex mesh (12 vertices, 8 faces).
MESH = SpatialShape.mesh(
    [
        [0.04 * np.cos(a), 0.04 * np.sin(a), z]
        for a in np.linspace(0, 2 * np.pi, 7)[:-1]
        for z in (-0.02, 0.02)
    ]
)
#: How far the mug of the shipped drop scene is lowered: its rim lands in the first steps.
DROP = 0.01
vectors = st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3)


def _placed(kind: str, center: list[float], turn: list[float]) -> Placed3:
    R = quaternion_to_matrix(rotvec_to_quaternion(np.array(turn) * np.pi))
    return Placed3(SHAPES[kind], 0.1 * np.array(center), R)


def _pack_of(p: Placed3) -> tuple[int, np.ndarray]:
    pack = pack_spatial([SpatialBody("b", p.shape, 1.0)], [])
    return int(pack.kind[0]), pack.dims[0]


def _assert_rows(ref: list, out: np.ndarray) -> None:
    assert len(out) == len(ref)
    for (p, n, phi), row in zip(ref, out, strict=True):
        np.testing.assert_allclose(row[:3], p, atol=1e-12, rtol=0)
        np.testing.assert_allclose(row[3:6], n, atol=1e-12, rtol=0)
        assert row[6] == pytest.approx(phi, abs=1e-12)


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(sorted(SHAPES)), vectors, vectors, vectors)
def test_shape_plane_rows_are_the_readable_ones(kind, center, turn, tilt) -> None:
    body = _placed(kind, center, turn)
    normal = np.array(tilt) + np.array([0.0, 0.0, 2.0])
    normal /= np.linalg.norm(normal)
    point = np.array([0.0, 0.0, 0.02])
    reach = 0.03
    code, dims = _pack_of(body)
    out = np.empty((8, 7))
    k = shape_plane_kernel(code, dims, body.center, body.R, point, normal, reach, out, 0)
    _assert_rows(shape_plane(body, point, normal, reach), out[:k])


COMPILED_PAIRS = [
    ("sphere", "sphere"),
    ("sphere", "box"),
    ("box", "sphere"),
    ("box", "box"),
]


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(COMPILED_PAIRS), vectors, vectors, st.booleans())
def test_pair_rows_are_the_readable_ones(kinds, center, turn, parallel) -> None:
    a = _placed(kinds[0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    b = _placed(kinds[1], center, [0.0, 0.0, 0.0] if parallel else turn)  # side by side
    reach = 0.01
    (ka, da), (kb, db) = _pack_of(a), _pack_of(b)
    out = np.empty((8, 7))
    k = pair_kernel(ka, da, a.center, a.R, kb, db, b.center, b.R, reach, out, 0)
    _assert_rows(collide_pair(a, b, reach), out[:k])


def test_parallel_capsules_touch_along_the_overlap_of_their_axes() -> None:
    a = _placed("capsule", [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    b = _placed("capsule", [0.6, 0.0, 0.3], [0.0, 0.0, 0.0])  # 6 cm apart, shifted 3 cm
    out = np.empty((8, 7))
    k = convex_pair_kernel(Core(a).packed, Core(b).packed, 0.01, out, 0)
    assert k == 2  # the ends of the 7 cm overlap of the 10 cm segments
    np.testing.assert_allclose(sorted(out[:k, 2]), [-0.02, 0.05], atol=1e-15)
    np.testing.assert_allclose(out[:k, 3:6], [[-1.0, 0.0, 0.0]] * 2, atol=1e-15)
    np.testing.assert_allclose(out[:k, 6], 0.0, atol=1e-15)


def test_pairs_without_an_exact_narrow_phase_go_to_the_convex_kernels() -> None:
    a, b = _placed("capsule", [0, 0, 0], [0, 0, 0]), _placed("box", [0, 0, 0.5], [0, 0, 0])
    (ka, da), (kb, db) = _pack_of(a), _pack_of(b)
    assert (
        pair_kernel(ka, da, a.center, a.R, kb, db, b.center, b.R, 0.01, np.empty((8, 7)), 0) == -1
    )


@settings(max_examples=150, deadline=None)
@given(st.sampled_from(sorted(SHAPES)), st.sampled_from(sorted(SHAPES)), vectors, vectors)
def test_shapes_whose_boxes_are_apart_have_no_contact(kind_a, kind_b, center, turn) -> None:
    a = _placed(kind_a, [0.0, 0.0, 0.0], [0.1, 0.2, 0.3])
    b = _placed(kind_b, center, turn)
    reach = 0.01
    (ka, da), (kb, db) = _pack_of(a), _pack_of(b)
    if boxes_apart_kernel(ka, da, a.center, a.R, kb, db, b.center, b.R, reach):
        assert collide_pair(a, b, reach) == []


def test_two_capsules_side_by_side_have_boxes_apart_within_their_bounding_spheres() -> None:
    a = _placed("capsule", [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    b = _placed("capsule", [0.8, 0.0, 0.0], [0.0, 0.0, 0.0])  # 8 cm apart, radii 3 cm
    (ka, da), (kb, db) = _pack_of(a), _pack_of(b)
    assert 0.08 - 2 * a.shape.bounding_radius < 0.01  # the spheres overlap
    assert boxes_apart_kernel(ka, da, a.center, a.R, kb, db, b.center, b.R, 0.01)
    assert not boxes_apart_kernel(ka, da, a.center, a.R, kb, db, b.center, b.R, 0.03)


def _pile() -> tuple[list[SpatialBody], tuple[SpatialStatic, ...]]:
    """Six bodies of every kind touching each other and the floor (and a static box)."""
    rng = np.random.default_rng(7)
    bodies = []
    for i, kind in enumerate(["box", "sphere", "capsule", "cylinder", "box", "sphere"]):
        q = rotvec_to_quaternion(rng.uniform(-0.3, 0.3, 3))
        pos = [0.05 * (i % 3), 0.05 * (i // 3), 0.045 + 0.02 * i]
        bodies.append(SpatialBody(f"b{i}", SHAPES[kind], 1.0, pos, q, mu=0.3 + 0.1 * i))
    floor = SpatialStatic.plane(mu=0.6, restitution=0.2)
    block = SpatialStatic.solid(SpatialShape.box([0.1, 0.1, 0.1]), position=[0.2, 0.0, 0.05])
    return bodies, (floor, block)


def test_detection_finds_the_readable_contacts_in_the_same_order() -> None:
    bodies, statics = _pile()
    poses = np.array([b.pose for b in bodies])
    pack = pack_spatial(bodies, statics)
    state = SpatialState.packed(pack, poses)
    margins = np.full(len(bodies), 0.002)
    ref = detect(bodies, statics, SpatialState.at(bodies, poses), poses, margins, 1e-3)
    out = detect_packed(pack, bodies, statics, state, poses, margins, 1e-3)
    assert len(ref) > 6
    for field in ("body_a", "body_b", "static", "mu", "restitution"):
        np.testing.assert_array_equal(getattr(out, field), getattr(ref, field))
    for field in ("point", "normal", "phi"):
        np.testing.assert_allclose(getattr(out, field), getattr(ref, field), atol=1e-12, rtol=0)


def _detect_kernel(pack, poses, state, margins) -> tuple[np.ndarray, np.ndarray, int]:
    n = len(poses)
    rows, ints = np.empty((40, 7)), np.empty((40, 3), dtype=np.int64)
    deferred = np.empty((n * n, 2), dtype=np.int64)
    k, t = detect_kernel(
        pack.kind, pack.dims, pack.radius, pack.kinematic, pack.plane, pack.point, pack.normal,
        poses, state.R, margins, 1e-3, pack.vertices, pack.face_normals, pack.faces,
        pack.vertex_start, pack.face_start, rows, ints, deferred,
    )  # fmt: skip
    return rows[:k], ints[:k], t


def test_every_convex_pair_of_bodies_meets_in_the_kernels() -> None:
    cap = SHAPES["capsule"]
    bodies = [
        SpatialBody("a", cap, 1.0, [0.0, 0.0, 0.0]),
        SpatialBody("b", cap, 1.0, [0.06, 0.0, 0.0]),
        SpatialBody("c", SHAPES["sphere"], 1.0, [0.0, 0.0, 0.13]),
        SpatialBody("d", SHAPES["box"], 1.0, [0.0, 0.2, 0.0]),
        SpatialBody("e", cap, 1.0, [0.0, 0.25, 0.0]),
        SpatialBody("f", MESH, 1.0, [0.0, 0.25, 0.1]),
    ]
    pack = pack_spatial(bodies, [SpatialStatic.plane(point=[0.0, 0.0, 0.09])])
    poses = np.array([b.pose for b in bodies])
    state = SpatialState.packed(pack, poses)
    rows, ints, t = _detect_kernel(pack, poses, state, np.zeros(6))
    assert t == 0  # nothing left to the Python narrow phase
    pairs = [tuple(r) for r in ints[:, 1:].tolist()]
    # a-b along their overlap (2), a-c end to ball (1), the box and a capsule, the mesh on
    # the plane, the capsule and the mesh
    assert pairs.count((0, 1)) == 2 and pairs.count((0, 2)) == 1
    assert (3, 4) in pairs and (5, -1) in pairs and (4, 5) in pairs
    placed = [Placed3(b.shape, p[:3], r) for b, p, r in zip(bodies, poses, state.R, strict=True)]
    for i, j in ((3, 4), (4, 5)):
        _assert_rows(
            collide_pair(placed[i], placed[j], 1e-3),
            rows[ints[:, 2] == j][ints[ints[:, 2] == j, 1] == i],
        )
    mesh_rows = shape_plane(placed[5], np.array([0.0, 0, 0.09]), np.array([0.0, 0, 1]), 1e-3)
    _assert_rows(mesh_rows, rows[ints[:, 2] == -1][ints[ints[:, 2] == -1, 1] == 5])


def test_the_island_lcp_is_the_dense_one() -> None:
    bodies, statics = _pile()
    poses = np.array([b.pose for b in bodies])
    pack = pack_spatial(bodies, statics)
    state = SpatialState.packed(pack, poses)
    contacts = detect(bodies, statics, state, poses, np.full(6, 0.002), 1e-3)
    slots = np.arange(6)
    coeffs = friction_directions(3, 6)
    jn, jd = contact_rows(contacts, poses, slots, 36, coeffs)
    jn2, jd2 = np.empty_like(jn), np.empty_like(jd)
    ends = np.empty((len(contacts), 2), dtype=np.int64)
    contact_rows_kernel(
        contacts.body_a, contacts.body_b, contacts.point, contacts.normal, poses, slots, coeffs,
        jn2, jd2, ends,
    )  # fmt: skip
    np.testing.assert_allclose(jn2, jn, atol=1e-15, rtol=0)
    np.testing.assert_allclose(jd2, jd, atol=1e-15, rtol=0)
    w = np.empty((36, 36))
    inverse_mass_kernel(slots, state.inv_mass, state.inv_inertia, w)
    np.testing.assert_array_equal(w, state.block(slots))
    rng = np.random.default_rng(3)
    v = rng.normal(size=36)
    bias = contact_bias(contacts.phi, jn @ v, contacts.restitution, 1e-3)
    a_ref, q_ref = friction_lcp(w, v, jn, jd, bias, contacts.mu)
    a, q = np.empty_like(a_ref), np.empty_like(q_ref)
    pyramid_lcp_kernel(jn, jd, ends, w, v, bias, contacts.mu, a, q)
    np.testing.assert_allclose(a, a_ref, atol=1e-12, rtol=0)
    np.testing.assert_allclose(q, q_ref, atol=1e-12, rtol=0)


def _both(scene: SpatialScene, duration: float) -> None:
    ref = simulate(scene, duration, engine="reference")
    fast = simulate(scene, duration, engine="compiled")
    assert ref.lcp_failures == fast.lcp_failures == 0
    assert fast.contact_counts.tolist() == ref.contact_counts.tolist()
    np.testing.assert_allclose(fast.poses, ref.poses, atol=1e-12, rtol=0)
    np.testing.assert_allclose(fast.twists, ref.twists, atol=1e-10, rtol=0)


@pytest.mark.parametrize("friction", ["pyramid", "cone"])
def test_a_stack_of_cubes_steps_as_the_reference(friction: str) -> None:
    cube = SpatialShape.box([0.1, 0.1, 0.1])
    bodies = [
        SpatialBody(f"c{i}", cube, 1.0, [0.003 * i, 0.0, 0.05 + 0.1 * i], mu=0.5) for i in range(4)
    ]
    scene = SpatialScene(bodies, [SpatialStatic.plane(mu=0.5)], friction_model=friction)
    _both(scene, 0.01)


def test_a_sphere_launched_sliding_steps_as_the_reference() -> None:
    ball = SpatialBody("ball", SpatialShape.sphere(0.05), 1.0, [0, 0, 0.05], velocity=[1, 0, 0])
    _both(SpatialScene([ball], [SpatialStatic.plane(mu=0.3)]), 0.02)


def test_the_mug_dropped_on_the_table_steps_as_the_reference() -> None:
    with resources.as_file(
        resources.files("contactmech") / "examples" / "scene3d_mug_drop.yaml"
    ) as path:
        scene = load_scene(path)
    mug = scene.bodies[0]
    low = replace(mug, position=np.asarray(mug.position) - [0.0, 0.0, DROP])
    lowered = SpatialScene(
        [low], scene.static, timestep=scene.timestep, friction_edges=scene.friction_edges
    )
    _both(lowered, 0.01)


def test_a_step_with_a_pack_is_the_readable_step() -> None:
    bodies, statics = _pile()
    poses = np.array([b.pose for b in bodies])
    twists = np.zeros((6, 6))
    s = StepSettings(0.001, (0.0, 0.0, -9.81))
    ref = spatial_step(bodies, statics, s, poses, twists)
    fast = spatial_step(bodies, statics, s, poses, twists, packed=pack_spatial(bodies, statics))
    np.testing.assert_allclose(fast.poses, ref.poses, atol=1e-12, rtol=0)
    np.testing.assert_allclose(fast.impulses, ref.impulses, atol=1e-9, rtol=0)
