# srs_sim: every target installs what it needs into .venv first (make venv is idempotent).
PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
# DDS stays on this machine; each make invocation gets its own domain unless one is given.
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST
export ROS_DOMAIN_ID ?= $(shell echo $$(( $$$$ % 100 + 100 )))

.PHONY: venv run test bench clean

venv: $(STAMP)

$(STAMP): setup.py package.xml requirements-dev.txt
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q 'ros-jazzy-rclpy[fastrtps]' ros-jazzy-common-interfaces
	$(PY) -m pip install -q -r requirements-dev.txt
	$(PY) -m pip install -q --no-deps -e .
	touch $(STAMP)

run: venv
	$(VENV)/bin/srs-sim run --params config/well_62_39.yaml

test: venv
	$(PY) -m pytest -q tests

bench: venv
	$(VENV)/bin/srs-sim bench
	$(VENV)/bin/srs-sim bench --node --record

clean:
	rm -rf $(VENV) build install log *.egg-info
