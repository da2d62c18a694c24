"""Live tuning of the detector (threshold, smoothing) and the hand follower (PID gains), without ROS."""

import math

import numpy as np
import pytest

import synthetic
from sk_tracking.control.hand_follower_config import gain_tunables
from sk_tracking.control.pan_tilt import GAIN_NAMES, MAX_TUNED_GAIN, JointLimits, PanTiltFollower
from sk_tracking.control.pid import PID, PIDError
from sk_tracking.core.tuning import TuningError, finite_number, whole_number
from sk_tracking.learning.bundle import Bundle
from sk_tracking.learning.detector import MAX_TUNED_SMOOTHING_FRAMES, Detector
from sk_tracking.learning.detector_parameters import DETECTOR_PARAMETERS
from sk_tracking.learning.training import train

POSE = synthetic.POSE


@pytest.fixture(scope='module')
def bundle():
    result = train(synthetic.dataset(per_class=20), algorithms='lr')
    return Bundle.from_training(result)


def frame(cls, seed=0):
    rng = np.random.default_rng(seed)
    row = synthetic.templates(POSE, ('GO', 'LEFT', 'STOP'))[cls] + rng.normal(0, 0.003, POSE.n_values)
    return POSE.unpack(row)


# --- detector ----------------------------------------------------------------------------------

def test_a_threshold_above_the_probability_stops_the_gesture_and_a_lower_one_brings_it_back(bundle):
    det = Detector(bundle)
    first = det.update(POSE, frame('GO'))
    assert first.name == 'GO'
    assert det.tune(threshold=(1.0 + first.probability) / 2) == {'threshold': pytest.approx((1.0 + first.probability) / 2),
                                                                  'smoothing_frames': 1}
    result = det.update(POSE, frame('GO'))
    assert result.name == '' and result.reason.startswith('below threshold')
    det.tune(threshold=first.probability / 2)
    assert det.update(POSE, frame('GO')).name == 'GO'


def test_a_class_with_its_own_threshold_keeps_it(bundle):
    det = Detector(bundle, thresholds={'GO': 0.1})
    det.tune(threshold=1.0)
    assert det.update(POSE, frame('GO')).name == 'GO'
    assert det.update(POSE, frame('LEFT')).name == ''


def test_more_smoothing_frames_hold_a_gesture_back_live(bundle):
    det = Detector(bundle)
    assert det.update(POSE, frame('GO')).name == 'GO'
    det.tune(smoothing_frames=4)
    names = [det.update(POSE, frame('GO', seed)).name for seed in range(1, 5)]
    assert names == ['', '', 'GO', 'GO']  # GO had held 1 frame: the count goes on, 2 and 3 < 4
    assert [det.update(POSE, frame('LEFT', s)).name for s in range(4)] == ['', '', '', 'LEFT']


@pytest.mark.parametrize('changes, text', [
    ({'threshold': math.nan}, 'threshold must be a finite number'),
    ({'threshold': math.inf}, 'threshold must be a finite number'),
    ({'threshold': 1.5}, r'threshold must be within \[0, 1\]'),
    ({'threshold': 'high'}, 'threshold must be a number'),
    ({'smoothing_frames': 0}, 'smoothing_frames must be within'),
    ({'smoothing_frames': 2.5}, 'smoothing_frames must be a whole number'),
    ({'smoothing_frames': MAX_TUNED_SMOOTHING_FRAMES + 1}, 'smoothing_frames must be within'),
    ({'smoothing_frames': math.nan}, 'smoothing_frames must be a finite number'),
    ({'model': 'x'}, "'model' cannot be tuned")])
def test_bad_detector_changes_are_refused_and_change_nothing(bundle, changes, text):
    det = Detector(bundle, default_threshold=0.6, smoothing_frames=2)
    with pytest.raises(TuningError, match=text):
        det.tune(threshold=0.5, **changes) if 'threshold' not in changes else det.tune(smoothing_frames=3, **changes)
    assert (det.default_threshold, det.smoother.frames) == (0.6, 2)


def test_detector_tunables_show_what_is_in_force(bundle):
    det = Detector(bundle, default_threshold=0.6, smoothing_frames=150)
    by_name = {t.name: t for t in det.tunables()}
    assert (by_name['threshold'].value, by_name['threshold'].minimum, by_name['threshold'].maximum) == (0.6, 0.0, 1.0)
    assert (by_name['smoothing_frames'].kind, by_name['smoothing_frames'].maximum) == ('int', 150)
    det.tune(smoothing_frames=150)  # a start value above the usual maximum stays reachable


def test_detector_tunables_are_its_declared_parameters(bundle):
    # dynamic_reconfigure shows what the declaration says: the same names, bounds and docs.
    tunables = Detector(bundle).tunables()
    assert [t.name for t in tunables] == list(DETECTOR_PARAMETERS.tunable_names()) == ['threshold', 'smoothing_frames']
    for t in tunables:
        declared = DETECTOR_PARAMETERS[t.name]
        assert (t.description, t.minimum) == (declared.doc, declared.minimum)
    assert tunables[0].maximum == DETECTOR_PARAMETERS['threshold'].maximum
    assert tunables[1].maximum == MAX_TUNED_SMOOTHING_FRAMES


# --- PID and the hand follower -----------------------------------------------------------------

def test_pid_gains_change_the_output_live():
    pid = PID(1.0, 0.0, 0.0, -10, 10)
    assert pid.update(0.5, 0.1) == pytest.approx(0.5)
    assert pid.tune(kp=2.0) == (2.0, 0.0, 0.0)
    assert pid.update(0.5, 0.1) == pytest.approx(1.0)
    pid.tune(kp=0.0)
    assert pid.update(0.5, 0.1) == 0.0


@pytest.mark.parametrize('gain', [math.nan, math.inf, -1.0, 'big', None, True])
def test_pid_refuses_bad_gains_and_keeps_its_own(gain):
    pid = PID(1.0, 0.5, 0.1)
    with pytest.raises(PIDError, match='ki must be a finite gain >= 0'):
        pid.tune(kp=3.0, ki=gain) if gain is not None else pid.tune(kp=3.0, ki='')
    assert pid.gains == (1.0, 0.5, 0.1)


def follower(kp=0.0):
    return PanTiltFollower(PID(kp, 0.0, 0.0, -1.5, 1.5), PID(kp, 0.0, 0.0, -1.5, 1.5), JointLimits(-1, 1, -1, 1))


def test_follower_gains_change_the_pan_tilt_command_live():
    f = follower(kp=0.0)
    hand_right = (560.0, 240.0)  # right of the centre of 640x480: pan must decrease
    assert f.update(hand_right, 640, 480, 0.1) == (0.0, 0.0)
    f.tune(pan_kp=1.0)
    pan, tilt = f.update(hand_right, 640, 480, 0.1)
    assert pan == pytest.approx(-0.075) and tilt == 0.0  # -kp * 0.75 half-images * 0.1 s
    f.tune(pan_kp=0.0)
    assert f.update(hand_right, 640, 480, 0.1)[0] == pytest.approx(pan)


def test_follower_refuses_a_bad_gain_on_either_axis_without_changing_the_other():
    f = follower(kp=1.0)
    with pytest.raises(PIDError, match='tilt_kd'):
        f.tune(pan_kp=5.0, tilt_kd=math.nan)
    assert f.gains()['pan_kp'] == 1.0
    with pytest.raises(TuningError, match='cannot be tuned'):
        f.tune(pan_min=0.5)


def test_follower_tunables_are_the_six_gains_up_to_the_tuned_maximum():
    f = PanTiltFollower(PID(30.0), PID(1.0), JointLimits(-1, 1, -1, 1))
    by_name = {t.name: t for t in gain_tunables(f.gains())}
    assert tuple(by_name) == GAIN_NAMES
    assert by_name['pan_kp'].maximum == 30.0 and by_name['tilt_kp'].maximum == MAX_TUNED_GAIN


# --- the shared checks -------------------------------------------------------------------------

def test_finite_and_whole_numbers():
    assert finite_number('x', 2) == 2.0
    for bad in (math.nan, math.inf, True, '1', None, 10 ** 400):
        with pytest.raises(TuningError, match='^x must be'):
            finite_number('x', bad)
    assert whole_number('n', 3.0, 1, 5) == 3
    with pytest.raises(TuningError, match=r'n must be within \[1, 5\], got 6'):
        whole_number('n', 6, 1, 5)
