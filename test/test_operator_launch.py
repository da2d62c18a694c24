"""launch/operator.launch: every operator parameter is an arg with a doc, passed to the node,
and what the launch file sets is what operator_config accepts (or refuses, naming it)."""

import functools
import os
import subprocess
import xml.etree.ElementTree as ET

import pytest
import yaml

from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.people.operator_config import operator_config

#: It runs roslaunch --dump-params (about a CPU second a run): a system test, over the fast
#: files' CPU budget on a busy machine.
pytestmark = pytest.mark.system

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAUNCH = os.path.join(ROOT, 'launch', 'operator.launch')
OPERATOR_PARAMS = ('claim_gesture', 'release_gesture', 'claim_duration_s', 'release_duration_s',
                   'lost_timeout_s', 'max_people', 'min_face_confidence', 'people_topic', 'operator_topic',
                   'body_cue', 'min_body_confidence')
VIDEO_TIME_PARAMS = ('video_time', 'sync_timeout_s')


def dumped(*args):
    """The node's parameters as the launch file sets them with ``args`` (one roslaunch per set of args)."""
    return dict(_dump(args))


@functools.lru_cache(maxsize=None)
def _dump(args):
    # roslaunch costs about a CPU second a run: each set of args is dumped once per file.
    out = subprocess.run(['roslaunch', '--dump-params', LAUNCH] + list(args), capture_output=True, text=True,
                         timeout=60, env=dict(os.environ, ROS_HOME=os.environ.get('ROS_HOME', '/tmp')))
    assert out.returncode == 0, out.stderr
    params = yaml.safe_load(out.stdout)
    prefix = '/mediapipe/'
    return {k[len(prefix):]: v for k, v in params.items() if k.startswith(prefix)}


def test_every_arg_has_a_doc_and_every_operator_parameter_is_an_arg():
    # the launch's own args (an <arg value=...> inside an <include> passes one on)
    args = {a.get('name'): a for a in ET.parse(LAUNCH).getroot().iter('arg') if a.get('value') is None}
    for name in OPERATOR_PARAMS + ('source', 'loop'):
        assert name in args, name
    undocumented = [n for n, a in args.items() if not a.get('doc') and n not in ('node_name', 'webcam')]
    assert not undocumented


def test_launch_values_reach_the_node_and_parse():
    params = dumped('max_people:=2', 'claim_duration_s:=1.5', 'lost_timeout_s:=4')
    config = operator_config(lambda name: params.get(name, MISSING))
    assert (config.max_people, config.claim_duration_s, config.lost_timeout_s) == (2, 1.5, 4.0)
    assert set(OPERATOR_PARAMS) <= set(params)


def test_video_time_reaches_the_node_and_sets_use_sim_time():
    from sk_tracking.perception.video_time import video_time_config
    out = subprocess.run(['roslaunch', '--dump-params', LAUNCH, 'video_time:=true', 'sync_topics:=a,b'],
                         capture_output=True, text=True, timeout=60,
                         env=dict(os.environ, ROS_HOME=os.environ.get('ROS_HOME', '/tmp')))
    assert out.returncode == 0, out.stderr
    everything = yaml.safe_load(out.stdout)
    assert everything.get('/use_sim_time') is True
    params = {k[len('/mediapipe/'):]: v for k, v in everything.items() if k.startswith('/mediapipe/')}
    config = video_time_config(lambda name: params.get(name, MISSING))
    assert config.enabled and config.sync_topics == ('a', 'b')
    assert '/use_sim_time' not in yaml.safe_load(subprocess.run(
        ['roslaunch', '--dump-params', LAUNCH], capture_output=True, text=True, timeout=60).stdout)
    assert set(VIDEO_TIME_PARAMS) <= set(dumped())


@pytest.mark.parametrize('arg, name', [('max_people:=0', 'max_people'), ('max_people:=-1', 'max_people'),
                                       ('claim_duration_s:=nan', 'claim_duration_s')])
def test_bad_launch_values_are_refused_naming_the_parameter(arg, name):
    params = dumped(arg)
    with pytest.raises(ParameterError, match=name):
        operator_config(lambda n: params.get(n, MISSING))


def test_rep155_parameters_reach_the_node_and_parse():
    from sk_tracking.people.hri import hri_config
    params = dumped('bodies_ns:=robot1/humans/bodies', 'body_topics_timeout_s:=4', 'max_body_topics:=6')
    config = hri_config(lambda name: params.get(name, MISSING))
    assert config == ('robot1/humans/bodies', 4.0, 6)
    assert hri_config(lambda name: dumped().get(name, MISSING)) == ('humans/bodies', 10.0, 20)
    assert dumped()['people_topic'] == 'tracked_people'
    with pytest.raises(ParameterError, match='max_body_topics'):
        hri_config(lambda name: dumped('max_body_topics:=0').get(name, MISSING))
