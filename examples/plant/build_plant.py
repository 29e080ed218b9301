"""Build the RobotPlant FMU with pythonfmu: ``target/fmu/RobotPlant.fmu``.

    python examples/plant/build_plant.py [--dest PATH]

(``target`` is $CARGO_TARGET_DIR when set, as for fmu-build.)

pythonfmu 0.7 writes ModelStructure/Outputs but no ModelStructure/InitialUnknowns, which
the FMI 2.0 standard requires for outputs with initial="calculated" (fmpy's validator
reports it). This script adds the InitialUnknowns list (every output, depending on all
knowns) so the FMU passes ``fmpy.validation.validate_fmu``; nothing else is changed.
"""

import argparse
import os
import sys
import tempfile
import zipfile
from pathlib import Path
from xml.etree import ElementTree

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
DEFAULT_DEST = Path(os.environ.get("CARGO_TARGET_DIR") or REPO / "target") / "fmu" / "RobotPlant.fmu"


def add_initial_unknowns(xml_bytes):
    """Return the model description with ModelStructure/InitialUnknowns = the outputs."""
    root = ElementTree.fromstring(xml_bytes)
    structure = root.find("ModelStructure")
    if structure is None:
        raise ValueError("modelDescription.xml has no ModelStructure")
    if structure.find("InitialUnknowns") is not None:
        return xml_bytes
    outputs = structure.find("Outputs")
    initial = ElementTree.SubElement(structure, "InitialUnknowns")
    if outputs is not None:
        for unknown in outputs.findall("Unknown"):
            ElementTree.SubElement(initial, "Unknown", index=unknown.get("index"))
    ElementTree.indent(root)
    return ElementTree.tostring(root, encoding="UTF-8", xml_declaration=True)


def build(dest=DEFAULT_DEST):
    """Build the FMU at ``dest`` and return its path."""
    try:
        from pythonfmu import FmuBuilder
    except ImportError:
        raise SystemExit("build_plant.py: pythonfmu is not installed (pip install pythonfmu==0.7.0)") from None
    dest = Path(dest).resolve()
    dest.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="robot_plant_") as tmp:
        raw = Path(tmp) / "RobotPlant.fmu"
        FmuBuilder.build_FMU(HERE / "robot_plant.py", dest=raw)
        with zipfile.ZipFile(raw) as src, zipfile.ZipFile(dest, "w", zipfile.ZIP_DEFLATED) as out:
            for info in src.infolist():
                data = src.read(info.filename)
                if info.filename == "modelDescription.xml":
                    data = add_initial_unknowns(data)
                out.writestr(info.filename, data)
    return dest


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dest", default=str(DEFAULT_DEST), help="FMU file to write")
    parser.add_argument("--quiet", action="store_true", help="do not print the FMU path")
    args = parser.parse_args(argv)
    path = build(args.dest)
    try:
        from fmpy.validation import validate_fmu
    except ImportError:
        problems = []
    else:
        problems = validate_fmu(str(path))
    if problems:
        print(f"build_plant.py: {path} fails validation:", file=sys.stderr)
        for p in problems:
            print("  " + p, file=sys.stderr)
        return 1
    if not args.quiet:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
