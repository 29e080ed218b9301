"""Where the FMUs, plans and outputs live (overridable by environment variables)."""

import os
from pathlib import Path

REPO = Path(__file__).resolve().parents[3]
# Cargo's target directory (fmu-build writes <target>/fmu/MultiContactCoM.fmu).
TARGET = Path(os.environ.get("CARGO_TARGET_DIR") or REPO / "target")
FMU_DIR = TARGET / "fmu"
GENERATOR_FMU = Path(os.environ.get("MULTICONTACT_FMU", FMU_DIR / "MultiContactCoM.fmu"))
PLANT_FMU = Path(os.environ.get("ROBOT_PLANT_FMU", FMU_DIR / "RobotPlant.fmu"))
OUT_DIR = Path(os.environ.get("COSIM_OUT", TARGET / "cosim"))
RUST_MASTER = TARGET / "release" / "examples" / "rust_master"
DEFAULT_PLAN = REPO / "resources" / "default_plan.toml"


def default_plan_bytes():
    """The bundled default plan: from the checkout, or — on a remote Dask worker, which
    imports this package from the uploaded code zip (mj_cosim.sweep._code_zip) — from the
    copy in that zip."""
    if DEFAULT_PLAN.is_file():
        return DEFAULT_PLAN.read_bytes()
    from importlib import resources

    return resources.files(__package__).joinpath(DEFAULT_PLAN.name).read_bytes()


CONNECTIONS_CSV = REPO / "examples" / "cosim" / "connections.csv"
PLOTS_DIR = REPO / "docs" / "plots"

# Instance names used by every master (and in the SSP).
GENERATOR = "generator"
PLANT = "plant"


def require(path, how):
    """Return ``path`` if it exists, else raise FileNotFoundError saying how to make it."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path} does not exist; build it with: {how}")
    return path


def generator_fmu():
    return require(GENERATOR_FMU, "cargo run --release -p fmu-build")


def plant_fmu():
    return require(PLANT_FMU, "python examples/plant/build_plant.py")


# The plant FMU's modules (mcc_cosim.pythonfmu_build.build): the slave module, then the
# modules it carries in its resources.
PLANT_MODULES = ("robot_plant",)
