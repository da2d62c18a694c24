"""Drone steering logic: YAML validation, debounce, one-shot, zero on loss (the simulated drone: test_sim_drone.py)."""

import copy
import os

import pytest
import yaml

from sk_tracking.control.drone_commander import DroneCommander
from sk_tracking.control.drone_commands import ZERO_TWIST, DroneConfig, DroneConfigError

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, 'config', 'drone_gestures.yaml')


def load_doc():
    with open(CONFIG) as f:
        return yaml.safe_load(f)


@pytest.fixture
def commander():
    return DroneCommander(DroneConfig.from_yaml(CONFIG))


def feed(commander, gesture, n, probability=1.0):
    return [commander.update(gesture, probability) for _ in range(n)]


def test_shipped_config_has_the_report_threshold_and_land_debounce():
    config = DroneConfig.from_yaml(CONFIG)
    assert config.action_map.entry('fist') == ('LAND', 0.95)
    assert config.commands['LAND'].hold_frames == 6
    assert config.topics() == {'takeoff': 'empty', 'land': 'empty', 'emergency': 'empty', 'flip': 'string'}
    assert sorted(c.data for c in config.commands.values() if c.type == 'string') == ['b', 'f', 'l', 'r']


def test_land_fires_only_after_more_than_five_consecutive_detections(commander):
    outs = feed(commander, 'fist', 5)
    assert all(not o.fire for o in outs)
    out = commander.update('fist')
    assert [c.topic for c in out.fire] == ['land']


def test_an_interrupted_land_streak_starts_again(commander):
    feed(commander, 'fist', 5)
    commander.update('five')
    assert all(not o.fire for o in feed(commander, 'fist', 5))
    assert commander.update('fist').fire


def test_one_shot_fires_once_per_held_gesture(commander):
    fired = [c for o in feed(commander, 'L', 30) for c in o.fire]
    assert [(c.topic, c.data) for c in fired] == [('flip', 'l')]
    commander.update('five')
    fired = [c for o in feed(commander, 'L', 30) for c in o.fire]
    assert len(fired) == 1


def test_low_confidence_counts_as_no_gesture(commander):
    outs = feed(commander, 'thumb', 20, probability=0.94)
    assert all(not o.fire and o.twist == ZERO_TWIST for o in outs)
    outs = feed(commander, 'one', 5, probability=0.5)
    assert all(o.twist == ZERO_TWIST for o in outs)
    outs = feed(commander, 'thumb', 5, probability=0.96)
    assert [c.topic for o in outs for c in o.fire] == ['takeoff']


def test_motion_holds_while_the_gesture_holds_and_stops_when_the_hand_goes(commander):
    outs = feed(commander, 'one', 4)
    assert outs[0].twist == ZERO_TWIST  # hold_frames 2
    assert all(o.twist == ((0.3, 0.0, 0.0), (0.0, 0.0, 0.0)) for o in outs[1:])
    assert commander.update('', 0.0, hand_present=False).twist == ZERO_TWIST
    assert commander.update('five').twist == ZERO_TWIST


def test_bad_config_entries_are_named():
    cases = [
        (lambda d: d['commands']['FLIP_L'].update(data='u'), 'FLIP_L: data'),
        (lambda d: d['commands']['UP'].update(linear=[0, 0, 5.0]), 'exceeds max_linear_mps'),
        (lambda d: d['commands']['LAND'].update(hold_frames=0), 'LAND: hold_frames'),
        (lambda d: d['commands']['LAND'].update(topic='/land'), 'relative topic'),
        (lambda d: d['commands']['LAND'].update(speed=1), 'unknown key'),
        (lambda d: d['commands'].pop('TAKEOFF'), 'maps to TAKEOFF'),
        (lambda d: d['mapping']['fist'].update(min_probability=2), 'min_probability'),
    ]
    for edit, message in cases:
        doc = copy.deepcopy(load_doc())
        edit(doc)
        with pytest.raises(DroneConfigError, match=message):
            DroneConfig.from_dict(doc)
