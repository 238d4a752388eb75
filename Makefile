# Rock-bolt DEM study package. `make help` lists the targets.
# Every target installs missing Debian packages and rebuilds the C++ engine when stale.

PY       := /usr/bin/python3
YADE     := yade-double
YADE_PY  := /usr/lib/x86_64-linux-gnu/yade-double/py
BUILD    := build/engines
export PYTHONPATH := $(CURDIR):$(YADE_PY)
export MPLBACKEND := Agg
export OMP_NUM_THREADS ?= 1

PIM_SOURCES := $(wildcard engines/include/pim/*.hpp engines/src/*.cpp engines/tests/*.cpp) \
               engines/CMakeLists.txt
PIM_MODULE  := yade_scripts/.pim-built

.PHONY: help deps engines test test-cpp test-py demo interface bench clean
help:
	@echo "make demo       run a small bolted block on the embedded preset (results/demo/)"
	@echo "make test       C++ tests (ctest) and Python/YADE tests (pytest)"
	@echo "make interface  PIM invariance study: 3 sizes x 3 seeds, corrections on/off (results/interface/)"
	@echo "make bench      coupling cost on a 11,000-particle slab (results/bench/coupling.csv)"
	@echo "make calibrate  rock and concrete calibration (results/calibration/)"
	@echo "make back-analysis  fit bolt/interface values to the lab tests (data/fitted/)"
	@echo "make pullout    pull-out test, base case and quasi-static checks (results/pullout/)"
	@echo "make shear      direct shear test of a bolted joint (results/shear/)"
	@echo "make lab-sensitivity  parameter sensitivity of both lab tests (yade-batch tables)"
	@echo "make clean      remove the build"

deps:
	@tools/install-deps.sh

# The binding and the C++ tests, built for Debian's python3 (the one YADE runs).
$(PIM_MODULE): $(PIM_SOURCES) | deps
	cmake -S engines -B $(BUILD) -DPIM_MODULE_DIR=$(CURDIR)/yade_scripts \
	      -DPython_EXECUTABLE=$(PY) > /dev/null
	cmake --build $(BUILD) -j2
	touch $@

engines: deps $(PIM_MODULE)

test-cpp: engines
	ctest --test-dir $(BUILD) --output-on-failure

test-py: engines
	$(PY) -m pytest -q tests

test: test-cpp test-py

demo: engines
	$(YADE) -n -x studies/demo.py

interface: engines
	$(YADE) -n -x studies/bolts/interface_invariance.py

bench: engines
	$(YADE) -n -j1 -x studies/bolts/bench_coupling.py

clean:
	rm -rf build $(PIM_MODULE) yade_scripts/_pim*.so

-include mk/*.mk
