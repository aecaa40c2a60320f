"""HandsOnSimulation.run returns a typed HandsOnRecord: the sample columns by name (one layout, the C++
struct's), fields a Python plant can set, and bad input refused naming the field."""

import natmotion
import numpy as np
import pytest

COLUMNS = natmotion.HandsOnRecord.SAMPLE_COLUMNS


def test_named_columns_are_the_samples_layout(lwr):
    q0 = np.array([0.0, -0.6, 0.0, 1.4, 0.0, -1.1, 0.0])
    sim = natmotion.HandsOnSimulation(lwr, fixed_target=q0)
    sim.reset(q0)
    start = lwr.forward_kinematics(q0)[:3, 3]
    hand = np.repeat(start[None, :] + [0.01, 0.0, 0.0], 200, axis=0)
    record = sim.run(hand, np.zeros_like(hand), [0.0, 0.0, -1.0])
    samples = record.samples
    assert samples.shape[1] == COLUMNS["hand_torque"][1] == 14
    ends = sorted(COLUMNS.values())
    assert ends[0][0] == 0 and all(a[1] == b[0] for a, b in zip(ends, ends[1:]))  # contiguous, in order
    assert np.array_equal(record.time, samples[:, 0])
    for name in ("tool_position", "tool_quaternion_wxyz", "hand_force", "hand_torque"):
        assert np.array_equal(getattr(record, name), samples[:, slice(*COLUMNS[name])]), name
    assert np.allclose(np.linalg.norm(record.tool_quaternion_wxyz, axis=1), 1.0)
    assert np.abs(record.hand_force).max() > 0.0  # the hand pulls 1 cm away
    assert record.stop_joint == -1 and np.isnan(record.stop_time)
    assert set(record.tank) >= {"level", "supplied", "scaled_periods"}


def test_a_python_plant_fills_one_and_bad_values_are_refused():
    record = natmotion.HandsOnRecord()
    assert record.samples.shape == (0, 14) and record.stop_joint == -1
    assert record.time.shape == (0,) and record.tool_position.shape == (0, 3)
    record.samples = np.zeros((3, 14))
    record.hand_work = float("nan")
    assert record.samples.shape == (3, 14) and np.isnan(record.hand_work)
    with pytest.raises(ValueError, match=r"HandsOnRecord.samples must be \(M, 14\), got \(3, 13\)"):
        record.samples = np.zeros((3, 13))
    tank = record.tank
    tank["level"] = 2.5
    record.tank = tank
    assert record.tank["level"] == 2.5
    with pytest.raises(ValueError, match="HandsOnRecord.tank: unknown key 'levle'"):
        record.tank = {**tank, "levle": 1.0}
    with pytest.raises(KeyError):
        record.tank = {"level": 1.0}


def test_a_record_pickles_and_copies():
    import copy
    import pickle

    record = natmotion.HandsOnRecord()
    record.samples = np.arange(28.0).reshape(2, 14)
    record.stop_joint, record.stop_time, record.hand_work = 3, 0.25, float("nan")
    tank = record.tank
    tank["supplied"] = 1.5
    record.tank = tank
    for clone in (pickle.loads(pickle.dumps(record)), copy.copy(record), copy.deepcopy(record)):
        assert np.array_equal(clone.samples, record.samples)
        assert (clone.stop_joint, clone.stop_time) == (3, 0.25) and np.isnan(clone.hand_work)
        assert clone.tank == record.tank
