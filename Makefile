# sk_tracking: the README's commands.
#   make setup   install ROS (Debian), the venv, registry media; build the catkin workspace
#   make demo    the main job on an embedded default input (no camera needed)
#   make test    every pytest test and every rostest (SK_TEST_JOBS at once, default: the cores)
#   make test-fast  the library and node unit tests only: no system tests, no rostests (minutes)
#   make bench   benchmarks (not part of make test), results under results/
#   make soak    10-minute soak at 30 frames/s: node memory flat, no backlog (results/soak.json)
SHELL := /bin/bash
.DEFAULT_GOAL := help

.PHONY: help setup demo test test-fast test-unit test-ros bench soak clean

help:
	@sed -n 's/^#   //p' Makefile

setup:
	@bash tools/setup.sh

demo: setup
	@bash tools/demo.sh

test: setup
	@bash tools/run_tests.sh

test-fast: setup
	@bash tools/run_tests.sh --fast

test-unit: setup
	@bash tools/run_tests.sh --unit

test-ros: setup
	@bash tools/run_tests.sh --ros

bench: setup
	@bash tools/bench.sh

soak: setup
	@source env.sh && python tools/soak.py

clean:
	rm -rf build .ws .cache/stamps results
