"""Build the MujocoPlant FMU with pythonfmu: ``target/fmu/MujocoPlant.fmu``.

    python examples/mujoco_plant/build_mujoco_plant.py [--dest PATH]

(``target`` is $CARGO_TARGET_DIR when set.) Packs ``mujoco_plant.py`` (the FMI slave),
``mjplant_robot.py`` (model, control, stabilizer) and the kinematic plant's
``robot_plant.py`` (the terrain) and adds ModelStructure/InitialUnknowns as
``examples/plant/build_plant.py`` does, so the FMU passes fmpy's validator.
"""

import argparse
import os
import sys
import tempfile
import zipfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
PLANT_DIR = REPO / "examples" / "plant"
DEFAULT_DEST = Path(os.environ.get("CARGO_TARGET_DIR") or REPO / "target") / "fmu" / "MujocoPlant.fmu"
sys.path.insert(0, str(PLANT_DIR))
sys.path.insert(0, str(HERE))

from build_plant import add_initial_unknowns


def build(dest=DEFAULT_DEST):
    """Build the FMU at ``dest`` and return its path."""
    try:
        from pythonfmu import FmuBuilder
    except ImportError:
        raise SystemExit("build_mujoco_plant.py: pythonfmu is not installed (pip install -r "
                         "examples/mujoco_plant/requirements.txt)") from None
    dest = Path(dest).resolve()
    dest.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="mujoco_plant_") as tmp:
        raw = Path(tmp) / "MujocoPlant.fmu"
        FmuBuilder.build_FMU(HERE / "mujoco_plant.py", dest=raw,
                             project_files=[HERE / "mjplant_robot.py", PLANT_DIR / "robot_plant.py"])
        part = dest.with_suffix(".fmu.part")
        with zipfile.ZipFile(raw) as src, zipfile.ZipFile(part, "w", zipfile.ZIP_DEFLATED) as out:
            for info in src.infolist():
                data = src.read(info.filename)
                if info.filename == "modelDescription.xml":
                    data = add_initial_unknowns(data)
                out.writestr(info.filename, data)
        part.replace(dest)
    return dest


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dest", default=str(DEFAULT_DEST), help="FMU file to write")
    parser.add_argument("--quiet", action="store_true", help="do not print the FMU path")
    args = parser.parse_args(argv)
    path = build(args.dest)
    from fmpy.validation import validate_fmu

    problems = validate_fmu(str(path))
    if problems:
        print(f"build_mujoco_plant.py: {path} fails validation:", file=sys.stderr)
        for p in problems:
            print("  " + p, file=sys.stderr)
        return 1
    if not args.quiet:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
