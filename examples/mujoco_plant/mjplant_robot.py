"""A legged robot reduced to what the generator plans, simulated by MuJoCo: the model
(MJCF built here from the parameters), its position-controlled limbs and the stabilizer.
Used by the pythonfmu plant ``mujoco_plant.py`` (this file is packed into the FMU's
resources); importable on its own for tests.

The robot ("centroidal robot", HRP-2-sized, 65 kg)
---------------------------------------------------
* torso: a free body of 62 kg with the whole robot's centroidal inertia
  diag(8, 7, 2) kg.m^2 (about a 1.5 m tall humanoid), its frame at its centre of mass;
* four limbs (the generator's limbs): each hangs from the torso on three actuated slide
  joints along the torso's x, y, z axes (a massless Cartesian leg/arm: the reachable
  workspace is not limited); a foot (1 kg) is a 0.24 x 0.14 x 0.02 m sole box on a pitch
  and a roll ankle 0.08 m above the sole; a hand (0.5 kg) is a sphere of radius 0.02 m.
  The limb frame is the sole's centre (foot) or the sphere's lowest point (hand): the
  point the generator's ``<limb>.position`` refers to;
* contacts are MuJoCo's: unilateral, pyramidal friction cone with mu = ``friction``, stiff
  (solref 0.002 s time constant, damping ratio 1.5, solimp 0.95..0.99 over 1 mm) because a 1 kg foot carries
  up to 640 N. A foot's contact is four corners on a flat surface, so a foot whose demanded
  CoP leaves the sole rolls on its edge; nothing holds the robot up but its contacts.

Control (the whole-body controller and stabilizer of the paper are NOT part of the
generator; this is this plant's own controller, a stand-in for the robot's)
---------------------------------------------------------------------------------
Position control like a position-controlled humanoid, the PD loops inside MuJoCo:
``position`` actuators (kp ``legStiffness`` 2e5 N/m, kv ``legDamping`` 2e3 N.s/m, force
limited to 3000 N per slide) on every slide, compliant torque-limited ``position``
actuators on the ankles (kp ``ankleStiffness`` 5000 N.m/rad, kv 100 N.m.s/rad, +-150 N.m),
``substeps`` mj_step of ``timestep`` per communication step (5 x 1 ms per 5 ms). Once per
communication step, in Python:

1. inverse kinematics with the desired (upright, no yaw) torso orientation: the torso
   target p_T = (M c_ref - sum m_i p_i,ref) / m_T puts the total CoM on the generator's
   CoM; slide targets q_i = p_i,ref - p_T - hip_i; one-step latency compensation (targets
   at t + h from the reference velocities) and velocity feed-forward (kv/kp q_dot);
2. deflection compensation: stance targets offset by -f_ref,i / kp (the deflection the
   reference force causes), or every swing foot would touch early;
3. stabilizer, for limbs the generator has in contact (``<limb>.ref.inContact``) only:
   - normal force damping control (``forceDamping`` D_f = 1e4 N.s/m, leak time
     ``forceTimeConstant`` 0.5 s): dz_i' = (f_z,meas - f_z,ref)/D_f - dz_i/T_f, the limb's
     vertical target raised by dz_i (|dz_i| <= 5 cm);
   - ankle moment damping control (``ankleDampingControl`` D_t = 200 N.m.s/rad, leak
     0.5 s): the ankle targets integrate (tau_meas - tau_ref)/D_t, tau about the sole
     centre, so the foot realises the reference CoP;
   - DCM feedback (``dcmGain`` k = 1.5): xi = c + c_dot/omega; the reference CoP of every
     stance foot is moved by k (xi - xi_ref) (at most 5 cm), i.e. its reference moment is
     changed by the corresponding f_z x shift;
   - CoM feedback (``comGain`` 0.3): the torso target is moved by -0.3 (c - c_ref) in x/y;
   Swing limbs (not in contact for the generator) are purely position controlled: a foot
   that meets the ground before the generator ends its swing pushes into it.
   ``stabilizer = false`` switches all four terms off (deflection compensation stays).

Outputs the FMU reports: the measured contact wrench of each limb from MuJoCo's contact
forces (world frame; moment about the limb frame origin), measured limb positions
(forward kinematics), total CoM position and velocity (``mj_subtreeVel``), torso roll /
pitch / yaw and tilt, ``fallen`` and ``slips`` (see :class:`Robot`).
"""

import math
from dataclasses import dataclass, fields
from itertools import pairwise
from typing import ClassVar

import mujoco
import numpy as np

# the kinematic plant's terrain (height map, seeded blocks): packed beside this file in
# the FMU's resources, installed beside it with the harness (examples/pyproject.toml)
from robot_plant import Terrain

LIMBS = ("leftFoot", "rightFoot", "leftHand", "rightHand")
IS_FOOT = (True, True, False, False)
G = 9.81

TORSO_MASS = 62.0
TORSO_INERTIA = (8.0, 7.0, 2.0)
FOOT_MASS = 1.0
HAND_MASS = 0.5
FOOT_HALF = (0.12, 0.07, 0.01)  # sole box half sizes [m]
ANKLE_HEIGHT = 0.08
# reflected rotor inertia of a geared ankle drive [kg.m^2] (also keeps the stiff ankle
# stable at the 1 ms step: without it the foot chatters on its edges)
ANKLE_ARMATURE = 0.05
HAND_RADIUS = 0.02
# Hip / shoulder points in the torso frame (slide joints' zero): nominal standing posture
# of the bundled plan (CoM 0.8 m above the soles, feet at y = +-0.1 m).
HIPS = ((0.0, 0.1, -0.8), (0.0, -0.1, -0.8), (0.3, 0.25, -0.6), (0.3, -0.25, -0.6))
# Terrain geoms cover x in [X_MIN, X_MAX], y in [-Y_HALF, Y_HALF]; beyond is the base plane.
X_MIN, X_MAX, Y_HALF = -1.0, 6.0, 1.0


@dataclass
class Params:
    """Plant parameters (FMU parameters of the same name). Ranges are checked by
    :meth:`validate`; see the module docstring for what they do."""

    terrain: int = 0  # 0 flat, 1 step regions, 2 seeded random blocks (+ regions)
    steps: str = ""  # regions "x0 x1 y0 y1 dz; ..." [m]
    seed: int = 0
    blockSize: float = 0.2  # [m] (0, 2]
    blockHeight: float = 0.01  # [m] [-0.1, 0.1]
    blockFill: float = 0.3  # [0, 1]
    blocksStartX: float = 0.15  # [m]
    friction: float = 0.7  # mu, [0.05, 2]
    timestep: float = 0.001  # [s] MuJoCo step, [1e-4, 0.005]
    substeps: int = 5  # mj_step per communication step (communication step = substeps x timestep)
    legStiffness: float = 2.0e5  # [N/m] [1e3, 1e7]
    legDamping: float = 2.0e3  # [N.s/m] [0, 1e5]
    legForceLimit: float = 3000.0  # [N] [100, 1e5]
    ankleStiffness: float = 5000.0  # [N.m/rad] [10, 1e6]
    ankleDamping: float = 100.0  # [N.m.s/rad] [0, 1e4]
    ankleTorqueLimit: float = 150.0  # [N.m] [1, 1e4]
    stabilizer: bool = True
    forceDamping: float = 1.0e4  # D_f [N.s/m] [100, 1e7]
    forceTimeConstant: float = 0.5  # T_f [s] [0.01, 100]
    ankleDampingControl: float = 200.0  # D_t [N.m.s/rad] [1, 1e6]
    ankleTimeConstant: float = 0.5  # [s] [0.01, 100]
    dcmGain: float = 1.5  # [0, 10]
    comGain: float = 0.3  # [0, 5]
    pushForceX: float = 0.0  # [N] [-5000, 5000], world frame, at the torso CoM
    pushForceY: float = 0.0
    pushForceZ: float = 0.0
    pushStart: float = 0.0  # [s] >= 0
    pushDuration: float = 0.0  # [s] [0, 10]
    tiltLimit: float = 0.5236  # [rad] fall criterion (30 deg), (0, pi)
    fallHeight: float = 0.3  # [m] fall criterion: CoM below this above the lowest terrain

    RANGES: ClassVar[dict[str, tuple[float, float]]] = {
        "blockSize": (1e-3, 2.0),
        "blockHeight": (-0.1, 0.1),
        "blockFill": (0.0, 1.0),
        "blocksStartX": (-10.0, 10.0),
        "friction": (0.05, 2.0),
        "timestep": (1e-4, 0.005),
        "substeps": (1, 100),
        "legStiffness": (1e3, 1e7),
        "legDamping": (0.0, 1e5),
        "legForceLimit": (100.0, 1e5),
        "ankleStiffness": (10.0, 1e6),
        "ankleDamping": (0.0, 1e4),
        "ankleTorqueLimit": (1.0, 1e4),
        "forceDamping": (100.0, 1e7),
        "forceTimeConstant": (0.01, 100.0),
        "ankleDampingControl": (1.0, 1e6),
        "ankleTimeConstant": (0.01, 100.0),
        "dcmGain": (0.0, 10.0),
        "comGain": (0.0, 5.0),
        "pushForceX": (-5000.0, 5000.0),
        "pushForceY": (-5000.0, 5000.0),
        "pushForceZ": (-5000.0, 5000.0),
        "pushStart": (0.0, 1e6),
        "pushDuration": (0.0, 10.0),
        "tiltLimit": (1e-3, math.pi),
        "fallHeight": (0.0, 2.0),
    }

    def validate(self):
        """Raise ValueError naming the first parameter outside its range."""
        for name, (lo, hi) in self.RANGES.items():
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and lo <= v <= hi):
                raise ValueError(f"parameter `{name}` = {v!r}: must be in [{lo}, {hi}]")
        if self.terrain not in (0, 1, 2):
            raise ValueError(f"parameter `terrain` = {self.terrain!r}: must be 0 (flat), 1 (step) or 2 (blocks)")

    @classmethod
    def names(cls):
        return [f.name for f in fields(cls)]


# ---------------------------------------------------------------------------------------
# MJCF


def terrain_boxes(terrain):
    """Boxes (x0, x1, y0, y1, z_top) over [X_MIN, X_MAX] x [-Y_HALF, Y_HALF] and the base
    height: the plane lies at the lowest terrain height (a plane has no holes), boxes fill
    every cell higher than it. Cells come from the region edges and the block grid;
    neighbours along x of equal height are merged."""
    xs = {X_MIN, X_MAX}
    ys = {-Y_HALF, Y_HALF}
    for x0, x1, y0, y1, _ in terrain.regions:
        xs.update(v for v in (x0, x1) if X_MIN < v < X_MAX)
        ys.update(v for v in (y0, y1) if -Y_HALF < v < Y_HALF)
    if terrain.kind == "blocks":
        s = terrain.block_size
        k0 = math.ceil((X_MIN - terrain.blocks_start_x) / s)
        k1 = math.floor((X_MAX - terrain.blocks_start_x) / s)
        xs.update(terrain.blocks_start_x + k * s for k in range(max(k0, 0), k1 + 1))
        ys.update(k * s for k in range(math.ceil(-Y_HALF / s), math.floor(Y_HALF / s) + 1))
    xs = sorted(v for v in xs if X_MIN <= v <= X_MAX)
    ys = sorted(v for v in ys if -Y_HALF <= v <= Y_HALF)
    heights = [[terrain.height(0.5 * (xa + xb), 0.5 * (ya + yb)) for xa, xb in pairwise(xs)] for ya, yb in pairwise(ys)]
    base = min(0.0, min(min(row) for row in heights))
    boxes = []
    for j, row in enumerate(heights):
        i = 0
        while i < len(row):
            h = row[i]
            k = i
            while k + 1 < len(row) and row[k + 1] == h:
                k += 1
            if h > base:
                boxes.append((xs[i], xs[k + 1], ys[j], ys[j + 1], h))
            i = k + 1
    return base, boxes


def build_mjcf(p, torso_pos, limb_q):
    """MJCF text of the robot standing with its torso at ``torso_pos`` and slide
    displacements ``limb_q`` (4 x 3), on the terrain of the parameters ``p``."""
    terrain = Terrain(
        int(p.terrain), str(p.steps), int(p.seed), p.blockSize, p.blockHeight, p.blockFill, p.blocksStartX
    )
    base, boxes = terrain_boxes(terrain)
    mu = p.friction
    out = [
        '<mujoco model="MujocoPlant">',
        f'  <option timestep="{p.timestep!r}" integrator="implicitfast" cone="pyramidal"/>',
        "  <default>",
        f'    <geom friction="{mu!r} 0.005 0.0001" solref="0.002 1.5" solimp="0.95 0.99 0.001" condim="3"/>',
        "  </default>",
        "  <worldbody>",
        f'    <geom name="floor" type="plane" pos="0 0 {base!r}" size="0 0 1" contype="1" conaffinity="0"/>',
    ]
    for n, (x0, x1, y0, y1, h) in enumerate(boxes):
        out.append(
            f'    <geom name="block{n}" type="box" pos="{0.5 * (x0 + x1)!r} {0.5 * (y0 + y1)!r} '
            f'{0.5 * (h + base)!r}" size="{0.5 * (x1 - x0)!r} {0.5 * (y1 - y0)!r} {0.5 * (h - base)!r}" '
            'contype="1" conaffinity="0"/>'
        )
    tx, ty, tz = (float(v) for v in torso_pos)
    out += [
        f'    <body name="torso" pos="{tx!r} {ty!r} {tz!r}">',
        '      <freejoint name="root"/>',
        (
            f'      <inertial pos="0 0 0" mass="{TORSO_MASS!r}" diaginertia="{TORSO_INERTIA[0]!r} '
            f'{TORSO_INERTIA[1]!r} {TORSO_INERTIA[2]!r}"/>'
        ),
        (
            '      <geom name="torsoGeom" type="box" size="0.12 0.18 0.3" pos="0 0 0.1" mass="0" '
            'contype="0" conaffinity="1"/>'
        ),
    ]
    for i, limb in enumerate(LIMBS):
        hx, hy, hz = HIPS[i]
        qx, qy, qz = (float(v) for v in limb_q[i])
        out.append(f'      <body name="{limb}" pos="{hx + qx!r} {hy + qy!r} {hz + qz!r}">')
        for a, axis in zip("xyz", ("1 0 0", "0 1 0", "0 0 1"), strict=True):
            out.append(f'        <joint name="{limb}.s{a}" type="slide" axis="{axis}" pos="0 0 0"/>')
        if IS_FOOT[i]:
            out.append(
                f'        <joint name="{limb}.pitch" type="hinge" axis="0 1 0" pos="0 0 {ANKLE_HEIGHT!r}" armature="{ANKLE_ARMATURE!r}"/>'
            )
            out.append(
                f'        <joint name="{limb}.roll" type="hinge" axis="1 0 0" pos="0 0 {ANKLE_HEIGHT!r}" armature="{ANKLE_ARMATURE!r}"/>'
            )
            fx, fy, fz = FOOT_HALF
            out.append(
                f'        <geom name="{limb}Geom" type="box" size="{fx!r} {fy!r} {fz!r}" pos="0 0 {fz!r}" '
                f'mass="{FOOT_MASS!r}" contype="0" conaffinity="1"/>'
            )
        else:
            out.append(
                f'        <geom name="{limb}Geom" type="sphere" size="{HAND_RADIUS!r}" '
                f'pos="0 0 {HAND_RADIUS!r}" mass="{HAND_MASS!r}" contype="0" conaffinity="1"/>'
            )
        out.append("      </body>")
    out += ["    </body>", "  </worldbody>", "  <actuator>"]
    kp, kv, fl = p.legStiffness, p.legDamping, p.legForceLimit
    # slides first (ctrl[0:12] in limb order x, y, z), then the ankles (ctrl[12:16])
    for limb in LIMBS:
        for a in "xyz":
            out.append(
                f'    <position name="{limb}.s{a}" joint="{limb}.s{a}" kp="{kp!r}" kv="{kv!r}" '
                f'forcelimited="true" forcerange="{-fl!r} {fl!r}"/>'
            )
    for i, limb in enumerate(LIMBS):
        if IS_FOOT[i]:
            for j in ("pitch", "roll"):
                out.append(
                    f'    <position name="{limb}.{j}" joint="{limb}.{j}" kp="{p.ankleStiffness!r}" '
                    f'kv="{p.ankleDamping!r}" forcelimited="true" '
                    f'forcerange="{-p.ankleTorqueLimit!r} {p.ankleTorqueLimit!r}"/>'
                )
    out += ["  </actuator>", "</mujoco>"]
    return "\n".join(out) + "\n", terrain, base


# ---------------------------------------------------------------------------------------
# The robot


class Inputs:
    """The references a plant step uses (the generator's outputs), numpy arrays."""

    __slots__ = ("com", "com_vel", "force", "moment", "pos", "stance", "vel")

    def __init__(self):
        self.com = np.array([0.0, 0.0, 0.8])
        self.com_vel = np.zeros(3)
        self.pos = np.zeros((4, 3))
        self.vel = np.zeros((4, 3))
        self.force = np.zeros((4, 3))
        self.moment = np.zeros((4, 3))
        self.stance = np.zeros(4, bool)


LIMB_MASS = np.array([FOOT_MASS, FOOT_MASS, HAND_MASS, HAND_MASS])
# limb body CoM above the limb frame origin [m]
LIMB_COM_Z = np.array([FOOT_HALF[2], FOOT_HALF[2], HAND_RADIUS, HAND_RADIUS])
TOTAL_MASS = TORSO_MASS + float(LIMB_MASS.sum())
HIP = np.array(HIPS)


def torso_target(u):
    """Torso position that puts the total CoM on the reference with the limbs at their
    references (desired orientation upright)."""
    limbs = u.pos + np.outer(np.ones(4), [0, 0, 1]) * LIMB_COM_Z[:, None]
    return (TOTAL_MASS * u.com - LIMB_MASS @ limbs) / TORSO_MASS


class Robot:
    """The MuJoCo model, its state and the controller.

    ``fallen`` (latched): the torso tilt (angle of its z axis from the vertical) exceeds
    ``tiltLimit`` (30 deg), or the CoM is less than ``fallHeight`` (0.3 m) above the
    lowest terrain, or the torso touches the terrain.
    ``slips``: communication steps in which a limb carrying more than 20 N moved more than
    2 cm/s horizontally over the step (summed over limbs).
    """

    def __init__(self, p, u):
        p.validate()
        self.p = p
        self.h = p.timestep * p.substeps
        pT = torso_target(u)
        q0 = u.pos - pT - HIP
        xml, self.terrain, self.base = build_mjcf(p, pT, np.zeros((4, 3)))
        self.xml = xml
        self.m = mujoco.MjModel.from_xml_string(xml)
        self.d = mujoco.MjData(self.m)
        m, d = self.m, self.d
        self.torso = m.body("torso").id
        self.limb_body = [m.body(limb).id for limb in LIMBS]
        self.limb_geom = [m.geom(f"{limb}Geom").id for limb in LIMBS]
        self.torso_geom = m.geom("torsoGeom").id
        self.geom_limb = np.full(m.ngeom, -1, int)
        for i, g in enumerate(self.limb_geom):
            self.geom_limb[g] = i
        self.geom_limb[self.torso_geom] = 4
        # qpos / ctrl addresses: slides per limb, ankles per foot
        self.slide_q = np.array([[m.jnt_qposadr[m.joint(f"{limb}.s{a}").id] for a in "xyz"] for limb in LIMBS])
        self.slide_u = np.array([[m.actuator(f"{limb}.s{a}").id for a in "xyz"] for limb in LIMBS])
        self.ankle_q = np.array(
            [[m.jnt_qposadr[m.joint(f"{limb}.{j}").id] for j in ("pitch", "roll")] for limb in LIMBS[:2]]
        )
        self.ankle_u = np.array([[m.actuator(f"{limb}.{j}").id for j in ("pitch", "roll")] for limb in LIMBS[:2]])
        self.kv_over_kp = p.legDamping / p.legStiffness
        assert list(self.slide_u.ravel()) == list(range(12)) and list(self.ankle_u.ravel()) == list(range(12, 16))
        # controller state
        self.dz = np.zeros(4)  # force damping offsets [m]
        self.dth = np.zeros((2, 2))  # ankle damping offsets (pitch, roll) [rad]
        self.t = 0.0
        self.fallen = False
        self.fall_time = math.nan
        self.slips = 0
        self.tilt_max = 0.0
        self.push = np.array([p.pushForceX, p.pushForceY, p.pushForceZ])
        self._f6 = np.zeros(6)
        # measured
        self.force = np.zeros((4, 3))
        self.moment = np.zeros((4, 3))
        self.touching = np.zeros(4, bool)
        self.pos = np.zeros((4, 3))
        # initial posture: the slides at their references; settle 0.3 s on the initial
        # targets so the run starts in equilibrium
        d.qpos[self.slide_q.ravel()] = q0.ravel()
        mujoco.mj_forward(m, d)
        self._set_targets(u, 0.0, settle=True)
        mujoco.mj_step(m, d, nstep=round(0.3 / p.timestep))
        d.time = 0.0
        self._measure()

    # ---- control ------------------------------------------------------------------------
    def _set_targets(self, u, h, settle=False):
        p = self.p
        d = self.d
        if p.stabilizer and not settle:
            self._stabilize(u, h)
        pT = torso_target(u)
        vT = u.com_vel  # limb masses' velocities neglected in the feed-forward
        if p.stabilizer and p.comGain > 0.0:
            c = d.subtree_com[self.torso]
            pT = pT.copy()
            pT[:2] -= p.comGain * (c[:2] - u.com[:2])
        q = u.pos - pT - HIP
        qd = u.vel - vT
        # deflection compensation for limbs carrying a reference force
        q -= u.force / p.legStiffness
        q[:, 2] += self.dz
        # slide targets at the start of the step (velocity feed-forward included) and their
        # rate: the targets ramp over the substeps, one step ahead of the references (the
        # references of time t arrive at t: latency compensation)
        self._ctrl0 = (q + self.kv_over_kp * qd).ravel()
        self._ctrl_rate = qd.ravel()
        d.ctrl[12:16] = self.dth.ravel()
        d.ctrl[:12] = self._ctrl0

    def _stabilize(self, u, h):
        p = self.p
        d = self.d
        stance = u.stance
        # normal force damping control (stance limbs), leak back to 0 otherwise
        err = self.force[:, 2] - u.force[:, 2]
        rate = np.where(stance, err / p.forceDamping, 0.0) - self.dz / p.forceTimeConstant
        self.dz = np.clip(self.dz + h * rate, -0.05, 0.05)
        # DCM feedback: shift of the stance feet's reference CoP
        c = d.subtree_com[self.torso]
        v = d.subtree_linvel[self.torso]
        height = max(u.com[2] - float(np.mean(u.pos[:, 2][stance])) if stance.any() else u.com[2], 0.2)
        omega = math.sqrt(G / height)
        shift = p.dcmGain * ((c[:2] - u.com[:2]) + (v[:2] - u.com_vel[:2]) / omega)
        n = math.hypot(shift[0], shift[1])
        if n > 0.05:
            shift *= 0.05 / n
        # ankle moment damping control (stance feet)
        for i in range(2):
            if stance[i]:
                fz = u.force[i, 2]
                tx_ref = u.moment[i, 0] + shift[1] * fz
                ty_ref = u.moment[i, 1] - shift[0] * fz
                e_pitch = self.moment[i, 1] - ty_ref
                e_roll = self.moment[i, 0] - tx_ref
                self.dth[i, 0] += h * (e_pitch / p.ankleDampingControl - self.dth[i, 0] / p.ankleTimeConstant)
                self.dth[i, 1] += h * (e_roll / p.ankleDampingControl - self.dth[i, 1] / p.ankleTimeConstant)
            else:
                self.dth[i] -= h * self.dth[i] / p.ankleTimeConstant
        np.clip(self.dth, -0.3, 0.3, out=self.dth)

    # ---- measurement --------------------------------------------------------------------
    def _measure(self):
        m, d = self.m, self.d
        mujoco.mj_subtreeVel(m, d)
        acc = [[0.0] * 6 for _ in range(4)]  # force, moment per limb
        touching = [False] * 4
        torso_hit = False
        self.pos = d.xpos[self.limb_body].copy()
        n = d.ncon
        if n:
            con = d.contact
            g1 = con.geom1[:n].tolist()
            g2 = con.geom2[:n].tolist()
            frames = con.frame[:n].tolist()
            cpos = con.pos[:n].tolist()
            limb_pos = self.pos.tolist()
            geom_limb = self.geom_limb
            f6 = self._f6
            for k in range(n):
                i = geom_limb[g2[k]]
                sign = 1.0
                if i < 0:
                    i = geom_limb[g1[k]]
                    sign = -1.0
                    if i < 0:
                        continue
                if i == 4:
                    torso_hit = True
                    continue
                mujoco.mj_contactForce(m, d, k, f6)
                fn, f1, f2 = f6[0] * sign, f6[1] * sign, f6[2] * sign
                fr = frames[k]
                # world force = frame^T f (the frame's rows are the normal and tangents)
                fx = fr[0] * fn + fr[3] * f1 + fr[6] * f2
                fy = fr[1] * fn + fr[4] * f1 + fr[7] * f2
                fz = fr[2] * fn + fr[5] * f1 + fr[8] * f2
                p = cpos[k]
                o = limb_pos[i]
                rx, ry, rz = p[0] - o[0], p[1] - o[1], p[2] - o[2]
                a = acc[i]
                a[0] += fx
                a[1] += fy
                a[2] += fz
                a[3] += ry * fz - rz * fy
                a[4] += rz * fx - rx * fz
                a[5] += rx * fy - ry * fx
                touching[i] = True
        w = np.array(acc)
        self.force, self.moment = w[:, :3], w[:, 3:]
        self.touching = np.array(touching)
        c = d.subtree_com[self.torso]
        R = d.xmat[self.torso].reshape(3, 3)
        tilt = math.acos(max(-1.0, min(1.0, R[2, 2])))
        self.tilt = tilt
        self.tilt_max = max(self.tilt_max, tilt)
        if not self.fallen and (tilt > self.p.tiltLimit or c[2] - self.base < self.p.fallHeight or torso_hit):
            self.fallen = True
            self.fall_time = float(self.t)

    def step(self, u, h):
        """Advance by one communication step ``h`` (must be substeps x timestep) with the
        references ``u`` (the generator's outputs at the start of the step)."""
        p = self.p
        if abs(h - self.h) > 1e-9:
            raise ValueError(f"communication step {h} s: this plant steps {p.substeps} x {p.timestep} s = {self.h} s")
        self._set_targets(u, h)
        d = self.d
        t0, t1 = p.pushStart, p.pushStart + p.pushDuration
        if p.pushDuration > 0.0 and t0 - 1e-9 <= self.t < t1 - 1e-9:
            d.xfrc_applied[self.torso, :3] = self.push
        else:
            d.xfrc_applied[self.torso, :3] = 0.0
        ctrl = d.ctrl
        c0, rate = self._ctrl0, self._ctrl_rate
        dt = p.timestep
        m = self.m
        for j in range(1, p.substeps + 1):
            ctrl[:12] = c0 + (j * dt) * rate
            mujoco.mj_step(m, d)
        self.t += h
        before = self.pos
        self._measure()
        # slips: a loaded limb whose frame moved over the step faster than 2 cm/s horizontally
        moved = self.pos[:, :2] - before[:, :2]
        speed2 = (moved[:, 0] ** 2 + moved[:, 1] ** 2) / (h * h)
        self.slips += int(np.count_nonzero(self.touching & (self.force[:, 2] > 20.0) & (speed2 > 0.02**2)))
        if not np.all(np.isfinite(d.qpos)):
            raise FloatingPointError(f"MuJoCo state is not finite at t = {self.t:.3f} s")

    # ---- outputs ------------------------------------------------------------------------
    def com(self):
        return self.d.subtree_com[self.torso].copy()

    def com_vel(self):
        return self.d.subtree_linvel[self.torso].copy()

    def rpy(self):
        """Torso roll, pitch, yaw [rad] (ZYX Euler angles)."""
        R = self.d.xmat[self.torso].reshape(3, 3)
        roll = math.atan2(R[2, 1], R[2, 2])
        pitch = math.asin(max(-1.0, min(1.0, -R[2, 0])))
        yaw = math.atan2(R[1, 0], R[0, 0])
        return roll, pitch, yaw
