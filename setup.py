"""Installs the sk_tracking Python library through catkin_python_setup().

Every subpackage is found (``sk_tracking.ros``, ``sim``, ``bench``, ``commands``...): an
install space (``catkin_make install``) must hold all of them, or the nodes and
``python -m sk_tracking`` that import them break there while the devel space, which
points at the source tree, hides it (test/test_install_space.py).
"""
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import find_packages, setup

setup(**generate_distutils_setup(
    packages=find_packages(include=['sk_tracking', 'sk_tracking.*']),
    package_dir={'': '.'},
))
