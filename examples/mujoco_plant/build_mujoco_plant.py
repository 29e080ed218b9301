"""Build the MujocoPlant FMU with pythonfmu: ``target/fmu/MujocoPlant.fmu``.

    python examples/mujoco_plant/build_mujoco_plant.py [--dest PATH] [--quiet]

(``target`` is $CARGO_TARGET_DIR when set.) Packs ``mujoco_plant.py`` (the FMI slave),
``mjplant_robot.py`` (model, control, stabilizer) and the kinematic plant's
``robot_plant.py`` (the terrain, the FMI side both plants share) and adds
ModelStructure/InitialUnknowns as ``examples/plant/build_plant.py`` does, so the FMU
passes fmpy's validator (:mod:`mcc_cosim.pythonfmu_build`).
"""

import sys

from mcc_cosim import pythonfmu_build
from mj_cosim import paths

if __name__ == "__main__":
    sys.exit(pythonfmu_build.main("build_mujoco_plant.py", paths.PLANT_MODULES, paths.FMU_DIR / "MujocoPlant.fmu"))
