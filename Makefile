# Fresh-machine entry points: `make demo` and `make test` (each runs `make setup` first).
PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

PEERS  := .venv-peers

# make test: every test, in TEST_WORKERS parallel workers (pytest-xdist; one file per worker at a
# time, so a module's shared runs are made once); ROS tests of worker gwN run on ROS domain
# TETHER_TEST_DOMAIN_ID + N. make test-fast: the pure tests only (no ROS process, nothing slow), in
# TEST_WORKERS workers too. Three on this 2-core machine: a launch spends part of its time
# waiting (processes starting, DDS discovery), which a third worker fills (measured back to back,
# quiet: 6 min 48 s and 6 min 56 s against 8 min 3 s with two; beside a busy loop per core 9 min 41 s).
TEST_WORKERS ?= 3

.PHONY: setup demo test test-fast bench bench-peers clean

setup: $(STAMP)

$(STAMP): requirements.txt requirements-cluster.txt setup.py setup.cfg package.xml tether_sim/core/_kernel.c tools/build_tf2_msgs.py \
          interfaces/tf2_msgs/msg/TFMessage.idl
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet pip==26.3
	$(BIN)/python -m pip install --quiet --no-compile -r requirements.txt -r requirements-cluster.txt   # with the cluster extra
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
	$(BIN)/python tools/build_tf2_msgs.py   # tf2_msgs: the index has no wheel of it (needs gcc, g++)
	# Byte-compiled here, on every core (pip does it on one: 31.6 s against 13.9 + 8.9 s,
	# measured); not left to first imports, since PYTHONDONTWRITEBYTECODE=1 (set on this
	# machine) would make every process of the suite compile numpy and rclpy again.
	$(BIN)/python -m compileall -q -j 0 "$$($(BIN)/python -c 'import sysconfig; print(sysconfig.get_path("purelib"))')"
	touch $(STAMP)

# The project's own modules byte-compiled before a run (compileall skips what is current): with
# PYTHONDONTWRITEBYTECODE=1, as on this machine, every process would compile them at each start
# (0.07 s of the simulator node's 0.38 s import, measured; the suite starts some hundreds).
BYTECODE := $(BIN)/python -m compileall -q tether_sim tether_control tether_msgs_py

demo: setup
	$(BYTECODE)
	$(BIN)/tether demo

test: setup
	$(BYTECODE)
	$(BIN)/python -m pytest -q -n $(TEST_WORKERS) --dist loadfile

test-fast: setup
	$(BYTECODE)
	TETHER_TEST_PURE=1 $(BIN)/python -m pytest -q -n $(TEST_WORKERS) --dist loadfile -m 'not ros and not slow'

bench: setup
	for b in bench/*.py; do $(BIN)/python $$b || exit 1; done

# Our core beside Basilisk (bench/peer_basilisk.py). bsk pins matplotlib <= 3.10.9, so it gets a
# venv of its own: the project's pins with requirements-peers.txt over them, this tree editable.
bench-peers: $(PEERS)/.installed
	$(PEERS)/bin/python bench/peer_basilisk.py

$(PEERS)/.installed: requirements.txt requirements-peers.txt setup.py tether_sim/core/_kernel.c
	test -x $(PEERS)/bin/python || $(PYTHON) -m venv $(PEERS)
	$(PEERS)/bin/python -m pip install --quiet pip==26.3
	grep -v -E '^(matplotlib|pillow)==' requirements.txt > $(PEERS)/requirements-base.txt
	$(PEERS)/bin/python -m pip install --quiet -r $(PEERS)/requirements-base.txt -r requirements-peers.txt
	$(PEERS)/bin/python -m pip install --quiet --no-deps --no-build-isolation -e .
	touch $@

clean:
	rm -rf $(VENV) $(PEERS) build *.egg-info out tether_sim/core/_kernel*.so
