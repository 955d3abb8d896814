"""scripts/servo_sensitivity.py: a `--servo` variant changes only the fields it names, and a bad
one is refused with the key and the reason."""

import pytest

from salamander.robot import RobotConfig, ServoConfig


@pytest.fixture(scope="module")
def script(import_script):
    return import_script("servo_sensitivity")


def test_a_variant_changes_only_the_named_servo_fields(script):
    base = RobotConfig()
    label, cfg = script.servo_variant("kp=20, damping=2.27", base)
    assert label == "kp=20, damping=2.27"
    assert cfg.servo == ServoConfig(kp=20.0, kv=base.servo.kv, damping=2.27, armature=base.servo.armature,
                                    frictionloss=base.servo.frictionloss, force_limit=base.servo.force_limit)
    assert cfg.timestep == base.timestep and cfg.ground_friction == base.ground_friction


@pytest.mark.parametrize(("text", "message"), [
    ("stiffness=3", "'stiffness' is not a servo field (kp, kv, damping, armature, frictionloss, force_limit)"),
    ("kp", "'kp' is not a servo field"),
    ("kp=soft", "kp must be a number, got 'soft'"),
    ("damping=-1", "servo.damping: must be >= 0, got -1.0"),
    ("kp=0", "servo.kp: must be > 0"),
])
def test_a_bad_variant_is_refused_by_key(script, text, message):
    with pytest.raises(ValueError, match="^--servo ") as err:
        script.servo_variant(text, RobotConfig())
    assert message in str(err.value)
