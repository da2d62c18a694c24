"""Installs the sk_tracking Python library through catkin_python_setup()."""
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['sk_tracking', 'sk_tracking.ros'],
    package_dir={'': '.'},
))
