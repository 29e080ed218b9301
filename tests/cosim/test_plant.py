"""RobotPlant.fmu (pythonfmu) on its own in fmpy: terrain, contact wrench model, CoM,
slips, bad parameters and inputs."""

import math
import random

import pytest
from fmpy.validation import validate_fmu

from mcc_cosim.model import FmuError
from mcc_cosim.testing import SteppedPlant, plant_fixture, uncarried_imports

REF_CONTACT = ".ref.inContact"


class Plant(SteppedPlant):
    def __init__(self, path, **params):
        super().__init__(path, **params)
        # the limbs as the plant's modelDescription names them (`<limb>.ref.inContact`)
        self.limbs = [n[: -len(REF_CONTACT)] for n in self.fmu.vars if n.endswith(REF_CONTACT)]

    def ref(self, limb, pos=None, force=None, moment=None, vz=None, standing=None):
        for what, vals in (("position", pos), ("force", force), ("moment", moment)):
            if vals is not None:
                for a, v in zip("xyz", vals, strict=True):
                    self.i.set(f"{limb}.ref.{what}.{a}", v)
        if vz is not None:
            self.i.set(f"{limb}.ref.velocity.z", vz)
        if standing is not None:
            self.i.set(f"{limb}.ref.inContact", standing)

    def out(self, limb, what):
        return tuple(self.i.get(f"{limb}.{what}.{a}") for a in "xyz")


plant = plant_fixture(Plant)


def park_all(p, z=1.0):
    assert len(p.limbs) == 4
    for k, limb in enumerate(p.limbs):
        p.ref(limb, pos=(5.0 + k, 5.0, z), force=(0, 0, 0), moment=(0, 0, 0), vz=0.0, standing=False)


def terrain_height(p, x, y, limb="leftHand"):
    """Put a hand (a point contact) deep below the terrain at (x, y): its actual height is
    the terrain height there."""
    p.ref(limb, pos=(x, y, -1.0))
    p.step()
    assert p.i.get(f"{limb}.touching")
    return p.out(limb, "position")[2]


def test_validates(plant_fmu):
    assert validate_fmu(str(plant_fmu)) == []


def test_the_fmu_carries_every_module_it_imports(plant_fmu):
    # the standard library and pythonfmu (packed by pythonfmu) only: no module of the
    # harness (mcc_cosim) that a host without this checkout would lack
    assert uncarried_imports(plant_fmu) == {}


def test_flat_and_step_terrain(plant):
    p = plant(terrain=1, steps="0.4 0.6 -0.1 0.1 0.02; 1.0,1.5,0,1,-0.03")
    p.init()
    park_all(p)
    assert terrain_height(p, 0.0, 0.0) == 0.0
    assert terrain_height(p, 0.5, 0.0) == pytest.approx(0.02)
    assert terrain_height(p, 0.6, 0.0) == 0.0  # [x0, x1): x1 is outside
    assert terrain_height(p, 0.5, 0.1) == 0.0
    assert terrain_height(p, 1.2, 0.5) == pytest.approx(-0.03)


def test_random_blocks(plant):
    p = plant(terrain=2, seed=7, blockSize=0.1, blockHeight=0.01, blockFill=0.4, blocksStartX=0.15)
    p.init()
    park_all(p)
    rnd = random.Random(1)
    cells = {}
    for _ in range(300):
        x, y = rnd.uniform(0.15, 6.0), rnd.uniform(-3.0, 3.0)
        h = terrain_height(p, x, y)
        assert h in (0.0, 0.01)
        cell = (math.floor((x - 0.15) / 0.1), math.floor(y / 0.1))
        assert cells.setdefault(cell, h) == h  # constant over a cell
    # blocks fill about blockFill of the cells: a binomial(n, 0.4) within 5 sigma
    n = len(cells)
    filled = sum(1 for h in cells.values() if h > 0)
    assert abs(filled - 0.4 * n) < 5 * math.sqrt(n * 0.4 * 0.6), (filled, n)
    # flat before blocksStartX
    assert all(terrain_height(p, x, 0.3 * x) == 0.0 for x in (-1.0, 0.0, 0.1, 0.149))


def test_blocks_depend_on_the_seed(plant):
    heights = []
    for seed in (3, 3, 4):
        p = plant(terrain=2, seed=seed)
        p.init()
        park_all(p)
        heights.append([terrain_height(p, 0.2 + 0.21 * k, 0.1 * (k % 5)) for k in range(40)])
    assert heights[0] == heights[1]
    assert heights[0] != heights[2]


def test_sole_touches_the_highest_point_under_it(plant):
    # a +2 cm region that covers only the front-left corner of a 0.24 x 0.14 sole at (0, 0)
    p = plant(terrain=1, steps="0.1 0.2 0.05 0.2 0.02", soleLength=0.24, soleWidth=0.14)
    p.init()
    park_all(p)
    p.ref("leftFoot", pos=(0.0, 0.0, -1.0))
    p.step()
    assert p.out("leftFoot", "position")[2] == pytest.approx(0.02)


def test_a_turned_sole_touches_where_its_corners_are(plant):
    # A +2 cm region from x = 0.08 on: at (0, 0) the corners (0.12, +-0.07) of an upright
    # sole (0.24 x 0.14) reach it; turned by 90 degrees about z (the generator's orientation
    # quaternion) its corners are at x = +-0.07 and it stands on the floor; turned by 180
    # degrees it reaches the region again.
    p = plant(terrain=1, steps="0.08 0.2 -0.2 0.2 0.02", soleLength=0.24, soleWidth=0.14)
    park_all(p)
    p.init()
    heights = []
    for yaw in (0.0, math.pi / 2, math.pi):
        q = (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))
        for c, v in zip("wxyz", q, strict=True):
            p.i.set(f"leftFoot.ref.orientation.{c}", v)
        p.ref("leftFoot", pos=(0.0, 0.0, -0.5))
        p.step()
        heights.append(p.out("leftFoot", "position")[2])
    assert heights == [pytest.approx(0.02, abs=1e-12), 0.0, pytest.approx(0.02, abs=1e-12)]


def test_landing_spring_damper_standing_wrench_and_lift_off(plant):
    k, c = 1.0e5, 1.0e3
    p = plant(terrain=0, stiffness=k, damping=c, friction=0.5)
    p.init()
    park_all(p)
    # free: above the floor, no force, position = reference
    p.ref("leftFoot", pos=(0.3, 0.1, 0.004), force=(10, 20, 300), moment=(1, 2, 3), vz=-0.2, standing=False)
    p.step()
    assert not p.i.get("leftFoot.touching")
    assert p.out("leftFoot", "force") == (0, 0, 0) and p.out("leftFoot", "moment") == (0, 0, 0)
    assert p.out("leftFoot", "position") == pytest.approx((0.3, 0.1, 0.004))
    # landing: 3 mm into the floor at 0.2 m/s: f_z = k d - c v_z, nothing else
    p.ref("leftFoot", pos=(0.3, 0.1, -0.003))
    p.step()
    assert p.i.get("leftFoot.touching")
    assert p.out("leftFoot", "force") == pytest.approx((0, 0, k * 0.003 + c * 0.2))
    assert p.out("leftFoot", "moment") == (0, 0, 0)
    assert p.out("leftFoot", "position") == pytest.approx((0.3, 0.1, 0.0))  # not into the floor
    # standing: the commanded wrench
    p.ref("leftFoot", vz=0.0, standing=True)
    p.step()
    assert p.out("leftFoot", "force") == pytest.approx((10, 20, 300))
    assert p.out("leftFoot", "moment") == pytest.approx((1, 2, 3))
    assert p.i.get("slips") == 0  # |10|, |20| <= 0.5 * 300
    # lifting off from where it stood: no force
    p.ref("leftFoot", pos=(0.3, 0.1, -0.002), vz=0.2, standing=False)
    p.step()
    assert p.out("leftFoot", "force") == (0, 0, 0)
    # ... but pushing deeper than it stood (3 mm) gives the spring again
    p.ref("leftFoot", pos=(0.3, 0.1, -0.005), vz=0.0)
    p.step()
    assert p.out("leftFoot", "force")[2] == pytest.approx(k * (0.005 - 0.003))


def test_slips_counted_outside_the_friction_pyramid(plant):
    p = plant(terrain=0, friction=0.5)
    p.init()
    park_all(p)
    p.ref("rightFoot", pos=(0, -0.1, 0.0), force=(0, 0, 100), vz=0.0, standing=True)
    p.step()
    p.ref("rightFoot", force=(50.0 + 1e-6, 0, 100))
    p.step()
    p.ref("rightFoot", force=(0, -60.0, 100))
    p.step()
    p.ref("rightFoot", force=(49.0, 49.0, 100))
    p.step()
    assert p.i.get("slips") == 2
    # the force is reported as commanded anyway
    assert p.out("rightFoot", "force") == pytest.approx((49.0, 49.0, 100))


def test_com_follows_its_reference(plant):
    p = plant()
    p.init()
    park_all(p)
    for a, v in zip("xyz", (0.1, -0.2, 0.8), strict=True):
        p.i.set(f"com.ref.{a}", v)
    p.step()
    assert tuple(p.i.get(f"com.{a}") for a in "xyz") == (0.1, -0.2, 0.8)
    tau, h = 0.02, 0.005
    q = plant(comTimeConstant=tau)
    q.init()
    park_all(q)
    q.i.set("com.ref.x", 1.0)
    x = 0.0
    for _ in range(3):
        q.step(h=h)
        x += (1.0 - x) * (1.0 - math.exp(-h / tau))
        assert q.i.get("com.x") == pytest.approx(x, rel=1e-12)


@pytest.mark.parametrize(
    "params, needle",
    [
        ({"terrain": 5}, "parameter `terrain` = 5"),
        ({"terrain": 1}, "needs at least one region in parameter `steps`"),
        ({"terrain": 1, "steps": "0 1 0 1"}, "region 1 ('0 1 0 1'): expected 5 numbers"),
        ({"terrain": 1, "steps": "0 1 0 1 0.1; 1 0 0 1 0.1"}, "region 2 ('1 0 0 1 0.1'): needs x0 < x1"),
        ({"terrain": 1, "steps": "0 1 0 x 0.1"}, "not a number"),
        ({"stiffness": 0.0}, "parameter `stiffness` = 0.0: must be > 0"),
        ({"terrain": 2, "blockFill": 1.5}, "parameter `blockFill` = 1.5"),
        ({"damping": float("nan")}, "parameter `damping` = nan: must be finite"),
    ],
)
def test_bad_parameters_are_rejected_naming_the_cause(plant, params, needle):
    p = plant(**params)
    with pytest.raises(FmuError) as e:
        p.init()
    assert needle in str(e.value), str(e.value)


def test_non_finite_input_is_rejected_naming_it(plant):
    p = plant()
    p.init()
    park_all(p)
    p.i.set("rightHand.ref.moment.y", float("nan"))
    with pytest.raises(FmuError) as e:
        p.step()
    assert "input `rightHand.ref.moment.y` is not finite (nan)" in str(e.value)
