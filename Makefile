# Rock-bolt DEM study package. `make help` lists the targets.
# Every target installs missing Debian packages and rebuilds the C++ engine when stale.
#
# Results are files, and make knows what is stale from content, not dates: each result
# records the hashes of the study, package modules, engine sources and data it was made
# from (yade_scripts/common/provenance.py). A result target's recipe runs its study only
# when tools/stale.py reports the result stale (an input changed, it is missing, or it came
# from an uncommitted tree) and otherwise only refreshes its date, so a fresh clone, whose
# file dates are arbitrary, reruns nothing. FORCE=1 reruns regardless.

PY       := /usr/bin/python3
YADE     := yade-double
YADE_PY  := /usr/lib/x86_64-linux-gnu/yade-double/py
BUILD    := build/engines
export PYTHONPATH := $(CURDIR):$(YADE_PY)
export MPLBACKEND := Agg
export OMP_NUM_THREADS ?= 1
# pytest processes (pytest-xdist), each test file whole in one of them (its module-scoped
# scenes built once): the machine's cores. Every test scene runs on one thread.
TEST_JOBS ?= $(shell nproc 2>/dev/null || echo 2)

PIM_SOURCES := $(wildcard engines/include/pim/*.hpp engines/src/*.cpp engines/tests/*.cpp) \
               engines/CMakeLists.txt
PIM_MODULE  := yade_scripts/.pim-built
PKG_SOURCES := $(shell find yade_scripts -name '*.py')

# $(call if-stale,RESULT.json,COMMAND): run COMMAND unless RESULT.json is up to date. A run
# records "-dirty" when a tracked file outside results/ is modified, and a fit writes its
# values into data/, so a run started after a fit in the same tree would be dirty: the
# command refuses to start from such a tree (ALLOW_DIRTY=1 runs anyway, for experiments
# whose results are not kept).
define if-stale
	@if [ "$(FORCE)" = "1" ] || ! $(PY) tools/stale.py $(1); then \
	    $(PY) tools/stale.py --require-clean-tree || exit 1; $(2); else touch $(1); fi
endef

# make's timestamps miss most of what a result records (every module it imported, the data
# it read), so a stale-gated rule also runs when tools/stale.py calls its target stale:
# $(STALE_GATE) among its prerequisites is FORCE then. The check (a few seconds) runs once,
# and only when make considers such a rule.
.SECONDEXPANSION:
STALE_RESULTS = $(eval STALE_RESULTS := $(shell git ls-files 'results/*.json' \
    'data/fitted/methods/*.json' | xargs $(PY) tools/stale.py --list-stale))$(STALE_RESULTS)
STALE_GATE = $$(if $$(filter $$@,$$(STALE_RESULTS)),FORCE)
.PHONY: FORCE
FORCE:

.PHONY: help deps engines test test-cpp test-py demo clean
help:
	@echo "make demo         the reduced tunnel, unsupported and bolted, and a small pull-out (results/demo/)"
	@echo "make test         C++ tests (ctest) and Python/YADE tests (pytest)"
	@echo "make calibrate    rock and concrete calibration (data/materials/, results/calibration/)"
	@echo "make tunnel       the tunnel study: every table, closed-form check, figures (results/tunnel/)"
	@echo "make grc-check    the unsupported tunnel against the Mohr-Coulomb ground reaction curve"
	@echo "make tunnel-envelope  tunnel_rock strength at 0.5-3 MPa (results/calibration/tunnel_envelope.*)"
	@echo "make lab-ablation  each PIM correction alone off in the fitted pull-out and direct shear (results/lab/correction_ablation.csv)"
	@echo "make tension-ratio  how far CPM moves the concrete's UCS / tensile strength (results/calibration/tension_ratio.*)"
	@echo "make tunnel-step-profile  what one tunnel step costs, engine by engine (a benchmark: run it alone)"
	@echo "make tunnel-timestep-probe  the reduced tunnel at safety 0.25-0.95: is the step small enough, could it be larger? (results/tunnel/timestep_probe.csv)"
	@echo "make tunnel-step-ground-probe  the basic case at one step on the ground built at the other: the step or the ground? (results/tunnel/step_ground_probe.csv)"
	@echo "make tunnel-settle-time-probe  the basic case and its unsupported pair at 0.25 of the stable step, every step-counted criterion scaled to the same simulated time: does the step still move the crown? (results/tunnel/settle_time_probe.csv)"
	@echo "make tunnel-ground-settling-probe  the basic case on its ground cycled 5,000 steps more: has it settled enough? (results/tunnel/ground_settling_probe.csv)"
	@echo "make tunnel-save-reload-probe  CPM contact state before and after O.save/O.load on the reduced ground: why the ground is built per case (results/tunnel/save_reload_probe.csv)"
	@echo "make tunnel-reduced-collapse-probe  the reduced tunnel unsupported and bolted at seeds 1-3: does its crown hold at full release? (results/tunnel/reduced_collapse_probe.csv)"
	@echo "make tunnel-bolt-action-probe  the reduced tunnel with rigid (light and heavy), transversely weak, axially weak, bonded and axially rigid bolts at seeds 1-3: which action moves the wall? (results/tunnel/bolt_action_probe.csv)"
	@echo "make interface    every interface result: the four targets below (results/interface/)"
	@echo "make interface-law  PIM invariance study, the law's own ratios (results/interface/invariance.*)"
	@echo "make interface-boundary  interface direct shear read from the boundary (results/interface/boundary.*)"
	@echo "make shear-lag    progressive slip against the grouted-bolt closed form (results/interface/shear_lag.*)"
	@echo "make interface-ablation  each PIM correction alone off, in the interface scenes (results/interface/ablation.*)"
	@echo "make bench        coupling cost benchmark (results/bench/)"
	@echo "make back-analysis  refit the lab tests' free values (overwrites data/fitted/*.json)"
	@echo "make pullout      pull-out test (results/pullout/)"
	@echo "make shear        direct shear test (results/shear/)"
	@echo "make lab-sensitivity  lab tests' parameter sensitivity (yade-batch tables)"
	@echo "make table1-mechanisms  pull-out with Table 1's interface, inclusion and dilatancy (issue 13)"
	@echo "make table1-shear  direct shear with Table 1's bolt bonds breaking on force, or on force and moment (parallel bonds; issue 13)"
	@echo "make lab-tension-probe  the psi = 10 deg and fitted pull-outs and the fitted shear on each concrete and on its variant with the tensile strength halved: do the cracks depend on it? (results/lab/tension_probe/)"
	@echo "make table1-shear-trends  the direct shear's sensitivity (figure 9) with the bolt bonds breaking as parallel bonds, beside the force rule's (results/shear/table1_mechanisms/sensitivity.*)"
	@echo "make table1-deviation  where the lab cases depart from Table 1, each with its measured reason (results/lab/table1_deviation.csv)"
	@echo "make methods      the five bolt methods: back analysis each, pull-out at 3 resolutions x 3 seeds, stability map, tunnel case, recapture check (results/methods/)"
	@echo "make methods-recapture-check  the PIM pull-out at d and d/1.5 without surplus force recapture"
	@echo "make methods-stability  the stability map per method: time step, sliding to 5 d, interface stiffness, density (results/methods/stability.*)"
	@echo "make methods-scene-size the pull-out on blocks cut down around the bolt, 5 domains x 3 seeds (results/methods/scene_size*)"
	@echo "make methods-tunnel  the basic tunnel case with method (b) beside (a) and no support (results/methods/tunnel.csv)"
	@echo "make clean        remove the build"
	@echo "FORCE=1 reruns a result even when it is up to date; see README for run times."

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
	$(PY) -m pytest -q -n $(TEST_JOBS) --dist loadfile --durations=15 tests

test: test-cpp test-py

# The main job on its embedded quick preset: always runs (a few minutes): the reduced
# tunnel, unsupported and bolted (studies/tunnel/demo.py), then a bolt pulled out of a block.
demo: engines
	$(YADE) -n -j1 -x studies/tunnel/demo.py
	$(YADE) -n -j1 -x studies/demo.py

clean:
	rm -rf build $(PIM_MODULE) yade_scripts/_pim*.so

-include mk/*.mk
