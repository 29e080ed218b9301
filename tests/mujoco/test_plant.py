"""MujocoPlant.fmu on its own (fmpy): model description, equilibrium standing, the
terrain geoms against the kinematic plant's height map, the fall criterion, errors."""

import math
import random

import mujoco
import numpy as np
import pytest
from fmpy.validation import validate_fmu

import mjplant_robot as mr
from mcc_cosim.model import Fmu, FmuError
from mcc_cosim.testing import SteppedPlant, plant_fixture, uncarried_imports
from robot_plant import Terrain

LIMBS = mr.LIMBS
STAND = {
    "leftFoot": (0.0, 0.1, 0.0),
    "rightFoot": (0.0, -0.1, 0.0),
    "leftHand": (1.7, 0.25, 0.1),
    "rightHand": (1.7, -0.25, 0.1),
}
WEIGHT = mr.TOTAL_MASS * 9.81


class Plant(SteppedPlant):
    def stand(self):
        """References of the initial double support of the bundled plan."""
        for limb, p in STAND.items():
            foot = limb.endswith("Foot")
            for a, v in zip("xyz", p, strict=True):
                self.i.set(f"{limb}.ref.position.{a}", v)
            self.i.set(f"{limb}.ref.force.z", 0.5 * 65.0 * 9.8 if foot else 0.0)
            self.i.set(f"{limb}.ref.inContact", foot)
        for a, v in zip("xyz", (0.0, 0.0, 0.8), strict=True):
            self.i.set(f"com.ref.{a}", v)

    def vec(self, name):
        return np.array([self.i.get(f"{name}.{a}") for a in "xyz"])


plant = plant_fixture(Plant)


def test_validates(plant_fmu):
    assert validate_fmu(str(plant_fmu)) == []


def test_the_fmu_carries_every_module_it_imports(plant_fmu):
    # its own modules and the kinematic plant's robot_plant.py are packed; the host needs
    # mujoco and numpy, nothing of the harness (mcc_cosim, mj_cosim)
    assert uncarried_imports(plant_fmu, {"mujoco", "numpy"}) == {}


def test_interface_is_a_superset_of_the_kinematic_plants(plant_fmu):
    from mcc_cosim import connections

    fmu = Fmu(plant_fmu)
    try:
        # the core table: the feet's orientation rows are for the kinematic plant only (the
        # MuJoCo feet do not yaw; mj_cosim/connections.py)
        for c in connections.core_table():
            name = c.target_var if c.target == "plant" else c.source_var
            causality = "input" if c.target == "plant" else "output"
            assert fmu.vars[name].causality == causality, name
        for name in ("fallen", "slips", "torso.tilt", "comVel.x", "leftFoot.position.z"):
            assert fmu.vars[name].causality == "output"
    finally:
        fmu.cleanup()


def test_stands_in_equilibrium_on_its_contacts(plant):
    p = plant()
    p.stand()
    p.init()
    p.step(200)  # 1 s
    fz = sum(p.vec(f"{limb}.force")[2] for limb in LIMBS)
    # the contacts carry the weight (MuJoCo's forces, not the references: 65 * 9.81 N)
    assert fz == pytest.approx(WEIGHT, rel=0.005)
    assert p.vec("com") == pytest.approx([0.0, 0.0, 0.8], abs=1e-3)
    assert np.linalg.norm(p.vec("comVel")) < 1e-3
    assert p.i.get("torso.tilt") < math.radians(0.1)
    assert not p.i.get("fallen")
    for limb in ("leftFoot", "rightFoot"):
        assert p.i.get(f"{limb}.touching")
        assert p.vec(f"{limb}.position") == pytest.approx(STAND[limb], abs=1e-3)
        f, m = p.vec(f"{limb}.force"), p.vec(f"{limb}.moment")
        assert f[2] == pytest.approx(0.5 * WEIGHT, rel=0.02)
        # CoP (about the sole centre) inside the sole
        assert abs(m[1] / f[2]) < 0.12 and abs(m[0] / f[2]) < 0.07
    for limb in ("leftHand", "rightHand"):
        assert not p.i.get(f"{limb}.touching")
        assert np.all(p.vec(f"{limb}.force") == 0.0)


def test_a_large_push_fells_it(plant):
    p = plant(pushForceY=600.0, pushStart=0.2, pushDuration=0.3)
    p.stand()
    p.init()
    p.step(100)
    assert not p.i.get("fallen")  # at t = 0.5 s, 0.3 s into the push
    p.step(300)
    assert p.i.get("fallen")
    assert 0.2 < p.i.get("fallTime") < 2.0
    assert p.i.get("torso.tilt") > math.radians(30)


def _ray_height(m, d, x, y):
    geomid = np.zeros(1, np.int32)
    dist = mujoco.mj_ray(m, d, np.array([x, y, 1.0]), np.array([0.0, 0.0, -1.0]), None, 1, -1, geomid)
    return 1.0 - dist


@pytest.mark.parametrize(
    "params",
    [
        {"terrain": 2, "seed": 7, "blockHeight": 0.01},
        {"terrain": 2, "seed": 3, "blockHeight": 0.03, "blockFill": 0.5},
        {"terrain": 1, "steps": "0.15 0.45 -0.25 0 0.02; 0.35 0.85 0 0.25 -0.02"},
    ],
)
def test_terrain_geoms_are_the_kinematic_plants_height_map(params):
    p = mr.Params(**params)
    xml, _, _ = mr.build_mjcf(p, (0.0, 0.0, 0.8), np.zeros((4, 3)))
    ref = Terrain(p.terrain, p.steps, p.seed, p.blockSize, p.blockHeight, p.blockFill, p.blocksStartX)
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    # only the terrain (world body geoms): move the robot far away
    d.qpos[:3] = (100.0, 100.0, 5.0)
    mujoco.mj_forward(m, d)
    rnd = random.Random(1)
    seen = set()
    for _ in range(400):
        x, y = rnd.uniform(-0.9, 5.9), rnd.uniform(-0.9, 0.9)
        # not within 1 mm of a cell edge
        s = p.blockSize
        if min(abs((x - p.blocksStartX) / s - round((x - p.blocksStartX) / s)), abs(y / s - round(y / s))) * s < 1e-3:
            continue
        h = _ray_height(m, d, x, y)
        assert h == pytest.approx(ref.height(x, y), abs=1e-9), (x, y)
        seen.add(round(h, 6))
    assert len(seen) >= 2


def test_bad_parameter_is_named_with_its_range(plant):
    p = plant(friction=-1.0)
    p.stand()
    with pytest.raises(FmuError, match=r"friction.*-1\.0.*\[0\.05, 2\.0\]"):
        p.init()
    p.i.fatal = True  # pythonfmu: the instance is dead after the exception


def test_non_finite_input_is_named(plant):
    p = plant()
    p.stand()
    p.init()
    p.step()
    p.i.set("rightFoot.ref.force.z", math.nan)
    with pytest.raises(FmuError, match=r"rightFoot\.ref\.force\.z.*not finite"):
        p.step()
    p.i.fatal = True


def test_communication_step_must_match_the_substeps(plant):
    p = plant()
    p.stand()
    p.init()
    with pytest.raises(FmuError, match=r"communication step 0\.004 s.*5 x 0\.001 s"):
        p.step(h=0.004)
    p.i.fatal = True
