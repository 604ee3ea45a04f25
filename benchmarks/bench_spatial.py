"""3-D contact dynamics side by side with MuJoCo and PyBullet: fidelity on scenes with known
answers, and steps per second on resting stacks of cubes.

Every scene is built twice from the same numbers: once through contactmech's public 3-D API
(:class:`~contactmech.dynamics.spatial_simulate.SpatialScene`, run by
:func:`~contactmech.dynamics.simulate.simulate`) and once as an MJCF string for MuJoCo (free
joints, box or sphere geoms, an infinite plane), h = 1 ms, gravity 9.81 m/s^2, the same mu on
every geom (MuJoCo combines two geoms' friction by the maximum: exactly mu) and MuJoCo's
**elliptic** cone. MuJoCo runs twice:

- ``mujoco (default)``: every other solver option at its default (Newton, tolerance 1e-8,
  100 iterations, soft contacts ``solref = 0.02 1``, ``impratio = 1``);
- ``mujoco (tight)``: tolerance 1e-12, 1000 iterations and 100 no-slip iterations (the
  post-pass MuJoCo offers to remove the slip its soft cone allows), the contact softness
  unchanged.

PyBullet (``pybullet (default)``, Bullet 3's sequential-impulse solver) runs the same scenes
with its default options at the same timestep (:class:`PyBulletSim3`).

Fidelity (the same run, one column per engine):

1. incline creep: a 10 cm cube of 1 kg on a plane tilted 20 deg (tan = 0.364 < mu = 0.5, so
   static friction must hold it exactly), 2 s: distance moved (m);
2. stack drift and sink: 5 such cubes stacked on the floor, 2 s: largest horizontal motion and
   largest drop of a cube (m); both are exactly 0 for rigid bodies;
3. rolling sphere: r = 0.05 m, 1 kg, mu = 0.3, launched sliding at v0 = 1 m/s without spin.
   Kinetic friction decelerates it at mu g and spins it up at 5 mu g / (2 r) until
   v = r omega, at t* = 2 v0 / (7 mu g) with v = 5 v0 / 7 (solid sphere, I = 2 m r^2 / 5;
   e.g. Routh, *Dynamics of a System of Rigid Bodies*, or any text on billiards). Reported:
   t* of the engine (first time the contact slip falls below 1 % of v0) over the closed form,
   and the speed afterwards over 5 v0 / 7.

Speed: steps per second on resting stacks of 5 and 10 cubes (the ratio is contactmech's over
MuJoCo's default; on the 10-cube stack also over PyBullet and over contactmech's own readable
step, ``engine="reference"``), and on :func:`mixed_pile`: 100 seeded spheres, boxes, capsules
and cylinders dropped into a bin (floor and four walls), timed after they have started to
land, against MuJoCo and PyBullet. ``--quick`` runs the fidelity scenes for 0.2 s (the
sphere for 0.2 s as well: t* is 0.097 s) and times shorter runs: contactmech's 3-D step
compiles its stages (:mod:`contactmech.dynamics.spatial_kernels`, every convex pair's narrow
phase included: :mod:`contactmech.dynamics.spatial_convex_kernels`) but keeps its loop over
steps and islands in Python.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from benchmarks.bench_simulate import steps_per_second
from benchmarks.peers import require
from benchmarks.workload import FidelityCheck, Measurement, Workload
from contactmech.dynamics.simulate import simulate
from contactmech.dynamics.spatial_bodies import SpatialBody, SpatialShape, SpatialStatic
from contactmech.dynamics.spatial_simulate import SpatialScene

__all__ = [
    "ContactmechSim3",
    "MujocoSim3",
    "PyBulletSim3",
    "Scene3",
    "fidelity",
    "incline",
    "mixed_pile",
    "mjcf",
    "rolling_sphere",
    "stack",
    "workloads",
]

H = 0.001
G = 9.81
CUBE = 0.1
INCLINE_DEG = 20.0
RADIUS = 0.05
V0 = 1.0
#: Two engines agree on a resting stack when every cube is within this distance (m, 10 % of
#: a cube) of where the other put it: both keep the stack standing.
AGREE_TOL = 0.01
#: MuJoCo's options for the two runs (module docstring).
MUJOCO_OPTIONS = {
    "default": 'cone="elliptic"',
    "tight": 'cone="elliptic" tolerance="1e-12" iterations="1000" noslip_iterations="100"',
}


Size = float | tuple[float, ...]


class Scene3:
    """Bodies as ``(shape, size, mass, pose (7,), twist (6,))`` on one plane through the
    origin (normal, mu), and optional ``walls``: more static planes ``(point, normal)``.
    ``size``: a sphere's radius, a cube's edge or a box's ``(x, y, z)``, a capsule's or
    cylinder's ``(radius, length)`` (along the body ``z`` axis)."""

    def __init__(
        self,
        bodies: list[tuple[str, Size, float, np.ndarray, np.ndarray]],
        normal: np.ndarray,
        mu: float,
        walls: tuple[tuple[np.ndarray, np.ndarray], ...] = (),
    ) -> None:
        self.bodies, self.normal, self.mu = bodies, np.asarray(normal, dtype=float), mu
        self.walls = walls

    def initial_poses(self) -> np.ndarray:
        return np.array([b[3] for b in self.bodies])


def _quat_y(angle: float) -> np.ndarray:
    return np.array([math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0])


def incline(deg: float = INCLINE_DEG, mu: float = 0.5) -> Scene3:
    """A 10 cm cube of 1 kg resting on the plane through the origin tilted ``deg`` about y."""
    a = math.radians(deg)
    normal = np.array([-math.sin(a), 0.0, math.cos(a)])
    pose = np.concatenate([normal * CUBE / 2, _quat_y(-a)])
    return Scene3([("box", CUBE, 1.0, pose, np.zeros(6))], normal, mu)


def stack(n: int, mu: float = 0.5) -> Scene3:
    """``n`` 10 cm cubes of 1 kg stacked exactly on each other on the floor z = 0."""
    q = np.array([1.0, 0.0, 0.0, 0.0])
    bodies = [
        ("box", CUBE, 1.0, np.concatenate([[0.0, 0.0, CUBE / 2 + CUBE * i], q]), np.zeros(6))
        for i in range(n)
    ]
    return Scene3(bodies, np.array([0.0, 0.0, 1.0]), mu)


def rolling_sphere(mu: float = 0.3) -> Scene3:
    """A 1 kg sphere of radius 0.05 m on the floor, sliding at ``V0`` along x without spin."""
    pose = np.array([0.0, 0.0, RADIUS, 1.0, 0.0, 0.0, 0.0])
    twist = np.array([V0, 0.0, 0.0, 0.0, 0.0, 0.0])
    return Scene3([("sphere", RADIUS, 1.0, pose, twist)], np.array([0.0, 0.0, 1.0]), mu)


#: The mixed pile: bodies, the bin's inner half width (m) and the seed.
PILE_BODIES = 100
PILE_HALF_WIDTH = 0.25
PILE_SEED = 2026


def mixed_pile(n: int = PILE_BODIES, seed: int = PILE_SEED, mu: float = 0.5) -> Scene3:
    """``n`` seeded spheres, boxes, capsules and cylinders (a quarter each; sizes 2–4 cm,
    densities of 500–1500 kg/m^3 over their bounding boxes, random orientations) on a jittered
    grid of 5 x 5 per layer, 8 cm apart and 10 cm between layers from z = 5 cm, at rest, dropped
    into a bin: the floor and four walls 0.25 m from the centre, all with ``mu``."""
    rng = np.random.default_rng(seed)
    kinds = np.array(["sphere", "box", "capsule", "cylinder"] * ((n + 3) // 4))[:n]
    rng.shuffle(kinds)
    bodies: list[tuple[str, Size, float, np.ndarray, np.ndarray]] = []
    for i, kind in enumerate(kinds.tolist()):
        layer, cell = divmod(i, 25)
        row, col = divmod(cell, 5)
        centre = np.array([0.08 * (col - 2), 0.08 * (row - 2), 0.05 + 0.1 * layer])
        centre[:2] += rng.uniform(-0.01, 0.01, 2)
        r = float(rng.uniform(0.012, 0.02))
        size: Size
        if kind == "sphere":
            size, box = r, np.full(3, 2 * r)
        elif kind == "box":
            size = tuple(float(x) for x in rng.uniform(0.024, 0.04, 3))
            box = np.array(size)
        else:
            size = (r, float(rng.uniform(0.02, 0.04)))
            box = np.array([2 * r, 2 * r, size[1] + (2 * r if kind == "capsule" else 0.0)])
        mass = float(rng.uniform(500.0, 1500.0) * np.prod(box))
        axis = rng.normal(size=3)
        angle = rng.uniform(0.0, math.pi)
        q = np.concatenate(
            [[math.cos(angle / 2)], math.sin(angle / 2) * axis / np.linalg.norm(axis)]
        )
        bodies.append((kind, size, mass, np.concatenate([centre, q]), np.zeros(6)))
    w = PILE_HALF_WIDTH
    walls = tuple(
        (np.array(p, dtype=float), np.array(nrm, dtype=float))
        for p, nrm in (
            ((-w, 0, 0), (1, 0, 0)),
            ((w, 0, 0), (-1, 0, 0)),
            ((0, -w, 0), (0, 1, 0)),
            ((0, w, 0), (0, -1, 0)),
        )
    )
    return Scene3(bodies, np.array([0.0, 0.0, 1.0]), mu, walls)


def _shape(kind: str, size: Size) -> SpatialShape:
    dims = np.atleast_1d(np.asarray(size, dtype=float))
    if kind == "sphere":
        return SpatialShape.sphere(float(dims[0]))
    if kind == "box":
        return SpatialShape.box(np.broadcast_to(dims, (3,)))
    maker = SpatialShape.capsule if kind == "capsule" else SpatialShape.cylinder
    return maker(float(dims[0]), float(dims[1]))


class ContactmechSim3:
    """A :class:`Scene3` through contactmech's public API; ``run(steps)`` is one ``simulate``
    call from the current state. ``twists()`` are world-frame ``(B, 6)``. ``friction_model``
    the scene's (``pyramid`` of 8 edges, the engine ``contactmech``; or the exact ``cone``,
    ``contactmech (cone)``); ``engine`` that of :func:`~contactmech.dynamics.simulate.
    simulate` (``auto``: the compiled stages; ``reference``: the readable step)."""

    def __init__(
        self, scene: Scene3, friction_model: str = "pyramid", engine: str = "auto"
    ) -> None:
        self.friction_model, self.engine = friction_model, engine
        self.bodies = []
        for i, (kind, size, mass, pose, _) in enumerate(scene.bodies):
            shape = _shape(kind, size)
            self.bodies.append(SpatialBody(f"b{i}", shape, mass, pose[:3], pose[3:], mu=scene.mu))
        planes = (((0.0, 0.0, 0.0), scene.normal), *scene.walls)
        self.static = tuple(SpatialStatic.plane(p, n, mu=scene.mu) for p, n in planes)
        self.pose = scene.initial_poses()
        self.twist = np.array([b[4] for b in scene.bodies])
        self.history: list[np.ndarray] = []

    def run(self, steps: int, keep: bool = False) -> None:
        bodies = [
            replace(b, position=p[:3], orientation=p[3:], velocity=v[:3], angular_velocity=v[3:])
            for b, p, v in zip(self.bodies, self.pose, self.twist)
        ]
        scene = SpatialScene(
            bodies,
            self.static,
            timestep=H,
            gravity=(0.0, 0.0, -G),
            friction_model=self.friction_model,
        )
        traj = simulate(scene, duration=steps * H, engine=self.engine)
        if traj.lcp_failures:
            raise RuntimeError(f"{traj.lcp_failures} LCP failures: {traj.messages[:1]}")
        if keep:
            self.history = list(traj.twists[1:])
        self.pose, self.twist = traj.poses[-1].copy(), traj.twists[-1].copy()

    def poses(self) -> np.ndarray:
        return self.pose

    def twists(self) -> np.ndarray:
        return self.twist


def mjcf(scene: Scene3, options: str) -> str:
    """The MJCF model of ``scene`` with ``<option>`` attributes ``options``."""
    friction = f'friction="{scene.mu:.17g} 0.005 0.0001"'
    n = scene.normal
    tilt = math.atan2(n[0], n[2])
    geoms = [
        f'<geom type="plane" size="0 0 1" pos="{_join(p)}" zaxis="{_join(nrm)}" {friction}/>'
        for p, nrm in scene.walls
    ]
    for i, (kind, size, mass, pose, _) in enumerate(scene.bodies):
        dims = _join(_mujoco_size(kind, size))
        p, q = _join(pose[:3]), _join(pose[3:])
        geoms.append(
            f'<body name="b{i}" pos="{p}" quat="{q}"><freejoint/>'
            f'<geom type="{kind}" size="{dims}" mass="{mass:.17g}" {friction}/></body>'
        )
    return (
        f'<mujoco><option timestep="{H}" gravity="0 0 {-G}" {options}/><worldbody>'
        f'<geom type="plane" size="0 0 1" euler="0 {math.degrees(tilt):.17g} 0" {friction}/>'
        + "".join(geoms)
        + "</worldbody></mujoco>"
    )


def _join(values: object) -> str:
    return " ".join(f"{float(x):.17g}" for x in np.ravel(np.asarray(values, dtype=float)))


def _mujoco_size(kind: str, size: Size) -> np.ndarray:
    """MuJoCo's geom ``size``: half sizes of a box, a radius, ``(radius, half length)``."""
    dims = np.atleast_1d(np.asarray(size, dtype=float))
    if kind == "box":
        return np.broadcast_to(dims, (3,)) / 2
    if kind == "sphere":
        return dims[:1]
    return np.array([dims[0], dims[1] / 2])


class MujocoSim3:
    """A :class:`Scene3` as an ``MjModel``; ``run(steps)`` calls ``mj_step``."""

    def __init__(self, scene: Scene3, options: str = MUJOCO_OPTIONS["default"]) -> None:
        self._mj = require("mujoco")
        self.model = self._mj.MjModel.from_xml_string(mjcf(scene, options))
        self.data = self._mj.MjData(self.model)
        for i, (_, _, _, _, twist) in enumerate(scene.bodies):
            self.data.qvel[6 * i : 6 * i + 6] = twist  # zero spin: frames do not matter
        self.history: list[np.ndarray] = []

    def run(self, steps: int, keep: bool = False) -> None:
        if not keep:
            self._mj.mj_step(self.model, self.data, nstep=steps)
            return
        self.history = []
        for _ in range(steps):
            self._mj.mj_step(self.model, self.data)
            self.history.append(self.twists())

    def poses(self) -> np.ndarray:
        return np.asarray(self.data.qpos).reshape(-1, 7).copy()

    def twists(self) -> np.ndarray:
        """World-frame ``(B, 6)``: MuJoCo's free-joint angular velocity is in the body frame."""
        qvel = np.asarray(self.data.qvel).reshape(-1, 6)
        out = qvel.copy()
        for i, q in enumerate(self.poses()[:, 3:]):
            out[i, 3:] = _rotation(q) @ qvel[i, 3:]
        return out


class PyBulletSim3:
    """A :class:`Scene3` in PyBullet (Bullet's sequential-impulse solver through its Python
    API, ``DIRECT`` mode, every option at its default but the timestep). Bullet multiplies
    the two friction coefficients of a pair, so every object gets ``sqrt(mu)``: each pair,
    body-body or body-plane, then has exactly ``mu``."""

    def __init__(self, scene: Scene3) -> None:
        pb = self._pb = require("pybullet")
        self.client = pb.connect(pb.DIRECT)
        pb.setGravity(0.0, 0.0, -G, physicsClientId=self.client)
        pb.setTimeStep(H, physicsClientId=self.client)
        friction = math.sqrt(scene.mu)
        plane_shape = pb.createCollisionShape(
            pb.GEOM_PLANE, planeNormal=scene.normal.tolist(), physicsClientId=self.client
        )
        plane = pb.createMultiBody(0.0, plane_shape, physicsClientId=self.client)
        pb.changeDynamics(plane, -1, lateralFriction=friction, physicsClientId=self.client)
        for point, normal in scene.walls:
            wall_shape = pb.createCollisionShape(
                pb.GEOM_PLANE, planeNormal=normal.tolist(), physicsClientId=self.client
            )
            wall = pb.createMultiBody(
                0.0, wall_shape, basePosition=point.tolist(), physicsClientId=self.client
            )
            pb.changeDynamics(wall, -1, lateralFriction=friction, physicsClientId=self.client)
        self.ids = []
        for kind, size, mass, pose, twist in scene.bodies:
            dims = _mujoco_size(kind, size)
            if kind == "box":
                shape = pb.createCollisionShape(
                    pb.GEOM_BOX, halfExtents=dims.tolist(), physicsClientId=self.client
                )
            elif kind == "sphere":
                shape = pb.createCollisionShape(
                    pb.GEOM_SPHERE, radius=float(dims[0]), physicsClientId=self.client
                )
            else:
                shape = pb.createCollisionShape(
                    pb.GEOM_CAPSULE if kind == "capsule" else pb.GEOM_CYLINDER,
                    radius=float(dims[0]),
                    height=2.0 * float(dims[1]),
                    physicsClientId=self.client,
                )
            w, x, y, z = pose[3:]
            body = pb.createMultiBody(
                mass,
                shape,
                basePosition=pose[:3].tolist(),
                baseOrientation=[x, y, z, w],
                physicsClientId=self.client,
            )
            pb.changeDynamics(body, -1, lateralFriction=friction, physicsClientId=self.client)
            pb.resetBaseVelocity(
                body, twist[:3].tolist(), twist[3:].tolist(), physicsClientId=self.client
            )
            self.ids.append(body)
        self.history: list[np.ndarray] = []

    def run(self, steps: int, keep: bool = False) -> None:
        self.history = []
        for _ in range(steps):
            self._pb.stepSimulation(physicsClientId=self.client)
            if keep:
                self.history.append(self.twists())

    def poses(self) -> np.ndarray:
        out = []
        for body in self.ids:
            p, (x, y, z, w) = self._pb.getBasePositionAndOrientation(
                body, physicsClientId=self.client
            )
            out.append([*p, w, x, y, z])
        return np.array(out)

    def twists(self) -> np.ndarray:
        """World-frame ``(B, 6)`` (Bullet reports both velocities in the world)."""
        rows = [self._pb.getBaseVelocity(b, physicsClientId=self.client) for b in self.ids]
        return np.array([[*v, *w] for v, w in rows])


def _rotation(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


Engine = Callable[[Scene3], "ContactmechSim3 | MujocoSim3 | PyBulletSim3"]
ENGINES: dict[str, Engine] = {
    "contactmech": ContactmechSim3,
    "contactmech (cone)": lambda s: ContactmechSim3(s, "cone"),
    "mujoco (default)": lambda s: MujocoSim3(s, MUJOCO_OPTIONS["default"]),
    "mujoco (tight)": lambda s: MujocoSim3(s, MUJOCO_OPTIONS["tight"]),
    "pybullet (default)": PyBulletSim3,
}


def _creep(engine: Engine, steps: int) -> Callable[[], dict[str, float]]:
    def measure() -> dict[str, float]:
        scene = incline()
        sim = engine(scene)
        sim.run(steps)
        moved = sim.poses()[0, :3] - scene.initial_poses()[0, :3]
        return {"creep, distance moved [m]": float(np.linalg.norm(moved))}

    return measure


def _drift(engine: Engine, n: int, steps: int) -> Callable[[], dict[str, float]]:
    def measure() -> dict[str, float]:
        scene = stack(n)
        sim = engine(scene)
        sim.run(steps)
        moved = sim.poses()[:, :3] - scene.initial_poses()[:, :3]
        return {
            "stack drift, max xy [m]": float(np.linalg.norm(moved[:, :2], axis=1).max()),
            "stack sink, max -dz [m]": max(0.0, float(-moved[:, 2].min())),
        }

    return measure


def _roll(engine: Engine, steps: int, mu: float = 0.3) -> Callable[[], dict[str, float]]:
    def measure() -> dict[str, float]:
        sim = engine(rolling_sphere(mu))
        sim.run(steps, keep=True)
        twists = np.array(sim.history)[:, 0]
        slip = np.abs(twists[:, 0] - RADIUS * twists[:, 4])  # contact point: v_x - r w_y
        rolling = np.flatnonzero(slip < 0.01 * V0)
        t_star = 2 * V0 / (7 * mu * G)
        if not len(rolling):
            return {"roll t* / (2 v0 / 7 mu g)": math.inf, "roll v / (5 v0 / 7)": math.nan}
        return {
            "roll t* / (2 v0 / 7 mu g)": (rolling[0] + 1) * H / t_star,
            "roll v / (5 v0 / 7)": float(twists[-1, 0]) / (5 * V0 / 7),
        }

    return measure


def fidelity(quick: bool) -> list[FidelityCheck]:
    """Incline creep, 5-cube stack drift and sink, rolling sphere; every engine."""
    t = 0.2 if quick else 2.0
    tag = " (quick)" if quick else ""
    steps = round(t / H)
    roll_steps = round((0.2 if quick else 0.5) / H)
    checks = []
    for name, engine in ENGINES.items():
        checks += [
            FidelityCheck(
                f"3-D cube on a mu = 0.5 plane tilted {INCLINE_DEG:g} deg, {t:g} s{tag}",
                name,
                _creep(engine, steps),
                group="spatial",
            ),
            FidelityCheck(
                f"3-D stack of 5 cubes, {t:g} s{tag}",
                name,
                _drift(engine, 5, steps),
                group="spatial",
            ),
            FidelityCheck(
                f"sphere launched sliding, mu = 0.3, v0 = {V0:g} m/s",
                name,
                _roll(engine, roll_steps),
                group="spatial",
            ),
        ]
    return checks


def _agree(a: object, b: object) -> bool:
    return bool(np.abs(np.asarray(a)[:, :3] - np.asarray(b)[:, :3]).max() <= AGREE_TOL)


def workloads(quick: bool) -> list[Workload]:
    """Steps per second of the 3-D step against MuJoCo (default options) on cube stacks, and
    against PyBullet on the 10-cube stack."""
    budget = 1.0 if quick else 4.0
    answer = 20 if quick else 100
    rows = []
    for n in (5, 10):
        scene = stack(n)
        rows.append(
            Workload(
                group="spatial",
                name=f"simulate 3-D, resting stack of {n} cubes",
                unit="steps/s",
                ours=_timed(ContactmechSim3, scene, budget, answer),
                peer_name="mujoco (default, elliptic)",
                peer=_timed(ENGINES["mujoco (default)"], scene, budget, answer),
                higher_is_better=True,
                agree=_agree,
                note=f"3-D stacks: the answers agree when every cube is within {AGREE_TOL:g} m "
                f"of MuJoCo's after {answer} steps",
            )
        )
    scene = stack(10)
    rows.append(
        Workload(
            group="spatial",
            name="simulate 3-D, resting stack of 10 cubes (compiled vs readable step)",
            unit="steps/s",
            ours=_timed(ContactmechSim3, scene, budget, answer),
            peer_name="contactmech (engine=reference)",
            peer=_timed(lambda s: ContactmechSim3(s, engine="reference"), scene, budget, answer),
            higher_is_better=True,
            agree=_agree,
            note="the same step, its stages compiled or readable: the answers agree to rounding",
        )
    )
    rows.append(
        Workload(
            group="spatial",
            name="simulate 3-D, resting stack of 10 cubes (vs PyBullet)",
            unit="steps/s",
            ours=_timed(ContactmechSim3, scene, budget, answer),
            peer_name="pybullet (default)",
            peer=_timed(ENGINES["pybullet (default)"], scene, budget, answer),
            higher_is_better=True,
            agree=_agree,
            note=f"the answers agree when every cube is within {AGREE_TOL:g} m of PyBullet's",
        )
    )
    pile = mixed_pile()
    settle = 50 if quick else 300
    for peer_name, peer in (
        ("mujoco (default, elliptic)", ENGINES["mujoco (default)"]),
        ("pybullet (default)", ENGINES["pybullet (default)"]),
    ):
        rows.append(
            Workload(
                group="spatial",
                name=f"simulate 3-D, {PILE_BODIES} mixed shapes dropped into a bin"
                + ("" if peer_name.startswith("mujoco") else " (vs PyBullet)"),
                unit="steps/s",
                ours=_timed(ContactmechSim3, pile, budget, settle),
                peer_name=peer_name,
                peer=_timed(peer, pile, budget, settle),
                higher_is_better=True,
                agree=_pile_agree,
                target=0.25 if peer_name.startswith("mujoco") else None,
                note=f"seeded spheres, boxes, capsules, cylinders (mixed_pile), timed from "
                f"step {settle}; the answers agree when both keep every body in the bin and "
                f"their mean heights are within {AGREE_TOL:g} m",
            )
        )
    return rows


def _pile_agree(a: object, b: object) -> bool:
    pa, pb = np.asarray(a)[:, :3], np.asarray(b)[:, :3]
    inside = all(
        (np.abs(p[:, :2]) <= PILE_HALF_WIDTH + CUBE).all() and (p[:, 2] > -CUBE / 10).all()
        for p in (pa, pb)
    )
    return bool(inside and abs(pa[:, 2].mean() - pb[:, 2].mean()) <= AGREE_TOL)


def _timed(engine: Engine, scene: Scene3, budget: float, answer: int) -> Callable[[], Measurement]:
    return lambda: steps_per_second(engine(scene), budget, answer, first=1)  # type: ignore[arg-type]
