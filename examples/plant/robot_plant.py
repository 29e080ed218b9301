"""RobotPlant: a minimal robot plant for closed-loop co-simulation with MultiContactCoM.

Exported as an FMI 2.0 Co-Simulation FMU with pythonfmu (a different exporter than the
generator's), see ``build_plant.py``. Standard library only, so any host that has
libpython loaded can run it.

What it models, for the four limbs ``leftFoot``, ``rightFoot``, ``leftHand``,
``rightHand`` (the generator's limbs):

* each limb follows its reference position (the generator's ``<limb>.position.*``
  output) until it meets the terrain; it does not go into the ground: its actual position
  is the reference with the height clamped to the terrain;
* the terrain is a height map, parameter ``terrain``: 0 = flat (z = 0), 1 = step (flat
  plus the rectangular regions of ``steps``), 2 = blocks (seeded random blocks of
  ``blockHeight`` on a grid of ``blockSize`` cells for x >= ``blocksStartX``, each cell
  holding a block with probability ``blockFill``, plus the regions of ``steps``). An
  Integer rather than a String so that every master can set it (fmpy's SSP runner
  cannot set String parameters);
* the height under a foot is the highest terrain point under its sole (centre and the four
  corners of a ``soleLength`` x ``soleWidth`` rectangle turned by the foot's orientation, the
  generator's ``<foot>.orientation.*`` quaternion output: a turned sole touches where its
  corners are); under a hand, the terrain height at the hand's point;
* a limb on the terrain reports a contact wrench (force in the world frame, moment about
  the limb position):
  - while it stands (the generator's ``<limb>.inContact`` is true): the commanded wrench
    (the generator's ``<limb>.force.*`` / ``<limb>.moment.*`` outputs), as a perfect force
    controller would;
  - otherwise (landing or lifting off): a stiff spring-damper on the penetration d of the
    reference below the terrain beyond the depth d0 at which the limb last stood,
    f_z = max(0, k (d - d0) - c v_z) with v_z the reference velocity (the generator's
    ``<limb>.velocity.z``), no tangential force, no moment. A landing limb
    comes from the air (d0 = 0), so an early or late contact arises from the terrain, not
    from a script; a limb lifting off from where it stood, unloaded by the force
    controller, reports no force (d0 is reset when it leaves the terrain);
* zero wrench when the limb does not touch the terrain;
* the CoM follows the generator's CoM reference (exactly, or through a first-order lag of
  time constant ``comTimeConstant``): the whole-body controller and stabilizer of the
  paper are outside this model;
* ``slips`` counts the cycles in which a commanded force of a standing limb left the
  friction pyramid |f_x|, |f_y| <= friction f_z (the force is reported anyway).

Outputs at t + h are computed in ``do_step(t, h)`` from the inputs set at t (a tracking
delay of one communication step), outputs at the start time from the start inputs.
"""

import math

from pythonfmu import Boolean, DefaultExperiment, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real, String
from pythonfmu.enums import Fmi2Status

LIMBS = ("leftFoot", "rightFoot", "leftHand", "rightHand")
FEET = (True, True, False, False)
AXES = ("x", "y", "z")
TERRAIN_KINDS = ("flat", "step", "blocks")  # parameter `terrain` = 0, 1, 2

# Per-limb input block: reference position (3), commanded force (3), commanded moment (3).
IN_PER_LIMB = 9
# Per-limb output block, same layout: actual position (3), contact force (3), contact
# moment (3).
OUT_PER_LIMB = IN_PER_LIMB
N_OUT = OUT_PER_LIMB * len(LIMBS) + 3
# Real inputs: the per-limb blocks, the CoM reference (3), the limbs' vertical reference
# velocities (4), the feet's orientation quaternions (w, x, y, z each; start 1, 0, 0, 0).
FEET_NAMES = ("leftFoot", "rightFoot")
QUAT = ("w", "x", "y", "z")
N_ORIENT = N_OUT + len(LIMBS)
N_IN = N_ORIENT + 4 * len(FEET_NAMES)
IDENTITY = (1.0, 0.0, 0.0, 0.0)

ZERO6 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
LIMB_SLOTS = tuple((i, IN_PER_LIMB * i, FEET[i]) for i in range(len(LIMBS)))
TOUCH_TOL = 1e-12  # [m] a reference this close above the terrain touches it

_MASK64 = (1 << 64) - 1


def _splitmix64(x):
    """One round of SplitMix64 (a well-mixed 64-bit hash)."""
    x = (x + 0x9E3779B97F4A7C15) & _MASK64
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & _MASK64
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & _MASK64
    return x ^ (x >> 31)


def block_uniform(seed, ix, iy):
    """Deterministic uniform number in [0, 1) for grid cell (ix, iy) and a seed."""
    h = _splitmix64(seed & _MASK64)
    h = _splitmix64(h ^ (ix & _MASK64))
    h = _splitmix64(h ^ (iy & _MASK64))
    return (h >> 11) * (1.0 / (1 << 53))


def parse_steps(text):
    """Parse ``steps``: regions ``x0 x1 y0 y1 dz`` separated by ';' (numbers separated by
    spaces or commas). Inside [x0, x1) x [y0, y1) the terrain is raised by dz [m].

    Returns a list of (x0, x1, y0, y1, dz); raises ValueError naming the bad region.
    """
    regions = []
    for k, part in enumerate(text.split(";")):
        part = part.strip()
        if not part:
            continue
        fields = part.replace(",", " ").split()
        if len(fields) != 5:
            raise ValueError(
                f"parameter `steps`, region {k + 1} ({part!r}): expected 5 numbers 'x0 x1 y0 y1 dz', got {len(fields)}"
            )
        try:
            x0, x1, y0, y1, dz = (float(f) for f in fields)
        except ValueError:
            raise ValueError(f"parameter `steps`, region {k + 1} ({part!r}): not a number") from None
        if not all(math.isfinite(v) for v in (x0, x1, y0, y1, dz)):
            raise ValueError(f"parameter `steps`, region {k + 1} ({part!r}): values must be finite")
        if not (x0 < x1 and y0 < y1):
            raise ValueError(f"parameter `steps`, region {k + 1} ({part!r}): needs x0 < x1 and y0 < y1")
        regions.append((x0, x1, y0, y1, dz))
    return regions


class Terrain:
    """Height map z = h(x, y) [m]."""

    def __init__(
        self, kind=0, steps="", seed=0, block_size=0.2, block_height=0.01, block_fill=0.3, blocks_start_x=0.15
    ):
        if kind not in range(len(TERRAIN_KINDS)):
            choices = ", ".join(f"{k} = {n}" for k, n in enumerate(TERRAIN_KINDS))
            raise ValueError(f"parameter `terrain` = {kind!r}: must be one of {choices}")
        kind = TERRAIN_KINDS[kind]
        self.kind = kind
        self.regions = parse_steps(steps)
        if kind == "step" and not self.regions:
            raise ValueError("parameter `terrain` = 1 (step) needs at least one region in parameter `steps`")
        for name, v in (
            ("blockSize", block_size),
            ("blockHeight", block_height),
            ("blockFill", block_fill),
            ("blocksStartX", blocks_start_x),
        ):
            if not math.isfinite(v):
                raise ValueError(f"parameter `{name}` = {v}: must be finite")
        if kind == "blocks":
            if not block_size > 0.0:
                raise ValueError(f"parameter `blockSize` = {block_size}: must be > 0")
            if not 0.0 <= block_fill <= 1.0:
                raise ValueError(f"parameter `blockFill` = {block_fill}: must be in [0, 1]")
        self.seed = int(seed)
        self.block_size = block_size
        self.block_height = block_height
        self.block_fill = block_fill
        self.blocks_start_x = blocks_start_x
        self._cells = {}

    def block_cell(self, x, y):
        """Grid cell (ix, iy) of the point; cells start at x = blocksStartX."""
        s = self.block_size
        return math.floor((x - self.blocks_start_x) / s), math.floor(y / s)

    def block_at(self, x, y):
        """Height of the random blocks at (x, y) (0 outside the block area)."""
        if self.kind != "blocks" or x < self.blocks_start_x:
            return 0.0
        cell = self.block_cell(x, y)
        h = self._cells.get(cell)
        if h is None:
            u = block_uniform(self.seed, cell[0], cell[1])
            h = self.block_height if u < self.block_fill else 0.0
            self._cells[cell] = h
        return h

    def max_height(self):
        """An upper bound of the terrain height [m]."""
        top = max(self.block_height, 0.0) if self.kind == "blocks" else 0.0
        return top + sum(max(r[4], 0.0) for r in self.regions)

    def height(self, x, y):
        """Terrain height at (x, y) [m]."""
        h = self.block_at(x, y)
        for x0, x1, y0, y1, dz in self.regions:
            if x0 <= x < x1 and y0 <= y < y1:
                h += dz
        return h

    def height_under(self, x, y, half_length, half_width, q=IDENTITY):
        """Highest terrain point under a (2 half_length) x (2 half_width) sole at (x, y)
        (centre and corners), the sole turned by the unit quaternion ``q`` = (w, x, y, z)
        (its corners projected on the ground); a point when both halves are 0."""
        h = self.height(x, y)
        if half_length > 0.0 or half_width > 0.0:
            if q == IDENTITY:
                for sx in (-half_length, half_length):
                    for sy in (-half_width, half_width):
                        h = max(h, self.height(x + sx, y + sy))
                return h
            w, qx, qy, qz = q
            # First two rows of the rotation matrix of q.
            r00, r01 = 1.0 - 2.0 * (qy * qy + qz * qz), 2.0 * (qx * qy - w * qz)
            r10, r11 = 2.0 * (qx * qy + w * qz), 1.0 - 2.0 * (qx * qx + qz * qz)
            for sx in (-half_length, half_length):
                for sy in (-half_width, half_width):
                    h = max(h, self.height(x + r00 * sx + r01 * sy, y + r10 * sx + r11 * sy))
        return h


class PlantSlave(Fmi2Slave):
    """The FMI side that this project's plant slaves share (:class:`RobotPlant`, and the
    MuJoCo plant's ``MujocoPlant``, whose FMU carries this module): Real inputs in the list
    ``_u``, the limbs' ``<limb>.ref.inContact`` in ``_stance``, Real outputs in ``_y``,
    ``<limb>.touching`` in ``_touching``, each variable registered with its index; the
    Real output block and ``slips`` that a master reads every step answered from them;
    in initialization mode the outputs follow the current parameters and inputs (the
    subclass's ``_init_outputs``)."""

    # ---- registration helpers -------------------------------------------------------
    def _register_in(self, name, k, desc):
        def get(k=k):
            return self._u[k]

        def put(v, k=k):
            self._u[k] = float(v)

        var = Real(
            name,
            causality=Fmi2Causality.input,
            variability=Fmi2Variability.continuous,
            description=desc,
            getter=get,
            setter=put,
        )
        self.register_variable(var)
        return var.value_reference

    def _register_bool_in(self, i, limb):
        def get(i=i):
            return self._stance[i]

        def put(v, i=i):
            self._stance[i] = bool(v)

        var = Boolean(
            f"{limb}.ref.inContact",
            causality=Fmi2Causality.input,
            variability=Fmi2Variability.discrete,
            getter=get,
            setter=put,
            description=f"The {limb} stands (generator output {limb}.inContact).",
        )
        self.register_variable(var)
        return var.value_reference

    def _register_out(self, name, k, desc):
        var = Real(
            name,
            causality=Fmi2Causality.output,
            variability=Fmi2Variability.continuous,
            description=desc,
            getter=(lambda k=k: self._y[k]),
        )
        self.register_variable(var)
        return var.value_reference

    def _register_touching(self):
        """The ``<limb>.touching`` outputs; returns their value references."""
        vrs = []
        for i, limb in enumerate(LIMBS):
            var = Boolean(
                f"{limb}.touching",
                causality=Fmi2Causality.output,
                variability=Fmi2Variability.discrete,
                description=f"The {limb} touches the terrain.",
                getter=(lambda i=i: self._touching[i]),
            )
            self.register_variable(var)
            vrs.append(var.value_reference)
        return vrs

    def _register_slips(self, description):
        """The Integer output ``slips`` (attribute ``slips``)."""
        var = Integer(
            "slips", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete, description=description
        )
        self.register_variable(var)
        self._slips_vr = [var.value_reference]

    # ---- fast paths for the block transfers a master does every step -----------------
    def _outputs(self, vrs, block_vrs, block, other):
        """``block()`` when ``vrs`` is the block a master reads every step, else
        ``other(vrs)``; in initialization mode computed from the current inputs first."""
        if self._in_init:
            self._init_outputs()
        return block() if vrs == block_vrs else other(vrs)

    def get_real(self, vrs):
        return self._outputs(vrs, self._y_vrs, lambda: self._y, super().get_real)

    def get_integer(self, vrs):
        return self._outputs(vrs, self._slips_vr, lambda: [self.slips], super().get_integer)

    def get_boolean(self, vrs):
        return self._outputs(vrs, self._t_vrs, self._boolean_outputs, super().get_boolean)

    def _boolean_outputs(self):
        """The Boolean outputs of ``_t_vrs``: ``<limb>.touching``."""
        return self._touching

    def set_boolean(self, vrs, values):
        if vrs == self._b_vrs:
            self._stance = list(values)
            return
        super().set_boolean(vrs, values)

    def enter_initialization_mode(self):
        self._in_init = True

    def exit_initialization_mode(self):
        self._init_outputs()
        self._in_init = False


class RobotPlant(PlantSlave):
    """Limbs that follow their references onto a height-map terrain, with contact wrenches."""

    author = "multicontact-com examples"
    description = (
        "Robot plant for MultiContactCoM: four limbs follow their reference positions until "
        "they meet a height-map terrain (flat, steps, seeded random blocks); spring-damper "
        "contact wrench while landing, the commanded wrench while standing; the CoM follows "
        "its reference."
    )
    default_experiment = DefaultExperiment(start_time=0.0, step_size=0.005)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        # ---- parameters --------------------------------------------------------------
        self.terrain = 0
        self.steps = ""
        self.seed = 0
        self.blockSize = 0.2
        self.blockHeight = 0.01
        self.blockFill = 0.3
        self.blocksStartX = 0.15
        self.soleLength = 0.24
        self.soleWidth = 0.14
        self.stiffness = 2.0e5
        self.damping = 2.0e3
        self.friction = 0.7
        self.comTimeConstant = 0.0
        # ---- signals ---------------------------------------------------------------
        self._u = [0.0] * N_IN  # real inputs, see IN_PER_LIMB
        for f in range(len(FEET_NAMES)):
            self._u[N_ORIENT + 4 * f] = 1.0  # identity orientation
        self._stance = [False] * len(LIMBS)  # <limb>.ref.inContact
        self._y = [0.0] * N_OUT  # real outputs, see OUT_PER_LIMB
        self._touching = [False] * len(LIMBS)
        self.slips = 0
        self._rest = [0.0] * len(LIMBS)  # penetration d0 while last standing [m]
        self._geo = [(math.nan, math.nan, 0.0, IDENTITY)] * len(LIMBS)  # (x, y, height, q) per limb
        self._ground = None
        self._z_top = 0.0
        self._in_init = False

        par = Fmi2Causality.parameter
        fixed = Fmi2Variability.fixed
        self.register_variable(
            Integer(
                "terrain",
                causality=par,
                variability=fixed,
                description=(
                    "Terrain kind: 0 = flat (z = 0), 1 = step (flat + the regions of `steps`), "
                    "2 = blocks (seeded random blocks + the regions of `steps`)."
                ),
            )
        )
        self.register_variable(
            String(
                "steps",
                causality=par,
                variability=fixed,
                description=(
                    "Raised/lowered regions 'x0 x1 y0 y1 dz; ...' [m]: inside [x0,x1) x [y0,y1) the "
                    "terrain height changes by dz (any terrain kind)."
                ),
            )
        )
        self.register_variable(
            Integer("seed", causality=par, variability=fixed, description="Seed of the random blocks.")
        )
        for name, desc in (
            ("blockSize", "Edge of the square grid cells of the random blocks [m]."),
            ("blockHeight", "Height of a random block [m] (the paper: 1 cm)."),
            ("blockFill", "Probability that a grid cell holds a block, in [0, 1]."),
            ("blocksStartX", "Random blocks only for x >= blocksStartX [m] (flat start area)."),
            ("soleLength", "Sole length of the feet for the terrain contact (x) [m]; 0 = point."),
            ("soleWidth", "Sole width of the feet for the terrain contact (y) [m]; 0 = point."),
            ("stiffness", "Contact stiffness k of the landing spring-damper [N/m]."),
            ("damping", "Contact damping c of the landing spring-damper [N.s/m]."),
            ("friction", "Friction coefficient mu used to count slips (friction pyramid)."),
            ("comTimeConstant", "First-order lag of the CoM behind its reference [s]; 0 = exact."),
        ):
            self.register_variable(Real(name, causality=par, variability=fixed, description=desc))

        self._u_vrs = []
        for i, limb in enumerate(LIMBS):
            b = IN_PER_LIMB * i
            for k, what in enumerate(("position", "force", "moment")):
                for a, ax in enumerate(AXES):
                    vr = self._register_in(
                        f"{limb}.ref.{what}.{ax}",
                        b + 3 * k + a,
                        (f"Reference {what} of the {limb} (generator output {limb}.{what}.{ax})."),
                    )
                    self._u_vrs.append(vr)
        for a, ax in enumerate(AXES):
            self._u_vrs.append(
                self._register_in(f"com.ref.{ax}", IN_PER_LIMB * len(LIMBS) + a, f"CoM reference (generator com.{ax}).")
            )
        for i, limb in enumerate(LIMBS):
            self._u_vrs.append(
                self._register_in(
                    f"{limb}.ref.velocity.z",
                    N_OUT + i,
                    f"Vertical reference velocity of the {limb} (generator output {limb}.velocity.z).",
                )
            )
        for f, foot in enumerate(FEET_NAMES):
            for c, comp in enumerate(QUAT):
                self._u_vrs.append(
                    self._register_in(
                        f"{foot}.ref.orientation.{comp}",
                        N_ORIENT + 4 * f + c,
                        f"Reference orientation of the {foot} as a unit quaternion, {comp} (generator output "
                        f"{foot}.orientation.{comp}; start: upright, no yaw): turns the sole for the terrain contact.",
                    )
                )
        self._b_vrs = []
        for i, limb in enumerate(LIMBS):
            self._b_vrs.append(self._register_bool_in(i, limb))

        self._y_vrs = []
        for i, limb in enumerate(LIMBS):
            b = OUT_PER_LIMB * i
            for k, (what, desc) in enumerate(
                (
                    ("position", "Actual position of the {limb} [m], {ax}."),
                    ("force", "Contact force on the {limb} (world frame) [N], {ax}."),
                    ("moment", "Contact moment on the {limb} about its position (world frame) [N.m], {ax}."),
                )
            ):
                for a, ax in enumerate(AXES):
                    self._y_vrs.append(
                        self._register_out(f"{limb}.{what}.{ax}", b + 3 * k + a, desc.format(limb=limb, ax=ax))
                    )
        for a, ax in enumerate(AXES):
            self._y_vrs.append(
                self._register_out(f"com.{ax}", OUT_PER_LIMB * len(LIMBS) + a, f"Plant CoM position [m], {ax}.")
            )
        self._t_vrs = self._register_touching()
        self._register_slips("Cycles in which a standing limb's commanded force left the friction pyramid.")
        self._n_u = len(self._u_vrs)

    # ---- fast paths for the block transfers a master does every step -----------------
    def set_real(self, vrs, values):
        if vrs == self._u_vrs:
            self._u = values  # a fresh list of floats from the FMI wrapper
            return
        super().set_real(vrs, values)

    # ---- FMI ----------------------------------------------------------------------------
    def _fail(self, error):
        """Report ``error`` through the FMI logger, then raise it. pythonfmu turns an
        exception into fmi2Fatal and frees the Python object (the instance is dead: a
        master must not call it again, not even fmi2FreeInstance); it does not pass the
        exception's text to the logger, but it does flush the log queue first."""
        self.log(f"{self.instance_name}: {error}", Fmi2Status.error)
        raise error

    def _init_outputs(self):
        """In initialization mode, outputs follow the current parameters and inputs."""
        try:
            self._setup()
            self._update(0.0, init=True)
        except ValueError as e:
            self._fail(e)

    def _setup(self):
        for name in (
            "blockSize",
            "blockHeight",
            "blockFill",
            "blocksStartX",
            "soleLength",
            "soleWidth",
            "stiffness",
            "damping",
            "friction",
            "comTimeConstant",
        ):
            v = float(getattr(self, name))
            if not math.isfinite(v):
                raise ValueError(f"parameter `{name}` = {v}: must be finite")
            setattr(self, name, v)
        for name in ("soleLength", "soleWidth", "stiffness", "damping", "friction", "comTimeConstant"):
            if getattr(self, name) < 0.0:
                raise ValueError(f"parameter `{name}` = {getattr(self, name)}: must be >= 0")
        if not self.stiffness > 0.0:
            raise ValueError(f"parameter `stiffness` = {self.stiffness}: must be > 0")
        self._ground = Terrain(
            int(self.terrain),
            str(self.steps),
            int(self.seed),
            self.blockSize,
            self.blockHeight,
            self.blockFill,
            self.blocksStartX,
        )
        self._z_top = self._ground.max_height() + TOUCH_TOL

    def do_step(self, current_time, step_size):
        try:
            if not step_size > 0.0:
                raise ValueError(f"communication step {step_size} s: must be > 0")
            self._update(step_size, init=False)
        except ValueError as e:
            self._fail(e)
        return True

    def _reject_inputs(self):
        """Raise ValueError naming the first non-finite real input."""
        for k, v in enumerate(self._u):
            if not math.isfinite(v):
                if k < IN_PER_LIMB * len(LIMBS):
                    i, r = divmod(k, IN_PER_LIMB)
                    what = ("position", "force", "moment")[r // 3]
                    name = f"{LIMBS[i]}.ref.{what}.{AXES[r % 3]}"
                elif k < N_OUT:
                    name = f"com.ref.{AXES[k - IN_PER_LIMB * len(LIMBS)]}"
                elif k < N_ORIENT:
                    name = f"{LIMBS[k - N_OUT]}.ref.velocity.z"
                else:
                    f, c = divmod(k - N_ORIENT, 4)
                    name = f"{FEET_NAMES[f]}.ref.orientation.{QUAT[c]}"
                raise ValueError(f"input `{name}` is not finite ({v})")

    def _update(self, h, init):
        u = self._u
        total = sum(u)
        if total - total != 0.0:  # a NaN or an infinity among the inputs
            self._reject_inputs()
        # Outputs have the layout of the inputs (position, force, moment per limb, then the
        # CoM): start from a copy (a free limb keeps its reference position, a standing one
        # reports the commanded wrench) and patch what the terrain changes.
        y = u[:N_OUT]
        touching = self._touching
        standing = self._stance
        rest = self._rest
        geo = self._geo
        z_top = self._z_top
        mu = self.friction
        for i, b, foot in LIMB_SLOTS:
            pz = u[b + 2]
            if pz > z_top:  # above the highest terrain point: free
                touching[i] = False
                rest[i] = 0.0
                y[b + 3 : b + 9] = ZERO6
                continue
            px = u[b]
            py = u[b + 1]
            q = tuple(u[N_ORIENT + 4 * i : N_ORIENT + 4 * i + 4]) if foot else IDENTITY
            g = geo[i]
            if g[0] == px and g[1] == py and g[3] == q:
                zg = g[2]
            else:
                if foot:
                    zg = self._ground.height_under(px, py, 0.5 * self.soleLength, 0.5 * self.soleWidth, q)
                else:
                    zg = self._ground.height(px, py)
                geo[i] = (px, py, zg, q)
            pen = zg - pz
            if pen < -TOUCH_TOL:
                touching[i] = False
                rest[i] = 0.0
                y[b + 3 : b + 9] = ZERO6
                continue
            if pen < 0.0:  # noqa: PLR1730 (hot path: no call)
                pen = 0.0
            touching[i] = True
            y[b + 2] = zg
            if standing[i]:
                rest[i] = pen
                fz = u[b + 5]
                lim = mu * fz
                fx = u[b + 3]
                fy = u[b + 4]
                if (fx > lim or -fx > lim or fy > lim or -fy > lim) and not init:
                    self.slips += 1
            else:
                fz = self.stiffness * (pen - rest[i]) - self.damping * u[N_OUT + i]
                y[b + 3 : b + 9] = (0.0, 0.0, fz if fz > 0.0 else 0.0, 0.0, 0.0, 0.0)  # noqa: FURB136
        tau = self.comTimeConstant
        if tau > 0.0 and not init:
            g = 1.0 - math.exp(-h / tau)
            last = self._y
            for a in range(N_OUT - 3, N_OUT):
                y[a] = last[a] + (u[a] - last[a]) * g
        self._y = y
