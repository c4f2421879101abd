"""fishrl.cli: the commands' own flags, answered before any config is composed."""

from __future__ import annotations

import importlib.metadata
import subprocess
from pathlib import Path

import forkcli
import pytest
from conftest import BIN

import fishrl
from fishrl.cli import check_before_run, checked_config
from fishrl.errors import ConfigError


@pytest.mark.parametrize("command", ["train", "eval", "simulate", "figures", "report"])
def test_every_command_prints_the_packages_version(command, tmp_path):
    done = forkcli.run([str(BIN / f"fishrl-{command}"), "--version"], cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip() == f"fishrl-{command} (fishrl) {fishrl.__version__}"
    assert fishrl.__version__ == importlib.metadata.version("fishrl")  # one version: the package's metadata
    assert list(tmp_path.iterdir()) == []  # no run folder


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
