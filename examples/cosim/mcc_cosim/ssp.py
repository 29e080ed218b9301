"""The coupled system as an SSP 1.0 file (``.ssp`` = zip of ``SystemStructure.ssd`` and the
two FMUs under ``resources/``), and runners for it: fmpy's ``simulate_ssp`` and libcosim's
``from_ssp_file`` (see :mod:`master_libcosim`).

Parameters (e.g. the plant's terrain and seed) are inline ``ssd:ParameterBindings`` of
the components. fmpy's ``simulate_ssp`` does not apply the bindings of an SSD (only a
``parameter_set`` argument) and sets Real, Integer and Boolean values only, so
:func:`simulate_fmpy` passes the bindings it reads from the SSD as that argument.
"""

import tempfile
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

import numpy as np

from . import connections as _conn
from .model import Fmu
from .paths import GENERATOR, PLANT, generator_fmu, plant_fmu
from .results import Result

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
for _prefix, _uri in NS.items():
    ET.register_namespace(_prefix, _uri)


def _q(tag):
    prefix, name = tag.split(":")
    return f"{{{NS[prefix]}}}{name}"


def _value_text(kind, value):
    if kind == "Boolean":
        return "true" if value else "false"
    if kind == "Integer":
        return str(int(value))
    if kind == "Real":
        return repr(float(value))
    return str(value)


def ssd_xml(fmus, sources, connections, params, stop):
    """SystemStructure.ssd text. ``fmus``: instance -> Fmu; ``sources``: instance -> path in
    the archive; ``params``: instance -> {variable: value}."""
    root = ET.Element(_q("ssd:SystemStructureDescription"), version="1.0", name="MultiContactCoM_RobotPlant")
    system = ET.SubElement(root, _q("ssd:System"), name="Robot")
    elements = ET.SubElement(system, _q("ssd:Elements"))
    used = {}
    for c in connections:
        used.setdefault(c.source, []).append(c.source_var)
        used.setdefault(c.target, []).append(c.target_var)
    for inst, fmu in fmus.items():
        comp = ET.SubElement(
            elements, _q("ssd:Component"), name=inst, type="application/x-fmu-sharedlibrary", source=sources[inst]
        )
        conns = ET.SubElement(comp, _q("ssd:Connectors"))
        for name in dict.fromkeys(used.get(inst, [])):
            v = fmu.var(name)
            conn = ET.SubElement(conns, _q("ssd:Connector"), name=name, kind=v.causality)
            ET.SubElement(conn, _q(f"ssc:{v.type}"))
        if params.get(inst):
            binding = ET.SubElement(ET.SubElement(comp, _q("ssd:ParameterBindings")), _q("ssd:ParameterBinding"))
            values = ET.SubElement(binding, _q("ssd:ParameterValues"))
            pset = ET.SubElement(values, _q("ssv:ParameterSet"), version="1.0", name=f"{inst}_parameters")
            plist = ET.SubElement(pset, _q("ssv:Parameters"))
            for name, value in params[inst].items():
                v = fmu.var(name)
                p = ET.SubElement(plist, _q("ssv:Parameter"), name=name)
                ET.SubElement(p, _q(f"ssv:{v.type}"), value=_value_text(v.type, value))
    cons = ET.SubElement(system, _q("ssd:Connections"))
    for c in connections:
        ET.SubElement(
            cons,
            _q("ssd:Connection"),
            startElement=c.source,
            startConnector=c.source_var,
            endElement=c.target,
            endConnector=c.target_var,
        )
    ET.SubElement(root, _q("ssd:DefaultExperiment"), startTime="0.0", stopTime=repr(float(stop)))
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)


def build(
    path, generator_params=None, plant_params=None, stop=30.0, generator_path=None, plant_path=None, connections=None
):
    """Write the SSP file ``path`` (the FMUs are copied into it); return the path."""
    paths = {GENERATOR: Path(generator_path or generator_fmu()), PLANT: Path(plant_path or plant_fmu())}
    fmus = {k: Fmu(p) for k, p in paths.items()}
    try:
        conns = list(connections or _conn.table())
        _conn.check(conns, fmus)
        params = {GENERATOR: dict(generator_params or {}), PLANT: dict(plant_params or {})}
        for inst, ps in params.items():
            for name in ps:
                v = fmus[inst].var(name)
                if v.causality != "parameter":
                    raise ValueError(f"{inst}.{name} is an {v.causality}, not a parameter")
                if v.type == "String":
                    raise ValueError(f"{inst}.{name} is a String parameter: fmpy's SSP runner cannot set it")
        sources = {k: f"resources/{p.name}" for k, p in paths.items()}
        xml = ssd_xml(fmus, sources, conns, params, stop)
    finally:
        for f in fmus.values():
            f.cleanup()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", xml)
        for inst, p in paths.items():
            z.write(p, sources[inst])
    return path


def read_ssd(ssp_path):
    """(components: instance -> source, connections, params: instance -> {name: (type, text)})."""
    with zipfile.ZipFile(ssp_path) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    comps, params = {}, {}
    for c in root.iter(_q("ssd:Component")):
        comps[c.get("name")] = c.get("source")
        for p in c.iter(_q("ssv:Parameter")):
            (value,) = list(p)
            params.setdefault(c.get("name"), {})[p.get("name")] = (value.tag.split("}")[1], value.get("value"))
    conns = [
        (c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
        for c in root.iter(_q("ssd:Connection"))
    ]
    return comps, conns, params


def read_components(ssp_path):
    """instance -> :class:`model.Fmu` of the FMUs inside the SSP (extracted; the copies
    of the .fmu files are removed again, the unzipped FMUs go with ``Fmu.cleanup``)."""
    comps, _, _ = read_ssd(ssp_path)
    out = {}
    with tempfile.TemporaryDirectory(prefix="ssp_") as tmp, zipfile.ZipFile(ssp_path) as z:
        for inst, source in comps.items():
            target = Path(tmp) / inst / Path(source).name
            target.parent.mkdir(parents=True)
            target.write_bytes(z.read(source))
            out[inst] = Fmu(target)
    return out


class _Param:
    def __init__(self, name, kind, value):
        self.name, self.type, self.value = name, kind, value


class _ParamSet:
    def __init__(self, parameters):
        self.parameters = parameters


def simulate_fmpy(ssp_path, stop, step=0.005):
    """Run the SSP with fmpy's ``simulate_ssp`` (the SSD's parameter bindings passed as its
    ``parameter_set``). Returns a :class:`results.Result` with ``generator.*`` / ``plant.*``
    columns of the connectors.

    fmpy's loop starts with every connector at 0 (no exchange at initialization) and labels
    the values after the step from t with t; the result keeps fmpy's rows, with the time
    column moved to the end of each step (t + h) so that rows line up with the other masters.
    """
    from fmpy.ssp.simulation import simulate_ssp

    _, _, params = read_ssd(ssp_path)
    plist = []
    for inst, ps in params.items():
        for name, (kind, text) in ps.items():
            if kind == "Boolean":
                # fmpy sets a Boolean as `value != 0.0`: hand it a number.
                value = 1.0 if text.strip().lower() in ("true", "1") else 0.0
            elif kind == "Integer":
                value = int(text)
            elif kind == "Real":
                value = float(text)
            else:
                raise ValueError(f"{ssp_path}: {inst}.{name} is a {kind} parameter, which fmpy's SSP runner cannot set")
            plist.append(_Param(f"{inst}.{name}", kind, value))
    # fmpy advances time by repeated addition: stop a little before the last point so it
    # does not take one step too many.
    raw = simulate_ssp(
        str(ssp_path), start_time=0.0, stop_time=stop - 0.5 * step, step_size=step, parameter_set=_ParamSet(plist)
    )
    cols = {"time": np.array(raw["time"], dtype=float) + step}
    for name in raw.dtype.names:
        if name == "time":
            continue
        # connector paths are "<instance>.<variable>" (the system itself is not prefixed)
        cols[name] = np.array(raw[name], dtype=float)
    return Result(cols, {"master": "fmpy-ssp", "step": step, "stop": stop})
