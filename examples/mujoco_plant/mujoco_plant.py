"""MujocoPlant: a dynamics plant for MultiContactCoM, simulated by MuJoCo (pythonfmu FMU).

Built by ``build_mujoco_plant.py`` into ``target/fmu/MujocoPlant.fmu`` (this script plus
``mjplant_robot.py`` and the kinematic plant's ``robot_plant.py`` for the terrain). The
host process needs the ``mujoco`` and ``numpy`` packages (pythonfmu runs in the host's
interpreter). The model, the position control and the stabilizer are described in
``mjplant_robot.py``; the whole-body controller and stabilizer stay outside the generator.

Interface (a superset of RobotPlant's, so the kinematic plant's connection table applies):

* inputs, per limb ``<limb>`` in leftFoot, rightFoot, leftHand, rightHand:
  ``<limb>.ref.position.{x,y,z}``, ``<limb>.ref.velocity.{x,y,z}``,
  ``<limb>.ref.force.{x,y,z}``, ``<limb>.ref.moment.{x,y,z}`` (the generator's limb
  outputs), ``<limb>.ref.inContact`` (Boolean); ``com.ref.{x,y,z}``,
  ``comVel.ref.{x,y,z}`` (the generator's CoM);
* outputs, per limb: ``<limb>.position.*`` (measured, world frame: forward kinematics of
  the limb frame), ``<limb>.force.*`` / ``<limb>.moment.*`` (contact wrench from MuJoCo's
  contact forces, world frame, moment about ``<limb>.position``), ``<limb>.touching``;
  ``com.*`` / ``comVel.*`` (total CoM), ``torso.{roll,pitch,yaw}`` and ``torso.tilt``
  [rad], ``fallen`` (Boolean, latched), ``fallTime`` [s], ``slips`` (Integer);
* parameters: those of :class:`mjplant_robot.Params` (terrain as the kinematic plant's,
  friction, MuJoCo step, gains, push force / start / duration, fall criterion).

A bad parameter or a non-finite input is reported through the FMI logger with its name and
range and the call fails (pythonfmu makes that fmi2Fatal for the instance).
"""

import math

from pythonfmu import Boolean, DefaultExperiment, Fmi2Causality, Fmi2Variability, Integer, Real, String
from pythonfmu.enums import Fmi2Status

# the FMI side shared with the kinematic plant (this FMU carries robot_plant.py)
from robot_plant import PlantSlave

LIMBS = ("leftFoot", "rightFoot", "leftHand", "rightHand")
AXES = ("x", "y", "z")
WHAT_IN = ("position", "velocity", "force", "moment")
# Real inputs: per limb 4 x 3 (WHAT_IN), then com.ref (3), comVel.ref (3).
N_IN = 12 * len(LIMBS) + 6
# Real outputs: per limb position, force, moment (9), then com (3), comVel (3), torso
# roll, pitch, yaw, tilt (4), fallTime (1).
N_OUT = 9 * len(LIMBS) + 11

PARAM_DOC = {
    "terrain": "Terrain: 0 = flat (z = 0), 1 = step regions of `steps`, 2 = seeded random blocks (+ `steps`).",
    "steps": "Raised/lowered regions 'x0 x1 y0 y1 dz; ...' [m] (as RobotPlant).",
    "seed": "Seed of the random blocks (RobotPlant's generator: same terrain for the same seed).",
    "blockSize": "Edge of the square block cells [m], (0, 2].",
    "blockHeight": "Height of a random block [m], [-0.1, 0.1].",
    "blockFill": "Probability that a cell holds a block, [0, 1].",
    "blocksStartX": "Blocks only for x >= blocksStartX [m].",
    "friction": "Friction coefficient mu of every contact, [0.05, 2].",
    "timestep": "MuJoCo time step [s], [1e-4, 0.005]; the communication step must be substeps x timestep.",
    "substeps": "mj_step calls per communication step, [1, 100].",
    "legStiffness": "kp of the limb slides' position actuators [N/m], [1e3, 1e7].",
    "legDamping": "kv of the limb slides' position actuators [N.s/m], [0, 1e5].",
    "legForceLimit": "Force limit of a limb slide [N], [100, 1e5].",
    "ankleStiffness": "kp of the ankle position actuators (compliance) [N.m/rad], [10, 1e6].",
    "ankleDamping": "kv of the ankle position actuators [N.m.s/rad], [0, 1e4].",
    "ankleTorqueLimit": "Ankle torque limit [N.m], [1, 1e4].",
    "stabilizer": "Stabilizer on (force / ankle damping control, DCM and CoM feedback).",
    "forceDamping": "D_f of the normal force damping control [N.s/m], [100, 1e7].",
    "forceTimeConstant": "Leak time constant of the force damping control [s], [0.01, 100].",
    "ankleDampingControl": "D of the ankle moment damping control [N.m.s/rad], [1, 1e6].",
    "ankleTimeConstant": "Leak time constant of the ankle damping control [s], [0.01, 100].",
    "dcmGain": "DCM feedback gain on the stance feet's CoP, [0, 10].",
    "comGain": "CoM position feedback gain on the torso target, [0, 5].",
    "pushForceX": "Push force on the torso CoM, world x [N], [-5000, 5000].",
    "pushForceY": "Push force on the torso CoM, world y [N], [-5000, 5000].",
    "pushForceZ": "Push force on the torso CoM, world z [N], [-5000, 5000].",
    "pushStart": "Start of the push [s], >= 0.",
    "pushDuration": "Duration of the push [s], [0, 10] (0 = no push).",
    "tiltLimit": "Fall criterion: torso tilt above this [rad], (0, pi] (default 30 deg).",
    "fallHeight": "Fall criterion: CoM less than this above the lowest terrain [m], [0, 2].",
}


class MujocoPlant(PlantSlave):
    """A legged robot in MuJoCo with position-controlled limbs and a stabilizer."""

    author = "multicontact-com examples"
    description = (
        "Dynamics plant for MultiContactCoM: a 65 kg legged robot in MuJoCo, position-controlled "
        "limbs following the generator's references, a stabilizer, MuJoCo contacts on flat, "
        "step or random-block terrain."
    )
    default_experiment = DefaultExperiment(start_time=0.0, step_size=0.005)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        import mjplant_robot as mr

        self._mr = mr
        defaults = mr.Params()
        self._param_names = mr.Params.names()
        for name in self._param_names:
            setattr(self, name, getattr(defaults, name))
        self._u = [0.0] * N_IN
        self._perm = {}
        self._stance = [False] * len(LIMBS)
        self._y = [0.0] * N_OUT
        self._touching = [False] * len(LIMBS)
        self._fallen = False
        self.slips = 0
        self._robot = None
        self._in_init = False
        par = Fmi2Causality.parameter
        fixed = Fmi2Variability.fixed
        for name in self._param_names:
            v = getattr(defaults, name)
            kind = (
                String
                if isinstance(v, str)
                else Boolean
                if isinstance(v, bool)
                else Integer
                if isinstance(v, int)
                else Real
            )
            self.register_variable(kind(name, causality=par, variability=fixed, description=PARAM_DOC[name]))
        self._u_vrs = []
        k = 0
        for limb in LIMBS:
            for what in WHAT_IN:
                for ax in AXES:
                    self._u_vrs.append(
                        self._register_in(
                            f"{limb}.ref.{what}.{ax}",
                            k,
                            (f"Reference {what} of the {limb} (generator output {limb}.{what}.{ax})."),
                        )
                    )
                    k += 1
        for pre, gen in (("com.ref", "com"), ("comVel.ref", "comVel")):
            for ax in AXES:
                self._u_vrs.append(self._register_in(f"{pre}.{ax}", k, f"Generator output {gen}.{ax}."))
                k += 1
        self._b_vrs = [self._register_bool_in(i, limb) for i, limb in enumerate(LIMBS)]
        self._y_vrs = []
        k = 0
        for limb in LIMBS:
            for what, desc in (
                ("position", "Measured position of the {limb} frame (world) [m]"),
                ("force", "Contact force on the {limb} (world frame) [N]"),
                ("moment", "Contact moment on the {limb} about its position (world frame) [N.m]"),
            ):
                for ax in AXES:
                    self._y_vrs.append(
                        self._register_out(f"{limb}.{what}.{ax}", k, desc.format(limb=limb) + f", {ax}.")
                    )
                    k += 1
        for name, desc in (("com", "Total CoM position [m]"), ("comVel", "Total CoM velocity [m/s]")):
            for ax in AXES:
                self._y_vrs.append(self._register_out(f"{name}.{ax}", k, f"{desc}, {ax}."))
                k += 1
        for name, desc in (
            ("torso.roll", "Torso roll [rad]"),
            ("torso.pitch", "Torso pitch [rad]"),
            ("torso.yaw", "Torso yaw [rad]"),
            ("torso.tilt", "Angle of the torso's z axis from the vertical [rad]"),
            ("fallTime", "Time of the fall [s] (NaN while standing)"),
        ):
            self._y_vrs.append(self._register_out(name, k, desc + "."))
            k += 1
        self._t_vrs = self._register_touching()
        var = Boolean(
            "fallen",
            causality=Fmi2Causality.output,
            variability=Fmi2Variability.discrete,
            getter=lambda: self._fallen,
            description=(
                "The robot has fallen (latched): torso tilt > tiltLimit, CoM lower than fallHeight "
                "above the lowest terrain, or the torso touches the terrain."
            ),
        )
        self.register_variable(var)
        self._t_vrs.append(var.value_reference)
        self._register_slips("Communication steps in which a limb carrying > 20 N slid over its contact at > 2 cm/s.")

    # ---- fast paths for the block transfers a master does every step -----------------
    def set_real(self, vrs, values):
        # A master sets all Real inputs in one call, in the order of its connection table:
        # map that order onto the input layout once, then copy.
        key = tuple(vrs)
        perm = self._perm.get(key)
        if perm is None and len(key) == N_IN and set(key) == set(self._u_vrs):
            where = {vr: k for k, vr in enumerate(self._u_vrs)}
            perm = self._perm[key] = [where[vr] for vr in key]
        if perm is not None:
            u = self._u = [0.0] * N_IN
            for k, v in zip(perm, values):
                u[k] = v
            return
        super().set_real(vrs, values)

    def _boolean_outputs(self):
        return self._touching + [self._fallen]

    # ---- FMI ----------------------------------------------------------------------------
    def _fail(self, error):
        """Log ``error`` through the FMI logger, then raise it (pythonfmu: fmi2Fatal)."""
        self.log(f"{self.instance_name}: {type(error).__name__}: {error}", Fmi2Status.error)
        raise error

    def _params(self):
        mr = self._mr
        kw = {}
        for name in self._param_names:
            default = getattr(mr.Params, name)
            v = getattr(self, name)
            kw[name] = (
                str(v)
                if isinstance(default, str)
                else bool(v)
                if isinstance(default, bool)
                else int(v)
                if isinstance(default, int)
                else float(v)
            )
        return mr.Params(**kw)

    def _inputs(self):
        mr = self._mr
        u = self._u
        total = sum(u)
        if total - total != 0.0:
            for k, v in enumerate(u):
                if not math.isfinite(v):
                    raise ValueError(f"input `{self._input_name(k)}` is not finite ({v})")
        inp = mr.Inputs()
        a = mr.np.array(u[:48]).reshape(4, 4, 3)
        inp.pos = a[:, 0]
        inp.vel = a[:, 1]
        inp.force = a[:, 2]
        inp.moment = a[:, 3]
        inp.com = mr.np.array(u[48:51])
        inp.com_vel = mr.np.array(u[51:54])
        inp.stance = mr.np.array(self._stance, bool)
        return inp

    @staticmethod
    def _input_name(k):
        if k < 48:
            i, r = divmod(k, 12)
            return f"{LIMBS[i]}.ref.{WHAT_IN[r // 3]}.{AXES[r % 3]}"
        return ("com.ref." if k < 51 else "comVel.ref.") + AXES[(k - 48) % 3]

    def _init_outputs(self):
        """In initialization mode the robot is (re)built from the parameters and the
        current inputs (standing on its initial contacts, settled)."""
        try:
            self._robot = self._mr.Robot(self._params(), self._inputs())
        except (ValueError, FloatingPointError) as e:
            self._fail(e)
        self._output()

    def do_step(self, current_time, step_size):
        try:
            if self._robot is None:
                raise RuntimeError("do_step before initialization")
            self._robot.step(self._inputs(), step_size)
        except (ValueError, FloatingPointError, RuntimeError) as e:
            self._fail(e)
        self._output()
        return True

    def _output(self):
        r = self._robot
        y = []
        for i in range(len(LIMBS)):
            y += r.pos[i].tolist()
            y += r.force[i].tolist()
            y += r.moment[i].tolist()
        y += r.com().tolist()
        y += r.com_vel().tolist()
        y += list(r.rpy())
        y.append(r.tilt)
        y.append(r.fall_time)
        self._y = y
        self._touching = [bool(v) for v in r.touching]
        self._fallen = bool(r.fallen)
        self.slips = int(r.slips)
