# Offline rosdep source for the Python keys sk_tracking's package.xml uses.
# The keys and their Debian bookworm names are the ones ros/rosdistro's rosdep/python.yaml
# gives; that file lives on GitHub, which this machine cannot reach, so the tests
# (test/test_rosdep.py) point rosdep at this file and at Debian's own
# /usr/share/python3-rosdep2/debian.yaml (the ROS packages). Users with the internet
# use the normal `rosdep init && rosdep update` and need none of this.
python3-matplotlib:
  debian: [python3-matplotlib]
python3-numpy:
  debian: [python3-numpy]
python3-opencv:
  debian: [python3-opencv]
python3-pandas:
  debian: [python3-pandas]
python3-pytest:
  debian: [python3-pytest]
python3-scipy:
  debian: [python3-scipy]
python3-sklearn:
  debian: [python3-sklearn]
python3-tqdm:
  debian: [python3-tqdm]
python3-yaml:
  debian: [python3-yaml]
python3-rospkg:
  debian: [python3-rospkg]
python3-setuptools:
  debian: [python3-setuptools]
python3-pil:
  debian: [python3-pil]
# rosdistro's base.yaml key (not a Python one) for the RViz tests' virtual screen
xvfb:
  debian: [xvfb]
