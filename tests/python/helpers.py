"""Helpers shared by the Python tests: validator runners, FMU rewriting, partner FMUs, SSP writing."""

import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
from fmpy.fmi2 import FMU2Slave


def _registered_fmus():
    """The model identifiers of the FMU registry (model_description::models::REGISTRY), in its
    order, from the listing packaging writes beside the FMUs (target/fmu/registry.txt, or beside
    $LRQC_FMU)."""
    repo = Path(__file__).resolve().parents[2]
    fmu = Path(os.environ.get("LRQC_FMU", repo / "target" / "fmu" / "LunarRoverQuarterCar.fmu"))
    listing = fmu.with_name("registry.txt")
    try:
        ids = tuple(line.strip() for line in listing.read_text().splitlines() if line.strip())
    except OSError as e:
        raise RuntimeError(f"{listing}: {e}; build the FMUs with `cargo run --release -p packaging`") from e
    if not ids:
        raise RuntimeError(f"{listing} lists no FMU")
    return ids


#: The model identifiers of every FMU the workspace packages (each at target/fmu/<id>.fmu), the
#: list test_workspace_fmus.py runs over: the registry's, as the Rust suites' WORKSPACE_FMUS.
WORKSPACE_FMUS = _registered_fmus()

#: Folder of the pythonfmu partner scripts.
PARTNERS_DIR = Path(__file__).resolve().parent / "partners"

#: Lines of fmutool's log that mean a finding (its logger prints "LEVEL    | message").
FMUTOOL_BAD_LEVELS = ("WARNING", "ERROR", "CRITICAL", "FATAL")


def venv_tool(name):
    """Path of a console script installed next to the running interpreter, else on PATH."""
    candidate = Path(sys.executable).parent / name
    if candidate.exists():
        return str(candidate)
    found = shutil.which(name)
    if found is None:
        raise FileNotFoundError(f"console script {name!r} is neither next to {sys.executable} nor on PATH")
    return found


def fmpy_validate(fmu):
    """Run `python -m fmpy validate FMU`; return (exit code, combined output, problem messages)."""
    proc = subprocess.run(
        [sys.executable, "-m", "fmpy", "validate", str(fmu)],
        capture_output=True, text=True, timeout=120,
    )
    output = proc.stdout + proc.stderr
    lines = [line.strip() for line in proc.stdout.splitlines() if line.strip()]
    # fmpy prints "No problems found." or "N problems were found:" followed by one message per paragraph.
    problems = [] if lines == ["No problems found."] else lines
    return proc.returncode, output, problems


def fmutool_check(fmu):
    """Run `fmutool -input FMU -check`; return (exit code, combined output, finding lines)."""
    proc = subprocess.run(
        [venv_tool("fmutool"), "-input", str(fmu), "-check"],
        capture_output=True, text=True, timeout=120,
    )
    output = proc.stdout + proc.stderr
    findings = [
        line for line in output.splitlines()
        if line.split("|", 1)[0].strip().upper() in FMUTOOL_BAD_LEVELS
    ]
    return proc.returncode, output, findings


def rewrite_model_description(src, dst, edit):
    """Copy the FMU `src` to `dst` with `edit(xml_text) -> xml_text` applied to modelDescription.xml."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for info in zin.infolist():
            data = zin.read(info.filename)
            if info.filename == "modelDescription.xml":
                data = edit(data.decode("utf-8")).encode("utf-8")
            zout.writestr(info, data)
    return Path(dst)


def integer_view(src, dst):
    """Copy of the FMU whose Enumeration variables are declared as Integer (same value reference).

    ecos (ecospy 0.7.2) registers no Enumeration variable ("No variable named 'road_method' of type
    int registered"), and FMI 2 accesses Enumerations through fmi2Get/SetInteger, so this view
    lets ecos set them. Nothing else changes: same GUID, same binary.
    """
    def retype(match):
        attributes = match.group(1)
        if "declaredType" not in attributes:  # the <Enumeration> inside a <SimpleType>
            return match.group(0)
        return "<Integer" + re.sub(r'\s+declaredType="[^"]*"', "", attributes) + ">"

    def edit(xml):
        new = re.sub(r"<Enumeration\b([^>]*)>", retype, xml)
        if new == xml:
            raise ValueError("no Enumeration variable found in modelDescription.xml")
        return new
    return rewrite_model_description(src, dst, edit)


def build_partner(script_name, dest):
    """Build a partner FMU from partners/<script_name> with `pythonfmu build`; return its path."""
    dest = Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    src_dir = dest / "src"
    src_dir.mkdir(exist_ok=True)
    script = src_dir / script_name
    shutil.copyfile(PARTNERS_DIR / script_name, script)
    before = set(dest.glob("*.fmu"))
    proc = subprocess.run(
        [venv_tool("pythonfmu"), "build", "-f", str(script), "-d", str(dest), "--no-external-tool"],
        capture_output=True, text=True, timeout=120, cwd=src_dir,
    )
    if proc.returncode != 0:
        raise RuntimeError(f"pythonfmu build {script_name} failed ({proc.returncode}):\n{proc.stdout}{proc.stderr}")
    built = sorted(set(dest.glob("*.fmu")) - before)
    if len(built) != 1:
        raise RuntimeError(f"pythonfmu build {script_name} produced {built}")
    return built[0]


def value_references(model_description, names):
    """Value references of the named variables (dict name -> vr)."""
    by_name = {v.name: v for v in model_description.modelVariables}
    return {n: by_name[n].valueReference for n in names}


class LowLevelRun:
    """One FMU2Slave instance driven step by step on fmpy's time grid t_k = k*h."""

    def __init__(self, unzipdir, model_description, instance_name, integer_start=None):
        self.md = model_description
        self.fmu = FMU2Slave(
            guid=model_description.guid,
            unzipDirectory=str(unzipdir),
            modelIdentifier=model_description.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        self.integer_start = integer_start or {}
        self.rows = []

    def initialize(self, tolerance, start, stop, outputs):
        """instantiate, setupExperiment, set integer start values, enter/exit initialization mode."""
        self.fmu.instantiate()
        self.fmu.setupExperiment(tolerance=tolerance, startTime=start, stopTime=stop)
        if self.integer_start:
            vrs = value_references(self.md, self.integer_start)
            self.fmu.setInteger([vrs[n] for n in self.integer_start], list(self.integer_start.values()))
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.out_names = list(outputs)
        self.out_vrs = [value_references(self.md, self.out_names)[n] for n in self.out_names]
        self.start = start
        self.sample(start)

    def sample(self, t):
        """Record time and the Real outputs."""
        self.rows.append([t] + list(self.fmu.getReal(self.out_vrs)))

    def step(self, k, h):
        """doStep from k*h to (k+1)*h, the way fmpy's simulate_fmu computes the grid."""
        t = self.start + k * h
        t_next = self.start + (k + 1) * h
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=t_next - t)
        self.sample(t_next)

    def finish(self):
        """terminate, freeInstance; return the recorded rows as a structured array."""
        self.fmu.terminate()
        self.fmu.freeInstance()
        dtype = [("time", np.float64)] + [(n, np.float64) for n in self.out_names]
        return np.array([tuple(r) for r in self.rows], dtype=dtype)


SSD_TEMPLATE = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
    version="1.0" name="RoverSystem">
  <ssd:System name="RoverSystem">
    <ssd:Elements>
      <ssd:Component name="quarter" source="resources/{quarter}" type="application/x-fmu-sharedlibrary">
        <ssd:Connectors>
          <ssd:Connector name="q_ext" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="a1" kind="output"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="y2" kind="output"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="q" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="{parameter_set}">
                <ssv:Parameters>
                  <ssv:Parameter name="road_method"><ssv:Integer value="{road_method}"/></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="road" source="resources/{road}" type="application/x-fmu-sharedlibrary">
        <ssd:Connectors>
          <ssd:Connector name="h" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="seat" source="resources/{seat}" type="application/x-fmu-sharedlibrary">
        <ssd:Connectors>
          <ssd:Connector name="a_in" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="a_used" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="road" startConnector="h" endElement="quarter" endConnector="q_ext"/>
      <ssd:Connection startElement="quarter" startConnector="a1" endElement="seat" endConnector="a_in"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="{stop_time}"/>
</ssd:SystemStructureDescription>
"""

#: Name of the inline parameter set in the SSP (ecos applies it only when init() names it).
SSP_PARAMETER_SET = "quarter_parameters"


def write_ssp(path, quarter_fmu, road_fmu, seat_fmu, road_method, stop_time):
    """Write an SSP: SystemStructure.ssd at the zip root, the three FMUs under resources/."""
    quarter_fmu, road_fmu, seat_fmu = Path(quarter_fmu), Path(road_fmu), Path(seat_fmu)
    ssd = SSD_TEMPLATE.format(
        quarter=quarter_fmu.name, road=road_fmu.name, seat=seat_fmu.name,
        parameter_set=SSP_PARAMETER_SET, road_method=road_method, stop_time=stop_time,
    )
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ssd)
        for fmu in (quarter_fmu, road_fmu, seat_fmu):
            z.write(fmu, "resources/" + fmu.name)
    return Path(path)
