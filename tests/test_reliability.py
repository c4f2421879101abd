"""Reliability: bad inputs fail early and clearly, faults are contained, killed runs lose nothing."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import forkcli
import pandas as pd
import pytest
import torch
from conftest import compose_config

from fishrl.agents import CheckpointError, load_policy
from fishrl.agents.ddpg import make_ddpg_agent
from fishrl.cli import check_before_run, checked_config
from fishrl.collect import make_train_env
from fishrl.config import typed
from fishrl.errors import ConfigError
from fishrl.eval_cli import run_eval
from fishrl.train import train
from fishrl.update import make_update, update

ROOT = Path(__file__).resolve().parents[1]
CONF = ROOT / "conf"
BIN = Path(sys.executable).parent


def compose_cfg(name: str, *overrides: str):
    return compose_config(name, *overrides)


BAD_TRAIN = [
    ("+fish.Mf=1", ["unknown key 'fish.Mf'", "Did you mean 'M_f'"]),
    ("fish.M_f=-1", ["fish.M_f = -1.0", "must be > 0"]),
    ("fish.J_z=0", ["fish.J_z = 0.0", "must be > 0"]),
    ("fish.K_D=big", ["fish.K_D = 'big'", "must be a number"]),
    ("sim.t_s=-0.01", ["sim.t_s = -0.01", "positive"]),
    ("sim.t_s=0.03", ["sim.t_s = 0.03 does not divide sim.t_a = 0.5"]),
    ("sim.integrator=rk45", ["sim.integrator = 'rk45'", "'rk4', 'euler'"]),
    ("task.name=swim", ["task.name = 'swim'", "waypoints"]),
    ("+task.treshold_deg=5", ["unknown key 'task.treshold_deg'", "threshold_deg"]),
    ("task.threshold_deg=ten", ["task.threshold_deg = 'ten'", "must be a number"]),
    ("reward.Q=[1.0,2.0]", ["reward.Q has 2 entries", "needs 4"]),
    ("reward.R=[0.1,0.1,0.1]", ["reward.R has 3 entries", "needs 4"]),
    ("reward.effort_on=power", ["reward.effort_on = 'power'", "voltages"]),
    ("obs.mode=rgb", ["obs.mode = 'rgb'", "pixels", "state"]),
    ("env.num_envs=0", ["env.num_envs = 0", ">= 1"]),
    ("+agent.lr=0.1", ["unknown key 'agent.lr'", "lr_actor"]),
    ("agent.batch_size=abc", ["agent.batch_size = 'abc'", "must be an integer"]),
    ("agent.gamma=1.5", ["agent.gamma = 1.5", "(0, 1]"]),
    ("agent.actor.hidden=[300,abc]", ["agent.actor.hidden[1] = 'abc'", "must be an integer"]),
    ("agent.critic.input=pixels", ["agent.critic.input = 'pixels'", "state"]),
    ("collector.frames_per_batch=7", ["collector.frames_per_batch = 7 is not a multiple of env.num_envs = 2"]),
    ("buffer.storage=disk", ["buffer.storage = 'disk'", "memmap"]),
    ("logger.backend=neptune", ["logger.backend = 'neptune'", "tensorboard"]),
    ("torch_threads=0", ["torch_threads = 0", "[1, 1024]"]),
    ("validation.interval_frames=-5", ["validation.interval_frames must be >= 0"]),
    ("+validation.every=5", ["unknown key 'validation.every'", "interval_frames"]),
    ("+lr=0.1", ["unknown key 'train.lr'"]),
    # right type, out of range: refused before any work, not later
    ("reward.eta=inf", ["reward: eta = inf", "finite"]),
    ("reward.Q=[nan,0.05,0.0,0.01]", ["Q = [nan, 0.05, 0.0, 0.01]", "finite"]),
    ("agent.exploration.variance=nan", ["agent.exploration.variance = nan", "finite"]),
    ("agent.lr_actor=inf", ["agent.lr_actor = inf", "finite number > 0"]),
    ("agent.tau=5", ["agent.tau = 5.0 must be in (0, 1]"]),
    ("agent.lr_end=2", ["agent.lr_end = 2.0 must be in [0, 1]"]),
    ("agent.lr_annealing_frames=0", ["agent.lr_annealing_frames = 0 must be >= 1"]),
    ("agent.utd_ratio=0", ["agent.utd_ratio = 0.0", "> 0"]),
    ("agent.utd_ratio=nan", ["agent.utd_ratio = nan", "> 0"]),
    ("agent.loss_function=l3", ["agent.loss_function = 'l3' is unknown", "smooth_l1"]),
    ("seed=-1", ["seed = -1 must be >= 0"]),
    ("env.t_total=inf", ["env.t_total = inf", "finite"]),
    ("buffer.size=8", ["buffer.size = 8 is smaller than agent.batch_size = 16"]),
    ("checkpoint.interval_frames=-1", ["checkpoint.interval_frames = -1 must be >= 1"]),
    ("logger.interval_frames=0", ["logger.interval_frames = 0 must be >= 1"]),
    ("device=tpu", ["device = 'tpu' is unknown"]),
    # TD3, SAC and domain randomization
    ("agent.algorithm=ppo", ["agent.algorithm = 'ppo' is unknown", "td3"]),
    ("agent=td3 agent.td3.policy_delay=0", ["agent.td3.policy_delay = 0 must be >= 1"]),
    ("agent=sac agent.sac.lr_alpha=0", ["agent.sac.lr_alpha = 0.0", "> 0"]),
    ("agent.exploration.process=pink", ["agent.exploration.process = 'pink' is unknown", "gaussian"]),
    ("+env.randomize.l1=[0.5,2.0]", ["env.randomize.l1 is not a parameter that can be randomized", "J_z"]),
    ("+env.randomize.J_z=[2.0,0.5]", ["env.randomize.J_z = [2.0, 0.5]", "0 < low <= high"]),
    # path following
    ("task.retarget_prob=1.5", ["task.retarget_prob = 1.5", "probability in [0, 1]"]),
    ("task.speed_command.go_prob=1.5", ["task.speed_command.go_prob = 1.5", "probability in [0, 1]"]),
    ("task.speed_command.go=-1", ["task.speed_command.go = -1.0", ">= 0 cm/s"]),
    (
        "task.speed_command.enabled=true task.terminate_on_speed=true",
        ["task.speed_command.hold = 0 with task.terminate_on_speed = true", "task.terminate_on_speed=false"],
    ),
    ("validation.suite=maze", ["validation.suite = 'maze'", "paths"]),
    ("validation.score=last", ["validation.score = 'last'", "hold"]),
    # once accepted, then failing or silently wrong after the run folder existed
    ("agent.actor.kernel=0", ["agent.actor.kernel = 0 must be an integer >= 1"]),
    ("agent.actor.stride=0", ["agent.actor.stride = 0 must be an integer >= 1"]),
    ("agent.actor.conv_channels=-8", ["agent.actor.conv_channels = -8"]),
    ("agent.critic.hidden=[64,-1]", ["agent.critic.hidden = [64, -1]", "integers >= 1"]),
    ("obs.shape.points=0", ["obs.shape.points = 0", ">= 8"]),
    ("seed=99999999999999999999", ["seed = 99999999999999999999 must be <="]),
    ("task.init_range_deg=[5]", ["task.init_range_deg = [5.0] must have 2 entries"]),
    ("task=line task.init_poses=[]", ["task.init_poses is empty"]),
    ("agent.lr_actor=1e300", ["agent.lr_actor = 1e+300 must be <= 1"]),
    ("task.target_deg=nan", ["task.target_deg = nan must hold finite numbers"]),
    ("task.targets.speed=nan", ["task.targets.speed = nan"]),
    ("task=line task.g=[0,1,nan]", ["task.g = [0.0, 1.0, nan]"]),
    ("task=waypoints task.init_pose=[nan,0,0]", ["task.init_pose = [nan, 0.0, 0.0]"]),
    ("validation.suite=paths validation.line_poses=[]", ["validation.line_poses is empty"]),
    ("validation.suite=paths validation.waypoints=[]", ["validation.waypoints = []"]),
    ("torch_threads=100000", ["torch_threads = 100000 must be an integer in [1, 1024]"]),
    ("logger.wandb_mode=bogus", ["logger.wandb_mode = 'bogus' is unknown", "offline"]),
    ("obs.rho=inf", ["obs.rho = inf must be a number of pixels per cm in [0.01, obs.size = 128]"]),
    ("obs.rho=1e30", ["obs.rho = 1e+30 must be a number of pixels per cm"]),
    ("obs.rho=9", ["obs.rho = 9 px/cm with obs.size = 128 does not draw the fish", "Choose obs.rho in [0.485, 7.62]"]),
    ("obs.shape.body_mid=nan", ["obs.shape.body_mid = nan"]),
    ("sim.t_s=1e-9", ["sim.t_s = 1e-09 gives 5e+08 physics steps per action"]),
    ("validation.offset_deg=nan", ["validation.offset_deg = nan"]),
    ("sim.t_a=inf", ["sim.t_a = inf must be a positive, finite number"]),
    # memory estimated before work, refused with the figure
    ("validation.step_deg=1e-7", ["validation.step_deg = 1e-07 gives 3.6e+09 targets"]),
    ("obs.size=100000", ["would need ~", "GiB of RAM"]),
    ("agent.actor.hidden=[60000,60000]", ["would need ~", "Make agent.actor.hidden or agent.actor.conv_channels"]),
    ("agent.actor.conv_channels=100000", ["would need ~", "agent.actor.conv_channels smaller"]),
    ("agent.utd_ratio=1000000", ["would need ~", "the update's draw (agent.utd_ratio x collector.frames_per_batch)"]),
    ("collector.frames_per_batch=100000000", ["would need ~", "Make agent.utd_ratio x collector.frames_per_batch"]),
    ("buffer.size=1000000000000 collector.total_frames=1000000000000", ["would need ~", "use buffer=memmap"]),
    ("distill.teacher=nowhere.pt", ["distill.teacher = 'nowhere.pt' is not a file", "obs=state policy"]),
    ("distill.beta_decay=2", ["distill.beta_decay = 2.0 must be in [0, 1]"]),
    ("distill.frames_per_iteration=0", ["distill.frames_per_iteration = 0 must be an integer >= 1"]),
    ("distill.hold_weight=0", ["distill.hold_weight = 0.0 must be a finite number > 0"]),
    ("distill.aux_weight=-1", ["distill.aux_weight = -1.0 must be a finite number >= 0"]),
    (
        "obs=state distill.aux_weight=1 distill.teacher=docs/runs/yaw_hold_l1_stronger_seed0/checkpoints/"
        "policy_best.pt",
        ["distill.aux_weight = 1 trains a head on the CNN's features", "obs=state has no CNN"],
    ),
    ("logger.plot_interval_s=-1", ["logger.plot_interval_s = -1.0 must be a finite number >= 0"]),
]

BAD_EVAL = [
    ("eval.duration_s=-5", ["eval.duration_s = -5", "> 0"]),
    ("+eval.speed=3", ["unknown key 'eval.speed'"]),
    ("eval.step_deg=ten", ["eval.step_deg = 'ten'", "number"]),
    ("eval.suite=spin", ["eval.suite = 'spin'", "yaw_grid"]),
    ("controller.kp=abc", ["controller.kp = 'abc'", "must be a number"]),
    ("+controller.ki=1.0", ["unknown key 'controller.ki'"]),
    ("obs_mode=rgb", ["obs_mode = 'rgb'", "pixels, state or camera"]),
    ("+fish.Jz=1", ["unknown key 'fish.Jz'", "J_z"]),
    ("eval.step_deg=0", ["eval.step_deg = 0.0 must be > 0"]),
    ("policy=runs/a=b/policy.pt", ["cannot parse the command line", "must be quoted for Hydra"]),
    ("eval.threshold_deg=-1", ["eval.threshold_deg = -1.0 >= 0"]),
    ("eval=robustness eval.factors=[]", ["eval.factors = []", "numbers > 0"]),
    ("eval=robustness eval.groups=[[J_z],[V_max]]", ["eval.groups[1] = ['V_max']", "choose from"]),
    ("controller.theta_error_index=99", ["controller.theta_error_index = 99 is not a column"]),
    ("eval=waypoints +eval.task.bogus=1", ["unknown key 'eval.task.bogus'"]),
    ("eval=line eval.task.init_poses=[]", ["task.init_poses is empty"]),
    ("controller.v_max=nan", ["controller.v_max = nan"]),
    ("torch_threads=100000", ["torch_threads = 100000 must be an integer in [1, 1024]"]),
    ("eval.duration_s=1e12", ["eval.duration_s = 1e+12 must be <= 86400 s"]),
    ("eval.step_deg=1e-7", ["eval.step_deg = 1e-07 must be >= 0.1"]),
]


def _refused_before_the_run_folder(capsys, app: str, args: list[str], run_dir: Path, words: list[str]) -> None:
    """The command line is refused with exit code 2 and one message naming the key, and Hydra
    never gets to make the run folder."""
    with pytest.raises(SystemExit) as info:
        check_before_run(app, [*args, f"hydra.run.dir={run_dir}"])
    message = capsys.readouterr().err
    assert info.value.code == 2, message
    for w in words:
        assert w in message, message
    assert not run_dir.exists()


# the fast layer (make test-fast) keeps the first dozen cases (fish, sim, task, reward keys); each
# case composes twice (~0.6 s), so the rest run with the slow tests
FAST_BAD_TRAIN = 12


@pytest.mark.parametrize(
    ("override", "words"),
    [pytest.param(*case, marks=[pytest.mark.slow] if i >= FAST_BAD_TRAIN else []) for i, case in enumerate(BAD_TRAIN)],
    ids=[o for o, _ in BAD_TRAIN],
)
def test_bad_train_inputs_fail_before_any_work(tmp_path, capsys, override, words):
    with pytest.raises(ConfigError) as info:
        checked_config("train", ["experiment=debug", *override.split()])
    for w in words:
        assert w in str(info.value), str(info.value)
    _refused_before_the_run_folder(capsys, "train", ["experiment=debug", *override.split()], tmp_path / "run", words)


@pytest.mark.parametrize(("override", "words"), BAD_EVAL, ids=[o for o, _ in BAD_EVAL])
def test_bad_eval_inputs_fail_before_any_work(tmp_path, capsys, override, words):
    with pytest.raises(ConfigError) as info:
        checked_config("evaluate", ["policy=baseline", *override.split()])
    for w in words:
        assert w in str(info.value), str(info.value)
    _refused_before_the_run_folder(capsys, "evaluate", ["policy=baseline", *override.split()], tmp_path / "run", words)


def test_the_real_command_exits_2_on_bad_input_and_makes_no_folder(tmp_path):
    run_dir = tmp_path / "run"
    result = subprocess.run(
        [str(BIN / "fishrl-train"), "experiment=debug", "agent.lr_actr=0.1", f"hydra.run.dir={run_dir}"],
        capture_output=True,
        text=True,
        timeout=360,
    )
    assert result.returncode == 2, result.stderr
    assert "unknown key 'agent.lr_actr'. Did you mean 'lr_actor'?" in result.stderr
    assert not run_dir.exists()


@pytest.mark.parametrize(
    "args, said",
    [
        (
            ["-m", "seed=0,1", "+collector.total_frame=10"],
            "unknown key 'collector.total_frame'. Did you mean 'total_frames'",
        ),
        (["--multirun", "seed=0,1", "agent.actor.kernel=1000"], "agent.actor.kernel = 1000"),
        (["--config-name", "train", "fish.J_z=0"], "fish.J_z = 0.0"),
    ],
    ids=["multirun_typo", "multirun_bad_value", "config_name"],
)
def test_a_sweep_or_a_named_config_is_checked_before_hydra_too(tmp_path, capsys, args, said):
    """A typo under -m gave Hydra's raw error, advising +collector.total_frame=10; any argument
    starting with '-' skipped the whole check. A sweep is checked at each key's first value."""
    from fishrl.cli import check_before_run

    sweep = tmp_path / "sweep"
    with pytest.raises(SystemExit) as stop:
        check_before_run("train", ["experiment=debug", *args, f"hydra.sweep.dir={sweep}"])
    assert stop.value.code == 2 and said in capsys.readouterr().err and not sweep.exists()
    check_before_run("train", ["-m", "experiment=debug", "seed=0,1", "fish.J_z=0.0035,-1.0"])  # jobs check the rest


def test_the_learner_refuses_nan_losses_and_says_where_from():
    cfg = typed(compose_cfg("train", "experiment=debug", "obs=state"), "train")
    env = make_train_env(**cfg.env_groups())
    agent = make_ddpg_agent(env, cfg.agent)
    td = env.rollout(4, break_when_any_done=False).reshape(-1)
    good = td.select(
        "observation",
        "state",
        "action",
        ("next", "observation"),
        ("next", "state"),
        ("next", "reward"),
        ("next", "done"),
        ("next", "terminated"),
    )
    step = make_update(agent, 1.0)
    update(step, good.clone())  # a healthy batch passes
    bad = good.clone()
    bad["next", "reward"][0] = float("nan")
    with pytest.raises(FloatingPointError, match=r"loss/critic is nan.*all finite: False"):
        update(step, bad)


def _debug_cmd(run_dir: Path, *extra: str, checkpoint_every: int = 64) -> list[str]:
    return [
        str(BIN / "fishrl-train"),
        "experiment=debug",
        "collector.total_frames=480",
        f"checkpoint.interval_frames={checkpoint_every}",
        "logger.interval_frames=16",
        f"hydra.run.dir={run_dir}",
        *extra,
    ]


def _logged_rows(run_dir: Path) -> int:
    """metrics.csv's rows so far (0 while it is absent or holds only its header)."""
    try:
        return max(len((run_dir / "metrics.csv").read_text().splitlines()) - 1, 0)
    except OSError:
        return 0


def _frames_in_checkpoint(run_dir: Path) -> int:
    path = run_dir / "checkpoints" / "training_state.pt"
    try:
        return int(torch.load(path, weights_only=True)["counters"]["frames"])
    except Exception:  # noqa: BLE001 - mid-write or absent
        return 0


@pytest.mark.slow
@pytest.mark.parametrize("checkpoint_every", [64, 40])  # 40: checkpoints between two logged rows
def test_sigkill_mid_run_then_resume_auto_loses_and_repeats_nothing(tmp_path, checkpoint_every):
    run_dir = tmp_path / "run"
    cmd = _debug_cmd(run_dir, checkpoint_every=checkpoint_every)
    proc = forkcli.popen(cmd, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    unaligned = checkpoint_every % 16 != 0  # then kill after a checkpoint that falls between two rows

    def ready(frames: int) -> bool:
        return frames >= 128 and (not unaligned or frames % 16 != 0)

    deadline = time.time() + 900
    while time.time() < deadline and proc.poll() is None:
        if ready(_frames_in_checkpoint(run_dir)):  # frozen, then seen again: no checkpoint lands in between
            os.kill(proc.pid, signal.SIGSTOP)
            if ready(_frames_in_checkpoint(run_dir)):
                break
            os.kill(proc.pid, signal.SIGCONT)
        time.sleep(0.05)
    assert proc.poll() is None, "the run finished before it could be killed; make it longer"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    killed_at = _frames_in_checkpoint(run_dir)
    assert ready(killed_at) and killed_at < 480, killed_at
    result = forkcli.run([*cmd, "resume=auto"], cwd=tmp_path, capture_output=True, text=True, timeout=1800)
    assert result.returncode == 0, result.stderr[-2000:]
    assert (
        f"resumed from {run_dir / 'checkpoints' / 'training_state.pt'} at {killed_at} frames"
        in result.stdout + result.stderr
    )
    metrics = pd.read_csv(run_dir / "metrics.csv")
    assert metrics.frames.tolist() == list(range(16, 481, 16))  # every interval exactly once
    assert _frames_in_checkpoint(run_dir) == 480
    assert metrics["train/updates"].iloc[-1] == 472  # as a straight run: one per frame after the first 8


@pytest.mark.slow
def test_sigterm_checkpoints_and_exits_cleanly(tmp_path):
    run_dir = tmp_path / "run"
    proc = forkcli.popen(
        _debug_cmd(run_dir, "collector.total_frames=100000", "checkpoint.interval_frames=100000"),
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.time() + 900
    while not _logged_rows(run_dir) and proc.poll() is None and time.time() < deadline:
        time.sleep(0.2)
    assert proc.poll() is None, "the run ended before the signal"
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=360)
    assert proc.returncode == 0, err[-2000:]
    frames = _frames_in_checkpoint(run_dir)
    last_row = pd.read_csv(run_dir / "metrics.csv").frames.iloc[-1]
    assert frames > 0 and last_row % 16 == 0 and last_row <= frames < last_row + 16  # rows on the log grid only
    loop = torch.load(run_dir / "checkpoints" / "training_state.pt", weights_only=True)["loop"]
    assert loop["last"]["log"] == last_row and bool(loop["pending"]) == (frames > last_row)  # the rest, kept
    assert json.loads((run_dir / "status.json").read_text())["status"] == "stopped"  # a rerun resumes it


@pytest.mark.slow
def test_corrupt_checkpoints_are_reported_and_skipped(tmp_path, caplog):
    cfg = compose_cfg("train", "experiment=debug", "collector.total_frames=64", "checkpoint.interval_frames=32")
    train(cfg, tmp_path)
    ckpt = tmp_path / "checkpoints"
    assert (ckpt / "training_state.prev.pt").exists()
    first = pd.read_csv(tmp_path / "metrics.csv")
    state = ckpt / "training_state.pt"
    state.write_bytes(state.read_bytes()[:1000])  # a torn write: the file's first kilobyte
    with caplog.at_level("INFO"):
        resumed = train(compose_cfg("train", "experiment=debug", "collector.total_frames=96", "resume=auto"), tmp_path)
    assert resumed["frames"] == 96
    # it went on from the previous good state (32 frames), not from scratch: the first run's rows up
    # to 32 frames are kept as they were, the later ones were written again
    assert f"resumed from {ckpt / 'training_state.prev.pt'} at 32 frames" in caplog.text
    again = pd.read_csv(tmp_path / "metrics.csv")
    keep = [c for c in first.columns if not c.startswith("time/")]
    pd.testing.assert_frame_equal(again[again.frames <= 32][keep], first[first.frames <= 32][keep])
    assert again.frames.tolist() == sorted(set(again.frames)) and again.frames.iloc[-1] == 96
    for name in ("training_state.pt", "training_state.prev.pt"):
        (ckpt / name).write_bytes(b"garbage")
    with pytest.raises(CheckpointError, match="corrupt or partial"):
        train(compose_cfg("train", "experiment=debug", f"resume={tmp_path}"), tmp_path / "other")


def test_checkpoints_cannot_execute_code(tmp_path):
    marker = tmp_path / "pwned"

    class Evil:
        def __reduce__(self):
            return (os.system, (f"touch {marker}",))

    path = tmp_path / "policy.pt"
    torch.save({"format": "fishrl-policy-v2", "spec": Evil()}, path)
    with pytest.raises(CheckpointError, match="corrupt or partial"):
        load_policy(path)
    assert not marker.exists()


@pytest.mark.slow
def test_a_policy_for_another_observation_is_refused(tmp_path):
    train(compose_cfg("train", "experiment=debug", "collector.total_frames=32"), tmp_path)
    policy = tmp_path / "checkpoints" / "policy.pt"
    with pytest.raises(ConfigError, match="trained with obs=pixels"):
        run_eval(compose_cfg("evaluate", f"policy={policy}", "obs_mode=state"), tmp_path / "eval")


@pytest.mark.slow
def test_same_seed_gives_identical_eval_tables_and_training_metrics(tmp_path):
    a = train(compose_cfg("train", "experiment=debug", "collector.total_frames=48"), tmp_path / "a")
    b = train(compose_cfg("train", "experiment=debug", "collector.total_frames=48"), tmp_path / "b")
    ma, mb = (pd.read_csv(tmp_path / d / "metrics.csv") for d in ("a", "b"))
    keep = [c for c in ma.columns if not c.startswith("time/")]
    pd.testing.assert_frame_equal(ma[keep], mb[keep])
    assert a["frames"] == b["frames"]
    policy = tmp_path / "a" / "checkpoints" / "policy.pt"
    for suite in ("yaw_grid", "yaw_manoeuvre"):
        ea = run_eval(
            compose_cfg("evaluate", f"policy={policy}", f"eval={suite}", "eval.duration_s=10"), tmp_path / "e1"
        )
        eb = run_eval(
            compose_cfg("evaluate", f"policy={policy}", f"eval={suite}", "eval.duration_s=10"), tmp_path / "e2"
        )
        pd.testing.assert_frame_equal(ea, eb)
        assert (tmp_path / "e1" / f"{suite}_trajectories.csv").read_bytes() == (
            tmp_path / "e2" / f"{suite}_trajectories.csv"
        ).read_bytes()


@pytest.mark.slow
def test_physics_fault_in_training_is_contained(tmp_path):
    final = train(
        compose_cfg(
            "train", "experiment=debug", "obs=state", "fish.J_z=1e-30", "fish.K_M=0.0", "collector.total_frames=48"
        ),
        tmp_path,
    )
    metrics = pd.read_csv(tmp_path / "metrics.csv")
    assert metrics["train/physics_faults"].sum() > 0
    assert torch.isfinite(torch.tensor(metrics["loss/critic"].dropna().to_numpy())).all()
    assert final["frames"] == 48


@pytest.mark.slow
def test_resume_reads_tensors_only_and_a_buffer_only_from_its_own_timeline(tmp_path, caplog):
    """Everything resume reads is loaded without unpickling code (a crafted pickle in any of them
    runs nothing), and the replay buffer comes back exactly, but only with the training state it
    was saved with."""
    from fishrl.replay import make_replay_buffer
    from fishrl.run.checkpoint import buffer_file, load_buffer

    run = tmp_path / "run"
    over = ("experiment=debug", "obs=state", "collector.total_frames=48", "checkpoint.interval_frames=16")
    train(compose_cfg("train", *over), run)
    ckpt = run / "checkpoints"
    assert sorted(p.name for p in ckpt.glob("buffer-*.pt")) == [buffer_file(32), buffer_file(48)]  # latest, previous
    saved = torch.load(ckpt / buffer_file(48), weights_only=True)
    assert saved["frames"] == 48 and saved["data"]["action"].shape == (48, 2)
    cfg = typed(compose_cfg("train", *over), "train")
    buffer = make_replay_buffer(cfg.buffer, tmp_path)
    assert load_buffer(ckpt, buffer, frames=48, name=buffer_file(48))
    torch.testing.assert_close(buffer.storage[:48]["action"], saved["data"]["action"])
    assert buffer.writer.state_dict() == saved["writer"]
    assert not load_buffer(ckpt, make_replay_buffer(cfg.buffer, tmp_path), 32, buffer_file(48))  # another timeline

    marker = tmp_path / "pwned"

    class Evil:
        def __reduce__(self):
            return (os.system, (f"touch {marker}",))

    (ckpt / "buffer").mkdir()
    for name in (
        buffer_file(48),
        buffer_file(32),
        "buffer/prefetch.pkl",
        "training_state.prev.pt",
        "training_state.pt",
    ):
        torch.save({"format": "fishrl-training-state-v2", "payload": Evil()}, ckpt / name)
    crafted = make_replay_buffer(cfg.buffer, tmp_path)
    assert not load_buffer(ckpt, crafted, frames=48, name=buffer_file(48))  # refused, said, left empty
    assert "replay buffer not restored" in caplog.text and len(crafted) == 0 and not marker.exists()
    with pytest.raises(CheckpointError, match="no good checkpoint|corrupt or partial"):
        train(compose_cfg("train", *over, f"resume={run}"), tmp_path / "other")
    with pytest.raises(CheckpointError, match="no readable training state"):  # never a fresh start over it
        train(compose_cfg("train", *over, "resume=auto"), run)
    assert not marker.exists()


@pytest.mark.slow
def test_logging_more_often_than_learning_starts_does_not_crash_the_learning_curve(tmp_path):
    """logger.interval_frames=8 with 32 random warm-up frames: the first rows have no losses yet."""
    final = train(
        compose_cfg("train", "experiment=debug", "logger.interval_frames=8", "collector.init_random_frames=32"),
        tmp_path,
    )
    assert final["frames"] == 96 and (tmp_path / "learning_curve.png").exists()


def test_a_random_bytes_checkpoint_is_refused_without_torchs_unsafe_advice(tmp_path):
    path = tmp_path / "policy.pt"
    path.write_bytes(os.urandom(256))
    with pytest.raises(CheckpointError) as info:
        load_policy(path)
    assert "corrupt or partial" in str(info.value) and "weights_only=False" not in str(info.value)


@pytest.mark.slow
def test_a_second_process_on_a_run_folder_is_refused_and_a_killed_ones_lock_dies_with_it(tmp_path):
    from fishrl.run.folder import RunLocked

    run_dir = tmp_path / "run"
    proc = forkcli.popen(
        _debug_cmd(run_dir, "collector.total_frames=100000"),
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.time() + 900
    while not (run_dir / "metrics.csv").exists() and time.time() < deadline and proc.poll() is None:
        time.sleep(0.2)
    assert proc.poll() is None
    status_before = (run_dir / "status.json").read_text()
    with pytest.raises(RunLocked, match=rf"{run_dir} is in use by another training process \(pid {proc.pid}\)"):
        train(compose_cfg("train", "experiment=debug", "resume=auto"), run_dir)
    assert (run_dir / "status.json").read_text() == status_before  # the refused one touched nothing
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    final = train(compose_cfg("train", "experiment=debug", "collector.total_frames=480", "resume=auto"), run_dir)
    assert final["frames"] >= 480  # the lock died with the killed process: the resume ran


def _restore_into_fresh_agent(run_dir, cfg):
    """A new DDPG learner for `cfg`, restored from `run_dir`'s checkpoint as a resume does -> (agent, counters)."""
    from fishrl.run.checkpoint import load_resume_state, restore_training_state
    from fishrl.run.preflight import run_signature
    from fishrl.train import make_learner

    learner = make_learner(cfg, run_dir)
    counters, _, _ = restore_training_state(
        load_resume_state(str(run_dir), run_dir), learner, cfg.buffer, run_signature(cfg)
    )
    return learner.agent, counters


@pytest.mark.slow
def test_resume_applies_the_command_lines_learning_rates_and_says_so(tmp_path, caplog):
    """resume=... agent.lr_actor=0.05: the restored optimizer uses 0.05, not the checkpoint's 1e-4,
    and the log says which setting came from where, and nothing about the noise, which is the
    checkpoint's (0.1, not a float32 number); a different network is still refused."""
    noise = "agent.exploration.eps_end=0.1"
    train(compose_cfg("train", "experiment=debug", "obs=state", noise, "collector.total_frames=32"), tmp_path)
    cfg = typed(compose_cfg("train", "experiment=debug", "obs=state", noise, "agent.lr_actor=0.05"), "train")
    with caplog.at_level("WARNING"):
        agent, _ = _restore_into_fresh_agent(tmp_path, cfg)
    assert {g["lr"] for g in agent.optim_actor.param_groups} == {0.05}
    assert {g["lr"] for g in agent.optim_critic.param_groups} == {cfg.agent.lr_critic}
    assert "resume takes agent.lr_actor = 0.05 (the checkpoint had 0.0001) from the command line" in caplog.text
    assert "agent.exploration" not in caplog.text
    assert int(agent.optim_actor.state_dict()["state"][0]["step"]) > 0  # Adam's moments were restored


@pytest.mark.slow
def test_resume_continues_the_learning_rate_annealing_where_it_stopped(tmp_path, caplog):
    """agent.lr_end: a resumed run's rates are those of its frames so far, read from the config,
    and the resume reports no setting as changed (it compares the configured start, not the
    annealed value)."""
    over = ("experiment=debug", "obs=state", "agent.lr_end=0.1", "agent.lr_annealing_frames=64")
    train(compose_cfg("train", *over, "collector.total_frames=32"), tmp_path)
    from fishrl.update import lr_annealer

    cfg = typed(compose_cfg("train", *over), "train")
    with caplog.at_level("WARNING"):
        agent, counters = _restore_into_fresh_agent(tmp_path, cfg)
    assert "resume takes" not in caplog.text
    share = 1 - 0.9 * counters["frames"] / 64
    assert counters["frames"] == 32 and float(agent.optim_actor.param_groups[0]["lr"]) == pytest.approx(1e-4 * share)
    lr_annealer(agent, cfg.agent)(64)
    assert float(agent.optim_actor.param_groups[0]["lr"]) == pytest.approx(1e-5)
    assert float(agent.optim_critic.param_groups[0]["lr"]) == pytest.approx(cfg.agent.lr_critic * 0.1)
    constant = typed(compose_cfg("train", "experiment=debug", "obs=state"), "train").agent
    lr_annealer(agent, constant)  # resumed with lr_end=1: back to the configured constant rates
    assert [g["lr"] for g in agent.optim_actor.param_groups] == [1e-4]


@pytest.mark.slow
@pytest.mark.parametrize("name", ["../../escaped", "${oc.env:HOME}"])
def test_tracker_names_cannot_write_outside_the_run_folder(tmp_path, name):
    run = tmp_path / "a" / "b" / "run"
    train(compose_cfg("train", "experiment=debug", "collector.total_frames=16", f"name={name}"), run)
    written = {p.resolve() for p in tmp_path.rglob("*")}
    assert written and all(str(p).startswith(str(run.resolve())) or p in run.resolve().parents for p in written)
    logged = [p for p in (run / "torchrl").iterdir() if p.is_dir()]  # the tracker wrote here, nowhere else
    assert len(logged) == 1 and (logged[0] / "scalars").is_dir() and "/" not in logged[0].name


def test_simulate_refuses_an_unwritable_out_before_simulating(tmp_path, monkeypatch):
    import fishrl.simulate as simulate

    blocker = tmp_path / "a_file"  # a file where a folder would have to be (root may write anywhere)
    blocker.write_text("x")
    cfg = compose_cfg("simulate", f"out={blocker / 'deeper' / 'x.csv'}", "duration=1000")
    monkeypatch.setattr(simulate, "FishSimulator", lambda *a, **k: pytest.fail("simulated before refusing"))
    with pytest.raises(ConfigError, match="cannot write there"):
        simulate.run(cfg, tmp_path)  # refused before 1000 s of physics, not after


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"  # a zombie is gone too


@pytest.mark.slow
def test_killing_a_joblib_sweeps_parent_stops_its_workers_which_checkpoint_and_resume(tmp_path):
    """SIGKILL of the multirun's process: each joblib worker notices, checkpoints, says "stopped"
    and exits within seconds; the rerun resumes both jobs instead of skipping or racing them."""
    sweep = tmp_path / "sweep"
    cmd = [
        str(BIN / "fishrl-train"),
        "-m",
        "experiment=debug",
        "obs=state",
        "seed=0,1",
        "hydra/launcher=joblib",
        "hydra.launcher.n_jobs=2",
        f"hydra.sweep.dir={sweep}",
        "collector.total_frames=1200",
        "checkpoint.interval_frames=1200",
        "logger.interval_frames=200",
    ]
    parent = forkcli.popen(cmd, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    # each worker is frozen once it has logged a row, so that neither can finish its 1200 frames
    # while the other starts or while its watchdog (EndWithParent, 1 s) has yet to notice the kill
    frozen: dict[Path, int] = {}
    deadline = time.time() + 900
    while len(frozen) < 2:
        assert time.time() < deadline, "the sweep did not start"
        for job in sweep.glob("[01]_*"):
            if job not in frozen and _logged_rows(job):
                frozen[job] = int((job / ".lock").read_text())
                os.kill(frozen[job], signal.SIGSTOP)
        time.sleep(0.05)
    jobs = sorted(frozen)
    workers = [frozen[j] for j in jobs]
    assert parent.pid not in workers and all(map(_alive, workers))
    assert all(json.loads((j / "status.json").read_text())["status"] == "running" for j in jobs)
    parent.kill()
    parent.wait()
    time.sleep(1.5)  # longer than the watchdog's poll: it sees the parent gone as soon as it wakes
    for pid in workers:
        os.kill(pid, signal.SIGCONT)
    deadline = time.time() + 120
    while any(map(_alive, workers)) and time.time() < deadline:
        time.sleep(0.2)
    assert not any(map(_alive, workers)), "orphaned workers still training"
    for job in jobs:
        assert json.loads((job / "status.json").read_text())["status"] == "stopped"
        assert _frames_in_checkpoint(job) > 0
    stopped_at = [_frames_in_checkpoint(job) for job in jobs]
    rerun = forkcli.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=1800)
    assert rerun.returncode == 0, rerun.stderr[-2000:]
    for job, frames in zip(jobs, stopped_at):
        assert json.loads((job / "status.json").read_text())["status"] == "complete"
        assert f"at {frames} frames" in (job / "train.log").read_text()  # "resumed from ... at N frames"


class _Killed(BaseException):
    """Stands for a SIGKILL at one stage of a checkpoint (nothing after it runs)."""


@pytest.mark.slow
@pytest.mark.parametrize("stage", ["policy", "buffer", "state", "cleanup", "torn"])
def test_a_kill_at_any_stage_of_a_checkpoint_resumes_one_whole_generation(tmp_path, monkeypatch, caplog, stage):
    """Each checkpoint is a generation (buffer file, then the training state naming it, then the
    cleanup): killed before, between or after those writes, resume finds a state and the buffer of
    the same frame count, never a mixture, and the run ends like a straight one."""
    import fishrl.agents.checkpoint as checkpoint_module
    import fishrl.run.checkpoint as resume_module

    run = tmp_path / "run"
    over = ("experiment=debug", "obs=state", "checkpoint.interval_frames=16", "logger.interval_frames=24")
    train(compose_cfg("train", *over, "collector.total_frames=32"), run)  # generations at 16 and 32
    writes = {"policy": checkpoint_module, "buffer": resume_module, "state": resume_module}
    if stage in writes:
        module, real = writes[stage], writes[stage].atomic_save

        def dies_on_its_file(obj, path):
            wanted = {"policy": "policy.pt", "buffer": "buffer-", "state": "training_state.pt"}[stage]
            if Path(path).name.startswith(wanted):
                raise _Killed
            return real(obj, path)

        monkeypatch.setattr(module, "atomic_save", dies_on_its_file)
    elif stage == "cleanup":
        monkeypatch.setattr(resume_module, "_named_buffer", lambda path: (_ for _ in ()).throw(_Killed()))
    if stage == "torn":  # the checkpoint at 48 completes, then its state file is torn: back to 32's generation
        train(compose_cfg("train", *over, "collector.total_frames=48", "resume=auto"), run)
        latest = run / "checkpoints" / "training_state.pt"
        latest.write_bytes(latest.read_bytes()[:100])
    else:
        with pytest.raises(_Killed):
            train(compose_cfg("train", *over, "collector.total_frames=48", "resume=auto"), run)
        monkeypatch.undo()
    loaded = resume_module.load_resume_state("auto", run)
    state = loaded[0]
    expect = 48 if stage == "cleanup" else 32
    assert state["counters"]["frames"] == expect
    named = torch.load(run / "checkpoints" / state["buffer_file"], weights_only=True)
    assert named["frames"] == expect
    caplog.clear()
    final = train(compose_cfg("train", *over, "collector.total_frames=64", "resume=auto"), run)
    assert "replay buffer not restored" not in caplog.text
    assert final["frames"] == 64 and final["updates"] == 64 - 8
    rows = [24, 32, 48, 64] if expect == 48 else [24, 32, 56, 64]  # as straight runs to `expect`, then to 64
    assert pd.read_csv(run / "metrics.csv").frames.tolist() == rows


@pytest.mark.slow
def test_a_full_disk_is_refused_before_the_write_and_the_last_checkpoint_stays(tmp_path, monkeypatch):
    """No space for a checkpoint (injected): a clear error naming the folder and the megabytes, the
    previous checkpoint intact, status.json failed; a memmap buffer too big for its disk is refused
    before training; a real ENOSPC mid-write names the file; a status on a full disk is still written."""
    import errno
    import shutil
    from types import SimpleNamespace

    import fishrl.agents.checkpoint as checkpoint_module
    from fishrl.run.checkpoint import DiskFullError, load_resume_state
    from fishrl.run.folder import read_status, write_status
    from fishrl.run.job import _run_job

    run = tmp_path / "run"
    over = ("experiment=debug", "obs=state", "checkpoint.interval_frames=16")
    train(compose_cfg("train", *over, "collector.total_frames=16"), run)
    real = shutil.disk_usage
    monkeypatch.setattr(shutil, "disk_usage", lambda p: real(p)._replace(free=1000))
    hc = SimpleNamespace(overrides=SimpleNamespace(task=["x=1"]))
    cfg = compose_cfg("train", *over, "collector.total_frames=32", "resume=auto")
    with pytest.raises(
        DiskFullError, match=r"the checkpoint at 32 frames needs ~0\.\d+ MB in .*checkpoints, which has 0\.0 MB free"
    ):
        _run_job(lambda c, d: train(c, d), cfg, run, hc, multirun=False)
    assert read_status(run)["status"] == "failed" and "DiskFullError" in (run / "error.txt").read_text()
    assert load_resume_state("auto", run)[0]["counters"]["frames"] == 16
    policy = torch.load(run / "checkpoints" / "policy.pt", weights_only=True)
    assert policy["meta"]["frames"] == 16  # one generation: the policy was not written ahead of the state
    with pytest.raises(DiskFullError, match="buffer.storage=memmap with buffer.size=1000 needs"):
        train(compose_cfg("train", *over, "buffer=memmap", "buffer.size=1000"), tmp_path / "memmap")
    assert not (tmp_path / "memmap" / "metrics.csv").exists()
    monkeypatch.undo()

    def full(obj, f):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(checkpoint_module.torch, "save", full)
    with pytest.raises(
        OSError, match=r"no space left on the device for .*policy.pt \(the file it replaces is intact\)"
    ):
        train(compose_cfg("train", *over, "collector.total_frames=32", "resume=auto"), run)
    monkeypatch.undo()
    assert load_resume_state("auto", run)[0]["counters"]["frames"] == 16
    import fishrl.run.folder as folder_module

    def no_space(*_):
        raise OSError(errno.ENOSPC, "full")

    monkeypatch.setattr(folder_module, "atomic_write_text", no_space)  # the status file's atomic write
    write_status(run, "failed", error="OSError: no space")
    assert read_status(run) == {"status": "failed", "error": "OSError: no space"}


def test_the_disk_check_of_a_memmap_buffer_counts_what_its_files_hold_and_exact_space_suffices(tmp_path, monkeypatch):
    """A resumed memmap buffer rewrites its own files: only the rest of its size must be free. And
    a write that needs exactly the free bytes goes ahead."""
    import fishrl.run.checkpoint
    from fishrl.config import BufferConfig
    from fishrl.run.checkpoint import DiskFullError, require_memmap_space, require_space

    monkeypatch.setattr(fishrl.run.checkpoint, "free_bytes", lambda folder: (folder, 500_000))
    cfg = BufferConfig(size=1000, storage="memmap", scratch_dir=str(tmp_path / "buffer"))
    with pytest.raises(DiskFullError, match="needs ~1.0 MB .* 0.5 MB free"):
        require_memmap_space(cfg, tmp_path, per_transition=1000)  # 1 MB into 0.5 MB
    (tmp_path / "buffer").mkdir()
    (tmp_path / "buffer" / "observation.memmap").write_bytes(os.urandom(600_000))  # allocated, not sparse
    require_memmap_space(cfg, tmp_path, per_transition=1000)  # 0.4 MB more: fits
    require_space(tmp_path, 500_000, "exactly the free space")
    with pytest.raises(DiskFullError):
        require_space(tmp_path, 500_001, "one byte more")


def test_a_buffer_file_the_training_state_names_but_the_disk_lacks_is_said_and_skipped(tmp_path, caplog):
    from fishrl.config import BufferConfig
    from fishrl.replay import make_replay_buffer
    from fishrl.run.checkpoint import load_buffer

    buffer = make_replay_buffer(BufferConfig(size=10), tmp_path)
    assert not load_buffer(tmp_path, buffer, frames=48, name="buffer-000000000048.pt")
    assert "buffer-000000000048.pt is missing" in caplog.text and len(buffer) == 0


def test_the_counts_reliability_md_cites_are_the_counts_the_tests_hold():
    """docs/reliability.md says how many bad inputs are tried; those numbers must be the tests' own."""
    import re

    import test_simulate

    doc = (Path(__file__).resolve().parents[1] / "docs" / "reliability.md").read_text()
    doc = " ".join(doc.split())
    files = next(m for m in test_simulate.test_bad_input_files_are_refused.pytestmark if m.name == "parametrize").args[
        1
    ]
    cited = {
        r"are (\d+) training overrides \(`BAD_TRAIN`\)": len(BAD_TRAIN),
        r"and (\d+) evaluation overrides \(`BAD_EVAL`": len(BAD_EVAL),
        r"`fishrl-simulate` has (\d+) malformed input files": len(files),
    }
    for pattern, count in cited.items():
        match = re.search(pattern, doc)
        assert match, f"docs/reliability.md no longer says {pattern!r}"
        assert int(match.group(1)) == count, f"docs/reliability.md: {match.group(0)!r}, but the tests hold {count}"
