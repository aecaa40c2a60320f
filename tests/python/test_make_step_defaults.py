"""make_step's defaults come from C++ (natmotion::ActiveStepOptions, one source of truth): the Python
signature and the measure it builds are those of ActiveStepOptions, and they are the paper's values
and docs/method.md's stated choices."""

import inspect

import natmotion
import numpy as np
from natmotion.controllers import default_active_measure, make_step


def test_active_step_options_hold_the_stated_defaults():
    o = natmotion.ActiveStepOptions()
    assert (o.mass_weight, o.friction_weight, o.speed, o.tau_max, o.beta) == (0.5, 0.5, 0.05, 1.5, 100.0)
    assert (o.joint_limit_margin, o.joint_limit_weight) == (0.1, 1.0)
    assert (o.gains.kp, o.gains.kd, o.gains.w_max) == (50.0, 10.0, 10.0)
    assert o.timing == natmotion.GradientTiming.zero_order_hold
    assert [t.kind for t in o.terms()] == ["mass", "friction_force", "joint_limits"]


def test_the_python_defaults_are_read_from_cpp():
    o = natmotion.ActiveStepOptions()
    for function in (make_step, default_active_measure):
        parameters = inspect.signature(function).parameters
        assert tuple(parameters["weights"].default) == (o.mass_weight, o.friction_weight)
        assert parameters["beta"].default == o.beta and parameters["tau_max"].default == o.tau_max
        assert parameters["speed"].default == o.speed


def test_make_step_uses_the_terms_of_active_step_options(lwr):
    q0 = np.array([0.3, -0.6, 0.2, 1.2, -0.4, 0.8, 0.1])
    step = make_step(lwr, "active", q0)
    measure = step.simulation.controller.tasks[1].strategy.measure
    expected = natmotion.ActiveStepOptions().terms()
    assert [(t.kind, t.weight) for t in measure.terms] == [(t.kind, t.weight) for t in expected]
    assert measure.terms[1].speed == expected[1].speed and measure.terms[2].margin == expected[2].margin
    # normalised at q0: the mass and friction terms start at magnitude 1
    values = [t.scale for t in measure.terms[:2]]
    assert all(v > 0 for v in values) and measure.terms[2].scale == 1.0
