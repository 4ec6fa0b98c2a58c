"""Configuration: the schema of an experiment file (``schema``, with the tracker and fault
models in ``tracker`` and ``faults``) and its loading (``loading``: files, ``--set``
items, structured overrides). It imports no simulation."""

from cobotgear_cli.config.faults import FaultsConfig
from cobotgear_cli.config.loading import (
    config_from_dict,
    experiment_path,
    experiments_dir,
    load_config,
    parse_set,
    with_value,
    with_values,
)
from cobotgear_cli.config.motions import Placement, RandomReaches, Reach
from cobotgear_cli.config.schema import (
    SWEEP_KEYS,
    ExperimentConfig,
    ExperimentMeta,
    HumanConfig,
    RobotConfig,
    SceneConfig,
    SceneObject,
    SimConfig,
    SweepsConfig,
    SweepSpec,
    TaskConfig,
)
from cobotgear_cli.config.tracker import TrackerConfig

__all__ = [
    "SWEEP_KEYS",
    "ExperimentConfig",
    "ExperimentMeta",
    "FaultsConfig",
    "HumanConfig",
    "Placement",
    "RandomReaches",
    "Reach",
    "RobotConfig",
    "SceneConfig",
    "SceneObject",
    "SimConfig",
    "SweepSpec",
    "SweepsConfig",
    "TaskConfig",
    "TrackerConfig",
    "config_from_dict",
    "experiment_path",
    "experiments_dir",
    "load_config",
    "parse_set",
    "with_value",
    "with_values",
]
