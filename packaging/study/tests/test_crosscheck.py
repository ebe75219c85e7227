"""The cross-check package written by the packaging step: it passes fmpy's vendor-repository
validation, and fmpy reruns the FMU from its files to the reference (exactly, and within fmpy's
result validation for the external-road variant driven by `_in.csv`)."""

import shutil
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.cross_check import validate_result
from fmpy.util import read_csv, read_ref_opt_file

MODEL = "LunarRoverQuarterCar"


@pytest.fixture(scope="module")
def tree(fmu_path):
    root = fmu_path.parent / "cross-check"
    dirs = list(root.glob(f"fmus/2.0/cs/linux64/*/*/{MODEL}"))
    assert len(dirs) == 1, f"no single cross-check model directory below {root}: {dirs}"
    return root, dirs[0]


def validate(root):
    proc = subprocess.run([sys.executable, "-m", "fmpy.cross_check.validate_vendor_repo", str(root)],
                          capture_output=True, text=True, timeout=300)
    return proc.returncode, proc.stdout + proc.stderr


def test_tree_passes_fmpys_vendor_repository_validation(tree, tmp_path):
    root, d = tree
    for name in [f"{MODEL}.fmu", f"{MODEL}_ref.csv", f"{MODEL}_ref.opt", f"{MODEL}_in.csv", "README.md"]:
        assert (d / name).is_file(), name
        assert (d / name).stat().st_size <= (10e6 if name.endswith(".fmu") else 1e6)
    rc, out = validate(root)
    assert rc == 0 and "0 problems found" in out, out
    header = (d / f"{MODEL}_ref.csv").read_text().splitlines()[0]
    names = [h.strip('"') for h in header.split(",")]
    assert names == ["time", "y1", "y2", "Fz", "a_w_rms"], header
    md = read_model_description(str(d / f"{MODEL}.fmu"))
    outputs = {v.name for v in md.modelVariables if v.causality == "output"}
    assert set(names[1:]) <= outputs

    # the validator is not vacuous: a reference column that is no variable of the FMU fails it
    broken = tmp_path / "broken"
    shutil.copytree(root, broken)
    bd = next(broken.glob(f"fmus/2.0/cs/linux64/*/*/{MODEL}"))
    ref = (bd / f"{MODEL}_ref.csv").read_text().splitlines()
    ref[0] += ',"no_such_output"'
    ref[1:] = [line + ",0" for line in ref[1:]]
    (bd / f"{MODEL}_ref.csv").write_text("\n".join(ref) + "\n")
    rc, out = validate(broken)
    assert rc == 1 and "no_such_output" in out, out


def rerun(d, start_values, extra=()):
    opt = read_ref_opt_file(str(d / f"{MODEL}_ref.opt"))
    ref = read_csv(str(d / f"{MODEL}_ref.csv"))
    inputs = read_csv(str(d / f"{MODEL}_in.csv"))
    res = simulate_fmu(str(d / f"{MODEL}.fmu"), start_time=opt["StartTime"], stop_time=opt["StopTime"],
                       step_size=opt["StepSize"], output_interval=opt["StepSize"], relative_tolerance=opt["RelTol"],
                       input=inputs, output=list(ref.dtype.names[1:]) + list(extra), start_values=start_values)
    return opt, ref, res


def test_fmpy_reruns_the_reference_from_the_tree(tree):
    _, d = tree
    opt, ref, res = rerun(d, {})
    assert validate_result(res, ref, opt["StartTime"], opt["StopTime"]) is None
    # the model is deterministic: at the reference's instants the rerun is the reference
    t = res["time"]
    idx = np.searchsorted(t, ref["time"])
    assert np.all(np.abs(t[idx] - ref["time"]) < 1e-9)
    for name in ref.dtype.names[1:]:
        assert np.array_equal(res[name][idx], ref[name]), name
    # sampled at the StepSize of _ref.opt, so a rerun at that step compares sample for sample
    assert len(ref["time"]) == round((opt["StopTime"] - opt["StartTime"]) / opt["StepSize"]) + 1
    # and the reference is not trivial: the car moves and flies
    assert np.ptp(ref["y1"]) > 0.05 and 0.2 < np.mean(ref["Fz"] == 0) < 0.7


def test_external_road_driven_by_the_input_file_matches_the_reference(tree):
    _, d = tree
    md = read_model_description(str(d / f"{MODEL}.fmu"))
    road = next(v for v in md.modelVariables if v.name == "road_method")
    external = next(int(i.value) for i in road.declaredType.items if i.name == "external")
    opt, ref, res = rerun(d, {"road_method": external}, extra=["q"])
    assert validate_result(res, ref, opt["StartTime"], opt["StopTime"]) is None
    # it really ran on the input: q follows q_ext one communication step late (held over a step)
    inputs = read_csv(str(d / f"{MODEL}_in.csv"))
    assert np.array_equal(res["q"][1:], inputs["q_ext"][:-1])
    assert not np.array_equal(res["y1"], np.interp(res["time"], ref["time"], ref["y1"]))


def test_the_win64_tree_holds_the_windows_binarys_reference(tree):
    root, d = tree
    w = next(root.glob(f"fmus/2.0/cs/win64/*/*/{MODEL}"))
    with zipfile.ZipFile(w / f"{MODEL}.fmu") as z:
        assert f"binaries/win64/{MODEL}.dll" in z.namelist()
    # computed by the Windows binary under Wine: the same numbers, so the same text
    for name in [f"{MODEL}_ref.csv", f"{MODEL}_in.csv", f"{MODEL}_ref.opt"]:
        assert (w / name).read_bytes() == (d / name).read_bytes(), name
    readme = (w / "README.md").read_text()
    assert "FMU for win64" in readme and "computed by the win64 binary" in readme


def test_the_fmu_documents_its_reference(tree):
    _, d = tree
    with zipfile.ZipFile(d / f"{MODEL}.fmu") as z:
        assert z.read(f"documentation/{MODEL}_ref.csv") == (d / f"{MODEL}_ref.csv").read_bytes()
        svg = z.read(f"documentation/{MODEL}_ref.svg").decode()
        html = z.read("documentation/index.html").decode()
    assert svg.startswith("<?xml") and svg.count("<polyline") == 10
    assert f'href="{MODEL}_ref.csv"' in html and f'href="{MODEL}_ref.svg"' in html
