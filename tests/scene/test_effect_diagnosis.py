"""An effect's DIAGNOSIS is checked when the effect files are discovered (yade_scripts/effects):
a bad entry names the file and the key, before any run. Pure Python."""
import types

import pytest

import effects
from effects import EffectError, _check_diagnosis

PARAMS = {"eta_twist": {"default": 0.5, "range": [0.0, 1.5], "units": "-", "doc": "x"}}


def _mod(**diag):
    base = {"strength": "eta_twist", "absent_at": 0.0, "plan": [0.25, 0.5]}
    return types.SimpleNamespace(NAME="twist", PARAMS=PARAMS, DIAGNOSIS={**base, **diag})


@pytest.mark.parametrize("diag, needle", [
    ({"plan": [0.25, 2.0]}, "DIAGNOSIS plan must be two strengths within [0.0, 1.5]"),
    ({"uncapped_with": "rolling_resistance"}, "uncapped_with must be a list of other effects' names"),
    ({"uncapped_with": ["twist"]}, "uncapped_with must be a list of other effects' names"),
    ({"uncapped_with": ["rolling_resistance"]}, "plan_uncapped (the plan beside uncapped_with) must be two strengths"),
    ({"uncapped_with": ["rolling_resistance"], "plan_uncapped": [0.0, 3.0]}, "within [0.0, 1.5]"),
])
def test_bad_diagnosis_names_the_file_and_key(diag, needle):
    with pytest.raises(EffectError) as err:
        _check_diagnosis("twist.py", _mod(**diag))
    assert str(err.value).startswith("effects/twist.py: DIAGNOSIS") and needle in str(err.value)


def test_twisting_beside_rolling_is_planned_from_the_twist_free_contact():
    # the shipped twisting effect: uncapped beside rolling resistance, planned at 0 (PFC's contact)
    diag = effects.listing()["twisting_resistance"]["diagnosis"]
    assert diag["uncapped_with"] == ["rolling_resistance"] and diag["plan_uncapped"] == [0.0, 0.5]
    _check_diagnosis("ok.py", _mod(uncapped_with=["rolling_resistance"], plan_uncapped=[0.0, 0.5]))
