"""The ablation's variants and its "changed nothing" sensor."""

import pandas as pd

from cobotgear_cli.config import load_config
from cobotgear_cli.controller.params import ControllerParams
from cobotgear_cli.study.ablation import READINGS, changed_runs, variants


def test_every_reading_names_a_real_key_whose_printed_value_differs_from_the_default():
    # a reading may be the default of section III and a repair of the tasks (I27)
    for r in READINGS:
        assert any(
            load_config(name, values=r.printed).controller != load_config(name).controller
            for name in ("point-to-point", "triangle")
        ), r.ref
        for key in r.printed:
            assert key.split(".", 1)[1] in ControllerParams.model_fields


def test_variants_are_default_each_reading_and_all_printed():
    vs = variants()
    assert vs[0].name == "default" and not vs[0].values
    assert [v.name for v in vs[1:-1]] == [r.ref for r in READINGS]
    every = vs[-1].values
    assert all(every[k] == val for r in READINGS for k, val in r.printed.items())


def _frame(duration):
    return pd.DataFrame(
        {
            "duration_s": duration,
            "min_d_ro_m": [0.1, 0.2],
            "path_length_m": [0.6, 0.7],
            "max_path_deviation_m": [0.0, 0.1],
            "mode_switches": [3, 3],
        },
        index=["a", "b"],
    )


def test_changed_counts_only_runs_that_differ():
    ref = _frame([3.0, 4.0])
    assert changed_runs(_frame([3.0, 4.0]), ref) == 0
    assert changed_runs(_frame([3.0, 4.1]), ref) == 1  # negative control: a change is seen
