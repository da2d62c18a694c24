"""Benchmark support without ROS: statistics, the training-time grid, tables and plots.

``make bench`` (tools/bench.sh) measures; these modules compute and report. Every figure
is a ratio or a distribution measured side by side in one run, because the machine is
shared and absolute numbers move with the load.
"""
