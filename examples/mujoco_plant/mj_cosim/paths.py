"""Where the MuJoCo plant's files and results live (overridable by environment variables)."""

import os
from pathlib import Path

from mcc_cosim.paths import FMU_DIR, GENERATOR_FMU, TARGET, generator_fmu, require  # noqa: F401

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[2]

PLANT_FMU = Path(os.environ.get("MUJOCO_PLANT_FMU", FMU_DIR / "MujocoPlant.fmu"))
CONNECTIONS_CSV = REPO / "examples" / "mujoco_plant" / "connections.csv"
OUT_DIR = Path(os.environ.get("MUJOCO_OUT", TARGET / "mujoco"))
PLOTS_DIR = REPO / "docs" / "plots"
BUILD = "python examples/mujoco_plant/build_mujoco_plant.py"
# The plant FMU's modules (mcc_cosim.pythonfmu_build.build): the slave module, then the
# modules it carries in its resources (its model and control; the kinematic plant's terrain).
PLANT_MODULES = ("mujoco_plant", "mjplant_robot", "robot_plant")


def plant_fmu():
    return require(PLANT_FMU, BUILD)
