"""The model against the SPEC's facts, an independent transcription, and its invariants."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from fishrl.config import from_mapping
from fishrl.errors import ConfigError, PhysicsError
from fishrl.inputs import SquareInput, StepInput
from fishrl.physics import FishParams, FishSimulator, SimConfig, rest_state, stack_params
from fishrl.physics.state import IDX

import reference_model as ref

BACKENDS = ["numba", "eager"]


def make(backend="numba", precision="float64", batch_size=1, params=None, **sim):
    return FishSimulator(params, SimConfig(backend=backend, precision=precision, **sim), batch_size)


def run(sim: FishSimulator, actions: torch.Tensor, state: torch.Tensor | None = None) -> torch.Tensor:
    """Trajectory `(n + 1, B, 14)` of every physics step; actions `(n_actions, B, 2)`."""
    state = rest_state(sim.batch_size, sim.dtype) if state is None else state
    return sim.rollout(state, actions.to(sim.dtype))


def random_actions(n_actions, batch_size=1, seed=0, scale=25.0):
    g = torch.Generator().manual_seed(seed)
    return (torch.rand(n_actions, batch_size, 2, generator=g, dtype=torch.float64) * 2 - 1) * scale


def deg(x):
    return torch.rad2deg(torch.as_tensor(x))


# --------------------------------------------------------------------------- SPEC facts
@pytest.mark.slow
def test_step_response_25V_matches_spec():
    sim = make()
    actions = StepInput(u1=0.0, u2=25.0).actions(20, 0.5).unsqueeze(1)
    traj = run(sim, actions)[:, 0]
    psi2 = deg(sim.outputs(traj).psi2)  # one fish's parameters broadcast over time
    final = psi2[-1].item()
    assert final == pytest.approx(47.2, abs=0.05)
    t63 = (psi2 >= 0.632 * final).nonzero()[0].item() * 0.01
    assert t63 == pytest.approx(0.88, abs=0.015)
    assert traj[-1, IDX["dT4"]].item() == pytest.approx(91.9, abs=0.02)
    assert traj[-1, IDX["dT3"]].item() == 0.0  # only m4 is heated
    # steady tail angle ~1.88 deg per volt (about 25 deg at 13.3 V)
    traj13 = run(sim, StepInput(u2=13.3).actions(20, 0.5).unsqueeze(1))[:, 0]
    psi13 = deg(sim.outputs(traj13).psi2[-1]).item()
    assert psi13 == pytest.approx(25.0, abs=0.3)


@pytest.mark.parametrize("backend", BACKENDS)
def test_joint_sign_conventions(backend):
    cases = torch.tensor([[25.0, 0.0], [-25.0, 0.0], [0.0, 25.0], [0.0, -25.0]], dtype=torch.float64)
    sim = make(backend, batch_size=4)
    state, _ = sim.advance(rest_state(4, sim.dtype), cases, n_steps=100)
    out = sim.outputs(state)
    a, b = state[:, IDX["dL1"]], state[:, IDX["dL3"]]
    # u1 > 0 heats m2: m2 contracts (a < 0) and psi1 < 0; u1 < 0 heats m1: psi1 > 0
    assert a[0] < 0 and out.psi1[0] < 0 and a[1] > 0 and out.psi1[1] > 0
    # u2 > 0 heats m4 (b < 0) and gives a positive tail angle; u2 < 0 heats m3 (b > 0), psi2 < 0
    assert b[2] < 0 and out.psi2[2] > 0 and b[3] > 0 and out.psi2[3] < 0
    # the idle joint stays straight
    assert out.psi2[:2].abs().max() == 0 and out.psi1[2:].abs().max() == 0
    # each muscle heats from its own voltage only
    temps = state[:, IDX["dT1"] : IDX["dT4"] + 1]
    assert (temps > 0).int().tolist() == [[0, 1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 1], [0, 0, 1, 0]]


def test_one_sided_stroke_turns_fish_about_180_in_20s():
    actions = SquareInput(amplitude=10, period=2.0, duty=0.5, one_sided=True).actions(40, 0.5)
    traj = run(make(), actions.unsqueeze(1))
    assert 150 < abs(deg(traj[-1, 0, IDX["theta"]]).item()) < 220
    speed = traj[:, 0, IDX["vx"]].hypot(traj[:, 0, IDX["vy"]])
    assert speed.max() < 1.0  # v* = 2 cm/s is never reached


# --------------------------------------------------------------------------- independent reference
def test_agrees_with_independent_adaptive_reference():
    """RK4 at t_s = 0.01 against a literal arccos transcription integrated by DOP853 (rtol 1e-10)."""
    actions = random_actions(40, seed=1)
    traj = run(make(), actions)[50::50, 0]
    expected = ref.rollout_adaptive(actions[:, 0].numpy())
    got = traj.numpy()
    sim_out = make().outputs(traj)
    angles = np.array([ref.joint_angles(s) for s in expected])
    assert np.degrees(np.abs(angles[:, 0] - sim_out.psi1.numpy())).max() < 0.05
    assert np.degrees(np.abs(angles[:, 1] - sim_out.psi2.numpy())).max() < 0.05
    assert np.abs(expected[:, 10:] - got[:, 10:]).max() < 0.02
    assert np.abs(expected[:, :2] - got[:, :2]).max() < 0.15
    # heading: RK4's error at t_s = 0.01 (the model's kinks at zero contraction cost it its order)
    # is a few degrees after 20 s, and it shrinks with t_s towards the reference
    assert np.degrees(np.abs(expected[:, 2] - got[:, 2])).max() < 5.0
    fine = run(make(t_s=0.0005), actions)[1000::1000, 0].numpy()
    assert np.degrees(np.abs(expected[:, 2] - fine[:, 2])).max() < 0.3


def test_reference_derivative_equals_package_derivative():
    """Same function, pointwise, at random states (checks the asin reformulation and the kernel)."""
    g = torch.Generator().manual_seed(3)
    states = torch.randn(64, 14, generator=g, dtype=torch.float64)
    states[:, [6, 8]] *= 0.4  # contractions within the physical range
    actions = (torch.rand(64, 2, generator=g, dtype=torch.float64) * 2 - 1) * 30
    got = make("eager", batch_size=64).derivative(states, actions).numpy()
    expected = np.array([ref.derivative(s, u) for s, u in zip(states.numpy(), actions.numpy())])
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9)


# --------------------------------------------------------------------------- invariants
@pytest.mark.parametrize("backend", BACKENDS)
def test_rest_stays_at_rest(backend):
    sim = make(backend, batch_size=3)
    state = rest_state(3, sim.dtype, x=torch.tensor([0.0, 1.0, -2.0]), theta=torch.tensor([0.0, 1.0, -3.0]))
    end, _ = sim.advance(state, torch.zeros(3, 2, dtype=sim.dtype), n_steps=200)
    assert torch.equal(end, state)


@pytest.mark.slow
@pytest.mark.parametrize("backend", BACKENDS)
def test_mirror_symmetry(backend):
    actions = random_actions(8, seed=4)
    sim = make(backend)
    plus, minus = run(sim, actions)[:, 0], run(sim, -actions)[:, 0]
    mirror = torch.tensor([1, -1, -1, 1, -1, -1, -1, -1, -1, -1], dtype=torch.float64)
    torch.testing.assert_close(minus[:, :10], plus[:, :10] * mirror, rtol=1e-9, atol=1e-12)
    # temperatures swap within each pair
    torch.testing.assert_close(minus[:, 10:], plus[:, [11, 10, 13, 12]], rtol=1e-9, atol=1e-12)
    assert plus[:, IDX["y"]].abs().max() > 1e-4  # the check is not vacuous


@pytest.mark.parametrize("backend", BACKENDS)
def test_inputs_clip_at_v_max(backend):
    sim = make(backend, batch_size=2)
    start = rest_state(2, sim.dtype)
    big = torch.tensor([[40.0, -1e6], [-26.0, 25.0001]], dtype=sim.dtype)
    clipped = torch.tensor([[25.0, -25.0], [-25.0, 25.0]], dtype=sim.dtype)
    a, _ = sim.advance(start, big)
    b, _ = sim.advance(start, clipped)
    assert torch.equal(a, b)
    # and V_max is a per-fish parameter
    low = make(backend, params=FishParams(V_max=10.0))
    c, _ = low.advance(rest_state(1, low.dtype), torch.tensor([[0.0, 25.0]], dtype=low.dtype))
    d, _ = low.advance(rest_state(1, low.dtype), torch.tensor([[0.0, 10.0]], dtype=low.dtype))
    assert torch.equal(c, d)


def test_muscle_voltages_split_each_input_into_its_pair_and_back():
    """u1 = -V1 + V2, u2 = -V3 + V4 with one muscle of each pair at 0 (SPEC); the inverse gives the
    clipped, signed input (what fishrl-simulate writes as u1, u2 and the effort term reads)."""
    from fishrl.physics.muscle import inputs_from_voltages, muscle_voltages

    u = torch.tensor([[-30.0, 10.0], [5.0, -25.0], [0.0, 30.0], [-7.5, -0.5]], dtype=torch.float64)
    volts = muscle_voltages(u, torch.full((4,), 25.0, dtype=torch.float64))
    expect = torch.tensor([[25, 0, 0, 10], [0, 5, 25, 0], [0, 0, 0, 25], [7.5, 0, 0.5, 0]], dtype=torch.float64)
    assert torch.equal(volts, expect)
    assert torch.equal(inputs_from_voltages(volts), u.clamp(-25.0, 25.0))


def test_a_parameter_table_of_one_row_serves_the_whole_batch():
    from fishrl.physics.params import param_table

    row = stack_params([FishParams(J_z=0.01)], torch.float64)
    table = param_table(row, batch_size=3, dtype=torch.float64)
    assert table.shape == (3, row.shape[1]) and torch.equal(table, row.repeat(3, 1))
    assert torch.equal(param_table([FishParams(J_z=0.01)], 3, torch.float64), table)


@pytest.mark.slow
@pytest.mark.parametrize("backend", BACKENDS)
def test_batch_equals_fish_one_by_one(backend):
    fish = [FishParams(), FishParams(J_z=0.01), FishParams(K_M=0.01, l3=4.0), FishParams(c_m=0.02)]
    table = stack_params(fish, torch.float64)
    actions = random_actions(4, batch_size=4, seed=5)
    start = rest_state(4, torch.float64, x=torch.arange(4.0), theta=torch.linspace(-3, 3, 4))
    batch = run(make(backend, batch_size=4, params=table), actions, start)
    for i, f in enumerate(fish):
        single = run(make(backend, params=f), actions[:, i : i + 1], start[i : i + 1])
        torch.testing.assert_close(batch[:, i], single[:, 0], rtol=0, atol=0)
    # the fish really differ
    assert (batch[-1, 0, IDX["theta"]] - batch[-1, 1, IDX["theta"]]).abs() > 1e-3


@pytest.mark.parametrize(
    "readings",
    [{}, {"angle_of_attack": "atan"}, {"heating": "pair_input"}],
    ids=["spec", "atan", "pair_input"],
)
def test_fused_kernel_agrees_with_eager_reference(readings):
    actions = random_actions(10, batch_size=3, seed=6)
    eager = run(make("eager", batch_size=3, **readings), actions)
    fused = run(make("numba", batch_size=3, **readings), actions)
    torch.testing.assert_close(fused, eager, rtol=1e-9, atol=1e-10)
    if not readings:
        return
    spec = run(make("numba", batch_size=3), actions)
    assert (spec - fused).abs().max() > 1e-6  # the reading changes the model
    if readings.get("heating") == "pair_input":  # literal Eq 6: both muscles heat, forces cancel
        assert fused[:, :, IDX["dL1"]].abs().max() == 0 and fused[:, :, IDX["x"]].abs().max() == 0


@pytest.mark.slow
def test_fused_kernel_agrees_with_eager_in_float32_on_its_parallel_path():
    """float32, 300 fish (the kernel's parallel path from 256 on, 2 threads), 20 s of random inputs:
    the heading agrees with the eager reference within 0.01 deg (0.003 deg measured), every state
    within 1e-3 relative; the serial and the parallel kernel give the same numbers."""
    actions = random_actions(40, batch_size=300, seed=9)
    eager = run(make("eager", "float32", batch_size=300), actions)
    parallel = run(make("numba", "float32", batch_size=300, num_threads=2), actions)
    serial = run(make("numba", "float32", batch_size=300, num_threads=1), actions)
    torch.testing.assert_close(parallel, serial, rtol=0, atol=0)
    heading = (parallel[..., IDX["theta"]].double() - eager[..., IDX["theta"]].double()).abs().max()
    assert deg(heading) < 0.01, deg(heading)
    torch.testing.assert_close(parallel, eager, rtol=1e-3, atol=1e-4)


def test_fused_kernel_agrees_with_eager_euler():
    actions = random_actions(2, batch_size=3, seed=6)
    euler_e = run(make("eager", batch_size=3, integrator="euler"), actions)
    euler_f = run(make("numba", batch_size=3, integrator="euler"), actions)
    torch.testing.assert_close(euler_f, euler_e, rtol=1e-9, atol=1e-10)


@pytest.mark.slow
@pytest.mark.parametrize("backend", BACKENDS)
def test_float32_close_to_float64(backend):
    actions = random_actions(10, seed=7)
    f64 = run(make(backend, "float64"), actions)
    f32 = run(make(backend, "float32"), actions)
    assert f32.dtype == torch.float32
    err = (f32.double() - f64).abs().max(dim=0).values[0]
    assert deg(err[IDX["theta"]]) < 0.05
    assert err[IDX["dT1"] :].max() < 1e-3
    assert err[: IDX["y"] + 1].max() < 1e-3


def test_rk4_converges_at_fourth_order_and_euler_at_first():
    """Smooth inputs (held steps of one sign) so no contraction crosses zero."""
    actions = StepInput(u1=-12.0, u2=20.0).actions(6, 0.5).unsqueeze(1)
    finest = run(make(t_s=0.0005), actions)[-1, 0]

    def error(ts, integrator):
        return (run(make(t_s=ts, integrator=integrator), actions)[-1, 0] - finest).abs().max().item()

    e1, e2 = error(0.02, "rk4"), error(0.01, "rk4")
    assert e2 < e1 and e1 / e2 > 10  # ~16 for 4th order
    f1, f2 = error(0.01, "euler"), error(0.005, "euler")
    assert 1.6 < f1 / f2 < 2.6  # ~2 for 1st order
    assert e2 < f2


def test_no_nan_over_a_300s_episode_of_random_actions():
    sim = make(precision="float32", batch_size=32)
    state = rest_state(32, sim.dtype, theta=torch.linspace(-3.1, 3.1, 32))
    g = torch.Generator().manual_seed(8)
    for _ in range(600):
        action = (torch.rand(32, 2, generator=g) * 2 - 1) * 25
        state, _ = sim.advance(state, action)
    assert torch.isfinite(state).all()
    assert state[:, IDX["omega"]].abs().max() < 50  # yaw damping bounds the spin


# --------------------------------------------------------------------------- bad parameters
@pytest.mark.parametrize(
    ("build", "words"),
    [
        (lambda: from_mapping(FishParams, {"M_f": 0}, "fish"), ["fish.M_f", "must be > 0"]),
        (lambda: from_mapping(FishParams, {"J_z": -1.0}, "fish"), ["fish.J_z", "must be > 0"]),
        (lambda: from_mapping(FishParams, {"Mf": 10.0}, "fish"), ["unknown key 'fish.Mf'", "Did you mean 'M_f'"]),
        (lambda: from_mapping(FishParams, {"K_D": "big"}, "fish"), ["fish.K_D", "must be a number"]),
        (lambda: from_mapping(FishParams, {"psi_dot_eps": 0.0}, "fish"), ["fish.psi_dot_eps", "must be > 0"]),
        (lambda: SimConfig(t_s=0.0), ["sim.t_s", "positive"]),
        (lambda: SimConfig(t_s=-0.01), ["sim.t_s", "positive"]),
        (lambda: SimConfig(t_s=0.03), ["does not divide", "sim.t_a = 0.5"]),
        (lambda: from_mapping(SimConfig, {"dt": 0.01}, "sim"), ["unknown key 'sim.dt'"]),
        (lambda: SimConfig(integrator="rk45"), ["sim.integrator", "rk4", "euler"]),
        (lambda: SimConfig(precision="float16"), ["precision", "float32"]),
    ],
)
def test_bad_parameters_name_the_key_and_the_fix(build, words):
    with pytest.raises(ConfigError) as info:
        build()
    for w in words:
        assert w in str(info.value)


def test_wrong_shapes_are_refused():
    for batch_size in (0, -1, 2.0):  # each fails either half of "an integer >= 1"
        with pytest.raises(ConfigError, match="must be an integer >= 1"):
            FishSimulator(batch_size=batch_size)
    sim = make(batch_size=2)
    with pytest.raises(ConfigError, match=r"expected \(2, 2\)"):
        sim.advance(rest_state(2, sim.dtype), torch.zeros(3, 2))
    with pytest.raises(ConfigError, match="one row per fish"):
        make(batch_size=3, params=stack_params([FishParams(), FishParams()]))
    table = stack_params([FishParams(), FishParams()])
    for wrong in (table[:, :-1], table[0]):  # a column short (2-D), a bare row (1-D)
        with pytest.raises(ConfigError, match=r"parameter table has shape .* expected \(B, "):
            make(batch_size=2, params=wrong)


@pytest.mark.parametrize("backend", BACKENDS)
def test_exploding_physics_raises_and_keeps_the_trajectory(backend):
    sim = make(backend, "float32", params=FishParams(J_z=1e-35, K_M=0.0))
    actions = SquareInput(amplitude=25).actions(20, 0.5).unsqueeze(1)
    with pytest.raises(PhysicsError, match="non-finite state") as info:
        run(sim, actions)
    kept = info.value.trajectory
    assert kept.shape[0] > 1 and torch.isfinite(kept[0]).all()
    assert f"by t = {(kept.shape[0] - 1) * sim.sim.t_s:.2f} s" in str(info.value)  # when, counted from t0 = 0


def test_a_rollout_may_end_inside_an_action_step():
    sim = make(batch_size=2)
    actions = random_actions(3, batch_size=2).to(sim.dtype)
    per_action = sim.sim.steps_per_action
    traj = sim.rollout(rest_state(2, sim.dtype), actions, n_steps=2 * per_action + 3)
    assert traj.shape == (2 * per_action + 4, 2, 14)
    state = traj[2 * per_action]
    last, _ = sim.advance(state, actions[2], 3)  # the third action held for 3 physics steps only
    torch.testing.assert_close(traj[-1], last, rtol=0, atol=0)


def test_theta_is_not_wrapped():
    actions = SquareInput(amplitude=25, period=2.0).actions(40, 0.5).unsqueeze(1)
    theta = run(make(), actions)[:, 0, IDX["theta"]]
    assert theta.abs().max() > math.pi  # the state integrates omega; wrapping happens in the task
