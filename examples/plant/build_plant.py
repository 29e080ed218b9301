"""Build the RobotPlant FMU with pythonfmu: ``target/fmu/RobotPlant.fmu``.

    python examples/plant/build_plant.py [--dest PATH] [--quiet]

(``target`` is $CARGO_TARGET_DIR when set, as for fmu-build.) Packs ``robot_plant.py``
and adds ModelStructure/InitialUnknowns so that the FMU passes fmpy's validator
(:mod:`mcc_cosim.pythonfmu_build`).
"""

import sys

from mcc_cosim import paths, pythonfmu_build

if __name__ == "__main__":
    sys.exit(pythonfmu_build.main("build_plant.py", paths.PLANT_MODULES, paths.FMU_DIR / "RobotPlant.fmu"))
