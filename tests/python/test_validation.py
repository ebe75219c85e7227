"""Static checks of the FMU: fmpy validate, fmutool -check, and what neither validator checks."""

import zipfile
import xml.etree.ElementTree as ET
from collections import defaultdict

import contract
import helpers


def test_fmpy_validate_reports_no_problems(fmu_path):
    rc, output, problems = helpers.fmpy_validate(fmu_path)
    assert problems == [], f"fmpy validate found problems:\n{output}"
    assert rc == 0, f"fmpy validate exited {rc}:\n{output}"


def test_fmutool_check_is_clean(fmu_path):
    rc, output, findings = helpers.fmutool_check(fmu_path)
    assert findings == [], "fmutool -check reported:\n" + "\n".join(findings)
    assert rc == 0, f"fmutool -check exited {rc}:\n{output}"
    assert "This FMU seems to be compliant with FMI-2.0." in output, output
    assert "No semantic error against the FMI-2 standard." in output, output


def test_validators_flag_a_broken_copy(fmu_path, work_dir):
    """Negative control: the two checks above must see a defect, so they can fail."""
    def break_it(xml):
        xml = xml.replace("<ModelStructure>", "<ModelStructure>\n<Bogus/>", 1)
        return xml.replace('causality="input"', 'causality="input" initial="exact"', 1)

    broken = helpers.rewrite_model_description(fmu_path, work_dir / "broken.fmu", break_it)
    rc, output, problems = helpers.fmpy_validate(broken)
    assert rc != 0 and problems, f"fmpy validate missed the defects:\n{output}"
    rc, output, findings = helpers.fmutool_check(broken)
    assert rc != 0 and findings, f"fmutool -check missed the defects:\n{output}"


def test_default_experiment_matches_contract(model_description):
    ex = model_description.defaultExperiment
    got = tuple(float(x) for x in (ex.startTime, ex.stopTime, ex.stepSize, ex.tolerance))
    assert got == contract.DEFAULT_EXPERIMENT


def test_inputs_have_no_initial_attribute(fmu_path):
    """FMI 2: an input has a start value and no `initial` (fmpy fills in a default, so read the XML)."""
    with zipfile.ZipFile(fmu_path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    inputs = {sv.get("name"): sv for sv in root.iter("ScalarVariable") if sv.get("causality") == "input"}
    assert sorted(inputs) == sorted(contract.INPUTS)
    for name, sv in inputs.items():
        assert "initial" not in sv.attrib, f"input {name} has initial={sv.get('initial')!r}"
        assert sv.find("Real") is not None and sv.find("Real").get("start") is not None, f"input {name}: no start"


def test_variables_match_contract(model_description):
    by_name = {v.name: v for v in model_description.modelVariables}
    for name in contract.REAL_OUTPUTS:
        assert by_name[name].causality == "output" and by_name[name].type == "Real", name
    for name in contract.BOOLEAN_OUTPUTS:
        assert by_name[name].causality == "output" and by_name[name].type == "Boolean", name
    for name in contract.INPUTS:
        v = by_name[name]
        assert v.causality == "input" and v.type == "Real", name
    outputs = sorted(v.name for v in model_description.modelVariables if v.causality == "output")
    assert outputs == sorted(contract.OUTPUTS)


def test_value_references_unique_per_base_type(model_description):
    base = {"Real": "Real", "Integer": "Integer", "Enumeration": "Integer", "Boolean": "Boolean", "String": "String"}
    seen = defaultdict(dict)
    for v in model_description.modelVariables:
        kind = base[v.type]
        other = seen[kind].get(v.valueReference)
        assert other is None, f"{kind} value reference {v.valueReference} used by {other} and {v.name}"
        seen[kind][v.valueReference] = v.name
    assert seen["Real"].get(0) == "time", "time must be Real value reference 0"


def test_enumerations_match_contract(model_description):
    types = {t.name: t for t in model_description.typeDefinitions}
    for type_name, items in contract.ENUMERATIONS.items():
        assert type_name in types, f"TypeDefinitions lacks {type_name}"
        got = [(item.name, int(item.value)) for item in types[type_name].items]
        assert got == [(name, i + 1) for i, name in enumerate(items)], type_name
    by_name = {v.name: v for v in model_description.modelVariables}
    for name, (type_name, default) in contract.ENUM_PARAMETERS.items():
        v = by_name[name]
        assert v.type == "Enumeration" and v.declaredType.name == type_name, name
        assert v.causality == "parameter" and int(v.start) == default, name


def test_model_identifier(model_description):
    assert model_description.coSimulation.modelIdentifier == contract.MODEL_IDENTIFIER
    assert model_description.fmiVersion == "2.0"
