"""Speed profiles, integrated crank phase, Eq. (12) force history, run settings."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.integrate
from test_timedomain_model import UNBALANCE

from simmount.errors import InputError
from simmount.excitation import second_order_force
from simmount.io.fields import Table
from simmount.io.runup_settings import parse_runup
from simmount.timedomain.settings import RunSettings
from simmount.timedomain.speed_profile import SpeedProfile, force_history


def test_linear_phase_is_closed_form():
    """φ(t) = ω₀ t + α t²/2 for a linear run-up (closed form); round-off only."""
    p = SpeedProfile.linear(600, 6000, 20.0)
    t = np.linspace(0, 20, 1001)
    w0, a = 600 * np.pi / 30, (6000 - 600) * np.pi / 30 / 20
    np.testing.assert_allclose(p.phase(t), w0 * t + 0.5 * a * t * t, rtol=1e-13, atol=1e-9)
    np.testing.assert_allclose(p.rpm(t), 600 + 270 * t, rtol=1e-13)


def test_table_phase_is_integral_of_speed():
    """φ of an rpm(t) table equals ∫ω dt (scipy quad, independent) and is C¹ at the rows."""
    p = SpeedProfile.table([0, 1.0, 2.5, 4.0], [800, 3000, 3000, 1500])
    for t in (0.3, 1.0, 1.7, 3.2, 4.0, 5.0):
        want = scipy.integrate.quad(lambda s: float(p.omega(s)), 0, t, points=[1.0, 2.5, 4.0], limit=200)[0]
        assert p.phase(t) == pytest.approx(want, rel=1e-10)
    eps = 1e-9
    for tb in (1.0, 2.5):
        assert p.phase(tb + eps) == pytest.approx(p.phase(tb - eps), abs=1e-6)
        assert p.omega(tb + eps) == pytest.approx(p.omega(tb - eps), rel=1e-6)


def test_force_history_and_derivative():
    """F_z = 4 M_p R² ω² / L cos 2φ (Eq. 12); dF_z/dt vs a central difference (O(h²))."""
    p = SpeedProfile.linear(1000, 5000, 4.0, ramp_s=0.3)
    t = np.linspace(0.01, 3.9, 400)
    f, ft = force_history(UNBALANCE, p, t)
    s, _ = p.ramp(t)
    np.testing.assert_allclose(
        f, s * second_order_force(UNBALANCE, p.omega(t)) * np.cos(2 * p.phase(t)), rtol=1e-12
    )
    h = 1e-6
    fd = (force_history(UNBALANCE, p, t + h)[0] - force_history(UNBALANCE, p, t - h)[0]) / (2 * h)
    np.testing.assert_allclose(ft, fd, rtol=1e-5, atol=1e-4 * np.abs(f).max())


def test_ramp_is_smooth_and_bounded():
    p = SpeedProfile.constant(3000, 2.0, ramp_s=0.5)
    s, ds = p.ramp(np.array([0.0, 0.25, 0.5, 1.0]))
    np.testing.assert_allclose(s, [0.0, 0.5, 1.0, 1.0], atol=1e-15)
    assert ds[0] == 0 and ds[2] == 0  # C¹: zero slope at both ends


def test_bad_profiles_rejected():
    with pytest.raises(ValueError):
        SpeedProfile.table([0, 1, 1], [1000, 2000, 3000])
    with pytest.raises(ValueError):
        SpeedProfile.linear(0, 3000, 1.0)


def _table(d):
    return Table(d, "scen.toml", "runup")


def test_parse_runup_defaults_and_overrides():
    st = parse_runup(_table({}))
    assert (st.profile, st.start_rpm, st.stop_rpm, st.duration_s, st.solver) == (
        "linear",
        600.0,
        6000.0,
        20.0,
        "auto",
    )
    st = parse_runup(
        _table(
            {
                "profile": "table",
                "table_time_s": [0, 2, 5],
                "table_rpm": [900, 2500, 2500],
                "solver": "rk44",
                "step_s": 2e-4,
                "damping": "physical",
            }
        )
    )
    assert st.speed_profile().duration_s == 5.0
    assert st.step() == 2e-4
    assert st.with_rpm(2000, 2000).profile == "constant"


@pytest.mark.parametrize(
    "data, field",
    [
        ({"stepsize": 1e-4}, "runup.stepsize"),
        ({"solver": "euler"}, "runup.solver"),
        ({"step_s": -1.0}, "runup.step_s"),
        ({"profile": "table", "table_time_s": [1, 2], "table_rpm": [900, 1000]}, "runup.table_time_s"),
        ({"profile": "table", "table_time_s": [0, 2], "table_rpm": [900]}, "runup.table_rpm"),
    ],
)
def test_parse_runup_errors_name_the_field(data, field):
    with pytest.raises(InputError) as e:
        parse_runup(_table(data))
    assert e.value.field == field and "scen.toml" in str(e.value)


def test_step_too_large_for_highest_mode():
    """RK44 is unstable beyond |ωh| = 2√2; with the 0.5 margin a 194.4 Hz mode needs
    h ≤ 1.41/(2π·194.4) = 1.16e-3 s (closed form)."""
    st = RunSettings(solver="rk44", step_s=2e-3)
    with pytest.raises(InputError) as e:
        st.check_step(194.4, file="scen.toml")
    assert e.value.field == "runup.step_s" and "194.4 Hz" in str(e.value)
    RunSettings(solver="rk44", step_s=1.1e-3, profile="constant", speed_rpm=600).check_step(194.4)
    with pytest.raises(InputError, match="steps per period of the highest coupled mode"):
        RunSettings(solver="generalized_alpha", step_s=1e-3).check_step(194.4)
    with pytest.raises(InputError) as e:
        RunSettings(solver="rk44", step_s=1e-4, output_rate_hz=500.0).check_step(50.0)
    assert e.value.field == "runup.output_rate_hz"


def _root(f, lo=1e-4, hi=3.0):
    """The x in (lo, hi) with f(x) = 0 (scipy's brentq, independent of the bisection under test)."""
    import scipy.optimize

    return scipy.optimize.brentq(f, lo, hi, xtol=1e-14)


def test_auto_solver_choice():
    """The step rule in closed form (`step_rule`; default 600 → 6000 rpm in 20 s, order 2):
    the crank accelerates at α = 2π·5400/60/20 rad/s², so a swept resonance is no narrower
    than √(2α) = 7.52 rad/s, and once passed it rings with a phase error weighed by 2ζω: the
    width is w = min(√(2α), 2ζω) (ζ = 0.003); the order analysis needs 8 · 6000 / (30 · 0.8)
    = 2000 samples per second. Each expected step solves its error estimate
    ω c x^p √(1 + x²) / w = 5e-3 (x = ωh) with scipy's brentq."""
    alpha = 2 * np.pi * 5400 / 60 / 20
    w_of = lambda om: min(np.sqrt(2 * alpha), 2 * 0.003 * om)  # noqa: E731
    st = RunSettings()
    # a 5 Hz mode below the 20–200 Hz band: the output rate binds, RK44 (4 stages) is cheapest
    a = st.resolved([5.0], 0.003)
    assert (a.solver, a.step()) == ("rk44", pytest.approx(1 / 2000))
    # a 190 Hz mode in the band: RK67 at its accuracy limit
    om = 2 * np.pi * 190.0
    x = _root(lambda x: om * 6.4e-4 * x**6 * np.sqrt(1 + x * x) / w_of(om) - 5e-3)
    b = st.resolved([5.0, 190.0], 0.003)
    assert b.solver == "rk67" and b.auto_step_s == pytest.approx(x / om, rel=1e-6)
    assert 20.0 / b.step() == np.ceil(20.0 / (x / om))  # a whole number of steps
    # RK44 asked for: its own accuracy limit at a 150 Hz mode
    om = 2 * np.pi * 150.0
    x = _root(lambda x: om * 8.3e-3 * x**4 * np.sqrt(1 + x * x) / w_of(om) - 5e-3)
    assert RunSettings(solver="rk44").resolved([5.0, 150.0], 0.003).auto_step_s == pytest.approx(x / om, rel=1e-6)
    # a 3 kHz mode far above the band: its response is no narrower than its distance to the
    # band's top, ω − 2π·200 Hz (the stability bound, x = √2, would leave a pole error of
    # 0.9 % for RK67: accuracy binds first)
    om = 2 * np.pi * 3000.0
    c = st.resolved([5.0, 3000.0], 0.003)
    p, k = {"rk44": (4, 8.3e-3), "rk67": (6, 6.4e-4)}[c.solver]
    x = _root(lambda x: om * k * x**p * np.sqrt(1 + x * x) / (om - 2 * np.pi * 200.0) - 5e-3)
    assert c.auto_step_s == pytest.approx(x / om, rel=1e-6) and x < np.sqrt(2)
    # steps_per_period given: the old rule, 1 / (steps_per_period · max(f_exc, f_mode))
    assert 20.0 / RunSettings(steps_per_period=10.0, mode_max_hz=233.3).step() == pytest.approx(46660)
    # the exact solver: the 2 kHz sample interval, one step per sample ((Ωh)⁶/46080 = 1.3e-6 ≤ 1e-5)
    e = RunSettings(solver="exact").resolved([5.0, 190.0], 0.003)
    assert (e.step(), e.output_every()) == (pytest.approx(1 / 2000), 1)
