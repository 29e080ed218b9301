"""Building a plant FMU with pythonfmu (``examples/plant/build_plant.py``,
``examples/mujoco_plant/build_mujoco_plant.py``).

The FMU's ``resources/`` holds the slave module and the plant modules it imports; pythonfmu
puts that folder on ``sys.path``, so they import each other by their top-level names, as
they do when installed with this package (``examples/pyproject.toml``). A plant module
therefore imports nothing of this project but the modules its FMU carries.

pythonfmu 0.7 writes ModelStructure/Outputs but no ModelStructure/InitialUnknowns, which
the FMI 2.0 standard requires for outputs with initial="calculated" (fmpy's validator
reports it): :func:`build` adds the InitialUnknowns list (every output, depending on all
knowns) so the FMU passes ``fmpy.validation.validate_fmu``; nothing else is changed.
"""

import argparse
import importlib.util
import sys
import tempfile
import zipfile
from pathlib import Path
from xml.etree import ElementTree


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


def module_file(name):
    """The source file of the top-level module ``name`` (not imported)."""
    spec = importlib.util.find_spec(name)
    if spec is None or spec.origin is None:
        raise SystemExit(f"pythonfmu_build: module {name} not found (pip install -e examples)")
    return Path(spec.origin)


def build(modules, dest):
    """Build the FMU of ``modules`` (the slave module, whose Fmi2Slave class it is, then
    the modules it carries in its resources, e.g. ``paths.PLANT_MODULES``) at ``dest``;
    return the path."""
    try:
        from pythonfmu import FmuBuilder
    except ImportError:
        raise SystemExit("pythonfmu_build: pythonfmu is not installed (pip install pythonfmu==0.7.0)") from None
    slave, *carried = modules
    dest = Path(dest).resolve()
    dest.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix=f"{slave}_") as tmp:
        raw = Path(tmp) / f"{slave}.fmu"
        FmuBuilder.build_FMU(module_file(slave), dest=raw, project_files=[module_file(m) for m in carried])
        part = dest.with_suffix(".fmu.part")
        with zipfile.ZipFile(raw) as src, zipfile.ZipFile(part, "w", zipfile.ZIP_DEFLATED) as out:
            for info in src.infolist():
                data = src.read(info.filename)
                if info.filename == "modelDescription.xml":
                    data = add_initial_unknowns(data)
                out.writestr(info.filename, data)
        part.replace(dest)
    return dest


def main(script, modules, default_dest, argv=None):
    """The command line of a build script: ``--dest PATH``, ``--quiet``; builds the FMU of
    ``modules`` (:func:`build`), validates it with fmpy, prints its path; returns the exit
    code."""
    parser = argparse.ArgumentParser(description=f"Build {Path(default_dest).name} with pythonfmu")
    parser.add_argument("--dest", default=str(default_dest), help="FMU file to write")
    parser.add_argument("--quiet", action="store_true", help="do not print the FMU path")
    args = parser.parse_args(argv)
    path = build(modules, args.dest)
    from fmpy.validation import validate_fmu

    problems = validate_fmu(str(path))
    if problems:
        print(f"{script}: {path} fails validation:", file=sys.stderr)
        for p in problems:
            print("  " + p, file=sys.stderr)
        return 1
    if not args.quiet:
        print(path)
    return 0
