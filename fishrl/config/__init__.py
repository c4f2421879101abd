"""The typed config tree: every Hydra group's schema, and the three CLIs' top-level configs.

These dataclasses are registered in Hydra's ConfigStore (`register_configs`, run on import), so a
misspelt key or a value of the wrong type is refused while the config is composed; range and
cross-field checks live in each `__post_init__`, which `OmegaConf.to_object` runs. Both happen
before a run folder exists (`fishrl.cli.check_config`). The factories take the typed objects
(`make_core(fish: FishParams, ...)`).

No torch, numpy or TorchRL here: the CLIs import this module to answer `--help` and config errors
fast, and everything heavier imports it.

One module per concept: `physics` (fish, sim), `task`, `observation` (reward, obs, env), `agent`,
`train` (the training loop's groups and `TrainConfig`), `machine` (the device and memory a run
asks of the machine), `evaluate` (suites, controller, `EvalConfig`), `simulate`, `design`
(`fishrl-design`); `checks` holds the shared checks and `convert` the conversion (`typed`,
`explain`). Import from here (`from fishrl.config import TrainConfig`).
"""

from __future__ import annotations

import dataclasses
import types

from fishrl.config import agent, design, evaluate, observation, physics, simulate, task, train
from fishrl.config.agent import (  # noqa: F401
    ALGORITHMS,
    CRITIC_INPUTS,
    LOSS_FUNCTIONS,
    NOISE_PROCESSES,
    ActorConfig,
    AgentConfig,
    CriticConfig,
    ExplorationConfig,
    SACConfig,
    TD3Config,
    cnn_cells,
)
from fishrl.config.checks import (  # noqa: F401
    MAX_SEED,
    MAX_STEPS_PER_ACTION,
    MAX_TORCH_THREADS,
)
from fishrl.config.convert import (  # noqa: F401
    SCHEMAS,
    check_keys,
    explain,
    from_mapping,
    typed,
)
from fishrl.config.design import (  # noqa: F401
    DesignConfig,
    DesignStudyConfig,
    GaitConfig,
)
from fishrl.config.evaluate import (  # noqa: F401
    EVAL_SUITES,
    SUITE_SCHEMAS,
    EvalConfig,
    LineSuite,
    RobustnessSuite,
    StrokeControllerConfig,
    SuiteConfig,
    WaypointsSuite,
    YawGridSuite,
    YawManoeuvreSuite,
)
from fishrl.config.machine import (  # noqa: F401
    DEVICES,
    check_memory,
    device_name,
    resolve_device,
)
from fishrl.config.observation import (  # noqa: F401
    CAMERA_FRAMES,
    COMMAND_FIELDS,
    EFFORT_ON,
    FILLERS,
    OBS_KEYS,
    OBS_KEYS_HINT,
    OBS_MODES,
    STATE_EXTRA_FIELDS,
    TEMPERATURE_FIELDS,
    TEMPERATURE_SCALE,
    VECTOR_FIELDS,
    BodyShape,
    CameraConfig,
    EnvConfig,
    ObsConfig,
    RenderConfig,
    RewardConfig,
    check_fish_drawn,
    image_channels,
    obs_of,
)
from fishrl.config.physics import (  # noqa: F401
    ANGLE_OF_ATTACK,
    FIXED_PARAMS,
    HEATING,
    INTEGRATORS,
    PARAM_NAMES,
    PRECISIONS,
    SIM_BACKENDS,
    FishParams,
    SimConfig,
)
from fishrl.config.simulate import (  # noqa: F401
    SimulateConfig,
)
from fishrl.config.task import (  # noqa: F401
    TASK_NAMES,
    TASK_SCHEMAS,
    LineConfig,
    SpeedCommand,
    TargetOutputs,
    TaskConfig,
    WaypointsConfig,
    YawConfig,
)
from fishrl.config.train import (  # noqa: F401
    LOGGER_BACKENDS,
    MAX_EVAL_S,
    MIN_GRID_STEP_DEG,
    STORAGES,
    VALIDATION_SCORES,
    VALIDATION_SUITES,
    WANDB_MODES,
    BufferConfig,
    CheckpointConfig,
    ClusterConfig,
    CollectorConfig,
    DistillConfig,
    LoggerConfig,
    TrainConfig,
    ValidationConfig,
    problem_changes,
)

__all__ = [n for n, v in dict(globals()).items() if not n.startswith("_") and not isinstance(v, types.ModuleType)]
__all__.remove("annotations")

SCHEMAS.update(
    (c.__name__, c)
    for m in (physics, task, observation, agent, train, evaluate, simulate, design)
    for c in vars(m).values()
    if isinstance(c, type) and dataclasses.is_dataclass(c)
)


def register_configs() -> None:
    """Put the schemas in Hydra's ConfigStore: the CLIs' top-level configs name `<cli>_schema`
    first in their defaults list, each task and eval file names `/schema/<group>/<name>`; and the
    `path_safe` resolver, which names the run folder."""
    from hydra.core.config_store import ConfigStore
    from omegaconf import OmegaConf

    from fishrl.run.files import path_safe

    OmegaConf.register_new_resolver("path_safe", path_safe, replace=True)  # conf/train.yaml's run folder
    cs = ConfigStore.instance()
    cs.store(name="train_schema", node=TrainConfig)
    cs.store(name="evaluate_schema", node=EvalConfig)
    cs.store(name="simulate_schema", node=SimulateConfig)
    cs.store(name="design_schema", node=DesignStudyConfig)
    for name, node in TASK_SCHEMAS.items():
        cs.store(group="schema/task", name=name, node=node)
    for name, suite in SUITE_SCHEMAS.items():
        cs.store(group="schema/eval", name=name, node=suite)


register_configs()
