"""MultiContactCoM.fmu in fmpy: validation, simulation, FMU state, call order, bad inputs."""

import math
import pathlib
from ctypes import c_double, c_uint

import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Error, fmi2LastSuccessfulTime, fmi2OK
from fmpy.validation import validate_fmu

DEFAULT_PLAN_TEXT_BAD_RATIO = """initial_com_height = 0.8
[[phase]]
duration = 1.0
[phase.contacts.left_foot]
position = [0, 0.1, 0]
ratio = 0.7
"""


def init(s, start=0.0):
    s.setupExperiment(startTime=start)
    s.enterInitializationMode()
    s.exitInitializationMode()


def run(fmu, s, t, n):
    snaps = []
    for _ in range(n):
        fmu.feed_back(s)
        s.doStep(t, fmu.dt)
        t += fmu.dt
        snaps.append(fmu.snapshot(s))
    return t, snaps


def running(fmu, cycles):
    """A new instance, initialized and run ``cycles`` control cycles: (slave, time)."""
    s = fmu.slave()
    init(s)
    t, _ = run(fmu, s, 0.0, cycles)
    return s, t


def expect_error(fmu, s, call, *needles, status=fmi2Error):
    fmu.clear()
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status == status
    errors = [m for m in fmu.messages(s) if m[1] >= status]
    assert errors, "the logger got no message"
    text = errors[-1][3]
    for n in needles:
        assert n in text, f"{text!r} lacks {n!r}"
    return text


def test_validate_fmu_finds_no_problems(fmu):
    assert validate_fmu(fmu.path) == []


def test_simulate_default_plan_to_its_end(fmu):
    res = simulate_fmu(
        fmu.path,
        output_interval=fmu.dt,
        output=["com.x", "com.y", "com.z", "zmp.x", "phase", "leftFoot.inContact", "computeTime"],
    )
    assert res["time"][0] == 0.0
    assert res["time"][-1] == pytest.approx(fmu.stop)
    assert len(res) == round(fmu.stop / fmu.dt) + 1
    assert res["phase"][-1] == res["phase"].max() > 30
    assert res["com.x"][-1] > 1.0
    assert res["com.z"][0] == pytest.approx(0.8)
    assert all(math.isfinite(x) for x in res["com.x"])


def test_manual_stepping_and_fmu_state_rollback_bit_exact(fmu):
    s, t = running(fmu, 200)
    state = s.getFMUstate()
    t1, first = run(fmu, s, t, 150)
    s.setFMUstate(state)
    _, again = run(fmu, s, t, 150)
    assert again == first
    blob = s.serializeFMUstate(state)
    assert len(blob) > 1000
    restored = s.deSerializeFMUstate(blob)
    assert s.serializeFMUstate(restored) == blob
    s.setFMUstate(restored)
    _, third = run(fmu, s, t, 150)
    assert third == first
    assert s.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(t1)
    s.freeFMUstate(state)
    s.freeFMUstate(restored)
    s.terminate()
    s.freeInstance()


def test_reset_and_rerun_equals_first_run(fmu):
    s = fmu.slave()
    runs = []
    for _ in range(2):
        init(s)
        s.setReal([fmu.vr["modification.nextLandingOffset.x"]], [0.02])
        runs.append(run(fmu, s, 0.0, 400)[1])
        s.terminate()
        s.reset()
    assert runs[0] == runs[1]
    s.freeInstance()


def test_illegal_call_order_raises_and_logs(fmu):
    s = fmu.slave()
    text = expect_error(fmu, s, lambda: s.doStep(0.0, fmu.dt), "fmi2DoStep", "Instantiated")
    assert "illegal call sequence" in text
    expect_error(fmu, s, lambda: s.getReal([fmu.vr["com.x"]]), "fmi2GetReal", "Instantiated")
    expect_error(fmu, s, s.exitInitializationMode, "fmi2ExitInitializationMode")
    init(s)
    expect_error(fmu, s, s.enterInitializationMode, "fmi2EnterInitializationMode", "StepComplete")
    s.doStep(0.0, fmu.dt)
    s.terminate()
    expect_error(fmu, s, lambda: s.doStep(fmu.dt, fmu.dt), "Terminated")
    s.reset()
    init(s)
    s.doStep(0.0, fmu.dt)
    s.terminate()
    s.freeInstance()


def with_fresh_instance_after_reset(fmu, s):
    s.reset()
    init(s)
    s.doStep(0.0, fmu.dt)
    assert s.getReal([fmu.vr["com.z"]])[0] > 0.0


def recovers_and_frees(fmu, s):
    """After an error the instance, reset, runs again; then it is terminated and freed."""
    with_fresh_instance_after_reset(fmu, s)
    s.terminate()
    s.freeInstance()


BAD_PARAMETERS = [
    ("mass <= 0", lambda f, s: s.setReal([f.vr["mass"]], [-65.0]), ["`mass`"]),
    ("mass = 0", lambda f, s: s.setReal([f.vr["mass"]], [0.0]), ["`mass`"]),
    ("dt <= 0", lambda f, s: s.setReal([f.vr["dt"]], [0.0]), ["`dt`"]),
    (
        "previewTime not a multiple of dt",
        lambda f, s: s.setReal([f.vr["previewTime"]], [1.6021]),
        ["`previewTime`", "multiple"],
    ),
    (
        "pole outside the unit circle",
        lambda f, s: s.setReal([f.vr["shortTermPoles[3]"]], [1.01]),
        ["`shortTermPoles[3]`", "unit circle"],
    ),
    (
        "unreadable plan path",
        lambda f, s: s.setString([f.vr["plan"]], ["/does/not/exist.toml"]),
        ["`plan`", "cannot read", "/does/not/exist.toml"],
    ),
    (
        "malformed plan TOML",
        lambda f, s: s.setString([f.vr["plan"]], ["initial_com_height = 0.8\n[[phase]\n"]),
        ["`plan`", "line 2"],
    ),
    (
        "invalid plan",
        lambda f, s: s.setString([f.vr["plan"]], [DEFAULT_PLAN_TEXT_BAD_RATIO]),
        ["`plan`", "ratio"],
    ),
]


@pytest.mark.parametrize("what,setter,needles", BAD_PARAMETERS, ids=[b[0] for b in BAD_PARAMETERS])
def test_bad_parameter_fails_at_exit_initialization_mode(fmu, what, setter, needles):
    s = fmu.slave()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    setter(fmu, s)
    expect_error(fmu, s, s.exitInitializationMode, "fmi2ExitInitializationMode", *needles)
    recovers_and_frees(fmu, s)


def test_bad_plan_during_run_keeps_the_old_plan(fmu):
    a, b = fmu.slave("twinA"), fmu.slave("twinB")
    init(a)
    init(b)
    t, _ = run(fmu, a, 0.0, 100)
    run(fmu, b, 0.0, 100)
    for text, needle in [
        ("/does/not/exist.toml", "cannot read"),
        ("initial_com_height = 0.8\n[[phase]\n", "line 2"),
        (DEFAULT_PLAN_TEXT_BAD_RATIO, "ratio"),
    ]:
        msg = expect_error(fmu, a, lambda text=text: a.setString([fmu.vr["plan"]], [text]), "`plan`", needle)
        assert "old plan keeps running" in msg
    assert run(fmu, a, t, 100)[1] == run(fmu, b, t, 100)[1]
    with_fresh_instance_after_reset(fmu, a)
    for s in (a, b):
        s.terminate()
        s.freeInstance()


def test_valid_plan_during_run_replans(fmu):
    s, t = running(fmu, 300)
    assert s.getInteger([fmu.vr["phase"]])[0] > 0
    plan = pathlib.Path(fmu.dir, "resources", "default_plan.toml").read_text()
    s.setString([fmu.vr["plan"]], [plan])
    assert s.getString([fmu.vr["plan"]])[0].decode() == plan
    run(fmu, s, t, 10)
    assert s.getInteger([fmu.vr["phase"]])[0] == 0
    s.terminate()
    s.freeInstance()


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
@pytest.mark.parametrize(
    "name", ["leftFoot.measured.force.z", "rightHand.measured.moment.y", "modification.comHeightOffset"]
)
def test_non_finite_input_is_refused_without_advancing(fmu, name, value):
    s, t = running(fmu, 20)
    before = fmu.snapshot(s)
    s.setReal([fmu.vr[name]], [value])
    expect_error(fmu, s, lambda: s.doStep(t, fmu.dt), "fmi2DoStep", name, "not finite")
    assert fmu.snapshot(s) == before
    s.setReal([fmu.vr[name]], [0.0])
    s.doStep(t, fmu.dt)
    recovers_and_frees(fmu, s)


def test_communication_point_and_step_size_are_checked(fmu):
    s, t = running(fmu, 10)
    before = fmu.snapshot(s)
    expect_error(fmu, s, lambda: s.doStep(t + 0.5 * fmu.dt, fmu.dt), "currentCommunicationPoint")
    expect_error(fmu, s, lambda: s.doStep(t, 0.0), "communicationStepSize")
    expect_error(fmu, s, lambda: s.doStep(t, -fmu.dt), "communicationStepSize")
    assert fmu.snapshot(s) == before
    s.doStep(t, fmu.dt)
    recovers_and_frees(fmu, s)


def test_unknown_references_null_pointers_and_nvr(fmu):
    s = fmu.slave()
    init(s)
    expect_error(fmu, s, lambda: s.getReal([99999]), "unknown value reference 99999")
    expect_error(fmu, s, lambda: s.setReal([99999], [1.0]), "unknown value reference 99999")
    expect_error(fmu, s, lambda: s.getReal([fmu.vr["phase"]]), "`phase`")
    expect_error(fmu, s, lambda: s.setReal([fmu.vr["com.x"]], [1.0]), "output")
    expect_error(fmu, s, lambda: s.setReal([fmu.vr["mass"]], [70.0]), "`mass` is fixed")
    expect_error(fmu, s, lambda: s.fmi2GetReal(s.component, None, 3, None), "argument `vr` is NULL")
    vrs = (c_uint * 1)(fmu.vr["com.x"])
    out = (c_double * 1)()
    expect_error(fmu, s, lambda: s.fmi2GetReal(s.component, vrs, 1, None), "argument `value` is NULL")
    expect_error(fmu, s, lambda: s.fmi2GetReal(s.component, vrs, 1 << 24, out), "nvr")
    assert s.fmi2GetReal(s.component, None, 0, None) == fmi2OK
    expect_error(fmu, s, lambda: s.fmi2SetString(s.component, None, 1, None), "NULL")
    recovers_and_frees(fmu, s)


def test_null_component_is_an_error_without_crash(fmu):
    s = fmu.slave()
    with pytest.raises(FMICallException) as e:
        s.fmi2DoStep(None, 0.0, fmu.dt, 1)
    assert e.value.status == fmi2Error
    with pytest.raises(FMICallException):
        s.fmi2Reset(None)
    s.fmi2FreeInstance(None)
    s.freeInstance()


def test_logging_categories(fmu):
    s = fmu.slave(logging_on=False)
    init(s)
    run(fmu, s, 0.0, 5)
    assert fmu.messages(s) == []
    s.setDebugLogging(True, ["logEvents"])
    s.reset()
    init(s)
    run(fmu, s, 0.0, 300)
    msgs = fmu.messages(s)
    assert any(m[2] == "logEvents" and "phase 0 -> 1" in m[3] for m in msgs)
    assert all(m[2] == "logEvents" for m in msgs)
    with pytest.raises(FMICallException):
        s.setDebugLogging(True, ["logNoSuchThing"])
    assert "logNoSuchThing" in fmu.messages(s)[-1][3]
    s.terminate()
    s.freeInstance()
