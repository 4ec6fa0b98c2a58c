"""``--set`` items that change nothing are refused, naming the key; the same keys where the
experiment reads them are accepted (the negative controls)."""

import pytest

from cobotgear_cli.config import load_config
from cobotgear_cli.errors import ConfigError


@pytest.mark.parametrize(
    "experiment,item,needle",
    [
        ("point-to-point", "controller={}", "empty table"),
        ("point-to-point", "task={laps=2}", "task.laps"),
        ("point-to-point", "task.laps=3", "task.laps"),
        ("point-to-point", "human.reaches=[]", "human.reaches"),
        ("point-to-point", "human.replay_csv=x.csv", "human.replay_csv"),
        ("point-to-point", "scene.object_mass_kg=0.2", "scene.object_mass_kg"),
        ("triangle", "task.goal=[0.3,0.8,0.7]", "task.goal"),
        ("triangle", "human.random.mean_interval_s=2", "human.random"),
        ("pick-and-place", "task.laps=2", "task.laps"),
    ],
)
def test_a_key_the_experiment_does_not_read_is_refused(experiment, item, needle):
    with pytest.raises(ConfigError, match=needle):
        load_config(experiment, [item])


@pytest.mark.parametrize(
    "experiment,items",
    [
        ("triangle", ["task.laps=1"]),
        ("point-to-point", ["task.goal=[0.3,0.8,0.7]"]),
        ("pick-and-place", ["scene.object_mass_kg=0.2"]),
        ("triangle", ["human.motion=random", "human.random.mean_interval_s=2"]),
        ("point-to-point", ["controller={d_at=0.25}"]),
    ],
)
def test_the_same_keys_where_they_are_read_are_accepted(experiment, items):
    load_config(experiment, items)


def test_program_overrides_are_not_checked():
    """``values`` come from the program (fault matrix, evaluation), not from a user."""
    load_config("triangle", values={"task.laps": 1})
