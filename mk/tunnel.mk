# The tunnel study (yade_scripts/tunnel, studies/tunnel). Included by the main Makefile.
# Every table row is one case; a case stored and up to date is skipped (tools/stale.py's
# rule), so an interrupted `make tunnel` resumes. The cases run through
# studies/tunnel/shared_ground.py: each packing seed's ground is built once and every case
# of that seed is forked from it, two processes at a time (the build counting as one).
# One table alone also runs as a yade-batch job per row:
#   yade-batch -j2 --job-threads=1 studies/tunnel/<study>.table studies/tunnel/tunnel.py
TUNNEL_TABLES := $(wildcard studies/tunnel/*.table)
# In this order: the key cases first, the 1 m resolution case (44,000 particles) last.
TUNNEL_STUDIES := support shallow length number overburden friction normal_stiffness shear_stiffness \
                  lambda_install bolt_mass bolt_stiffness release_rate timestep resolution

.PHONY: tunnel tunnel-cases grc-check

tunnel: results/tunnel/summary.csv results/tunnel/grc_check.csv

results/tunnel/summary.csv: studies/tunnel/tunnel.py studies/tunnel/shared_ground.py $(TUNNEL_TABLES) data/materials/tunnel_rock.json \
                            $(PKG_SOURCES) | engines
	@mkdir -p results/tunnel/raw
	$(YADE) -n -j1 -x studies/tunnel/shared_ground.py --jobs 2 $(TUNNEL_STUDIES)
	$(YADE) -n -j1 -x studies/tunnel/tunnel.py collect
	$(PY) studies/tunnel/wall_report.py
	$(PY) studies/tunnel/release_report.py
	$(PY) studies/tunnel/trend_report.py

grc-check: results/tunnel/grc_check.csv
results/tunnel/grc_check.csv: studies/tunnel/grc_check.py studies/tunnel/grc_check.table \
                              data/materials/tunnel_rock.json $(PKG_SOURCES) | engines
	@mkdir -p results/tunnel/raw
	yade-batch -j2 --job-threads=1 --log 'results/tunnel/raw/batch.grc.@.log' \
	    studies/tunnel/grc_check.table studies/tunnel/grc_check.py
	$(YADE) -n -j1 -x studies/tunnel/grc_check.py collect

# A benchmark (run it alone): one step of the basic case, engine by engine, unsupported and
# with its bolts. PROFILE_SEED picks the packing seed whose ground is loaded (or built).
PROFILE_SEED ?= 1
.PHONY: tunnel-step-profile
tunnel-step-profile: results/tunnel/step_profile_provenance.json
results/tunnel/step_profile_provenance.json: $(STALE_GATE) studies/tunnel/step_profile.py data/materials/tunnel_rock.json \
                                             $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/tunnel/step_profile.py $(PROFILE_SEED))

# The reduced tunnel at four time steps (is the study's step small enough, could it be larger?).
.PHONY: tunnel-timestep-probe
tunnel-timestep-probe: results/tunnel/timestep_probe_provenance.json
results/tunnel/timestep_probe_provenance.json: $(STALE_GATE) studies/tunnel/timestep_probe.py \
                                               data/materials/tunnel_rock.json $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/tunnel/timestep_probe.py run && \
	  $(YADE) -n -j1 -x studies/tunnel/timestep_probe.py collect)

# The step or the ground? The basic case at one step on the ground built at the other
# (timestep.table's 0.25 and 0.5 rows build both grounds and must have run: make tunnel).
SGP_DIR := results/tunnel/step_ground_probe
SGP_NAME := bolts7_L8_ob86_mu0.83_kn2e08_ks9e07_lam0.3
.PHONY: tunnel-step-ground-probe
tunnel-step-ground-probe: results/tunnel/step_ground_probe.csv
$(SGP_DIR)/step0.25_ground0.5_$(SGP_NAME)_ts0.25_s1.json: $(STALE_GATE) studies/tunnel/step_ground_probe.py \
        data/materials/tunnel_rock.json $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/tunnel/step_ground_probe.py run 0.25 0.5)
$(SGP_DIR)/step0.5_ground0.25_$(SGP_NAME)_s1.json: $(STALE_GATE) studies/tunnel/step_ground_probe.py \
        data/materials/tunnel_rock.json $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/tunnel/step_ground_probe.py run 0.5 0.25)
results/tunnel/step_ground_probe.csv: $(SGP_DIR)/step0.25_ground0.5_$(SGP_NAME)_ts0.25_s1.json \
        $(SGP_DIR)/step0.5_ground0.25_$(SGP_NAME)_s1.json
	$(YADE) -n -j1 -x studies/tunnel/step_ground_probe.py collect

# Does a ground settled for the same simulated time remove the step's effect? The basic
# case and its unsupported pair at 0.25 of the stable step with every criterion that
# counts steps scaled to the study step's time (timestep.table's 0.25 rows and
# support.table's seed-1 rows must have run: make tunnel).
STP_DIR := results/tunnel/settle_time_probe
.PHONY: tunnel-settle-time-probe
tunnel-settle-time-probe: results/tunnel/settle_time_probe.csv
$(STP_DIR)/settle_in_time_$(SGP_NAME)_ts0.25_s1.json: $(STALE_GATE) studies/tunnel/settle_time_probe.py \
        data/materials/tunnel_rock.json $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/tunnel/settle_time_probe.py run bolts)
$(STP_DIR)/settle_in_time_none_ob86_lam0.3_ts0.25_s1.json: $(STALE_GATE) studies/tunnel/settle_time_probe.py \
        data/materials/tunnel_rock.json $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/tunnel/settle_time_probe.py run none)
results/tunnel/settle_time_probe.csv: $(STP_DIR)/settle_in_time_$(SGP_NAME)_ts0.25_s1.json \
        $(STP_DIR)/settle_in_time_none_ob86_lam0.3_ts0.25_s1.json
	$(YADE) -n -j1 -x studies/tunnel/settle_time_probe.py collect

# Has the study's ground settled enough? The basic case on its own ground cycled 5,000
# steps more before the excavation.
.PHONY: tunnel-ground-settling-probe
tunnel-ground-settling-probe: results/tunnel/ground_settling_probe.csv
results/tunnel/ground_settling_probe/settle5000_$(SGP_NAME)_s1.json: $(STALE_GATE) \
        studies/tunnel/ground_settling_probe.py data/materials/tunnel_rock.json $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/tunnel/ground_settling_probe.py run 5000)
results/tunnel/ground_settling_probe.csv: results/tunnel/ground_settling_probe/settle5000_$(SGP_NAME)_s1.json
	$(YADE) -n -j1 -x studies/tunnel/ground_settling_probe.py collect

# Could a seed's ground be built once and shared? The quick preset's two cases, each on its
# own ground and forked from one ground, compared number for number (a few minutes).
.PHONY: tunnel-fork-ground-probe
tunnel-fork-ground-probe: results/tunnel/fork_ground_probe_provenance.json
results/tunnel/fork_ground_probe_provenance.json: $(STALE_GATE) studies/tunnel/fork_ground_probe.py \
        data/materials/tunnel_rock.json $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/tunnel/fork_ground_probe.py)

# Why the ground is built per case: CPM's contact state before and after O.save / O.load
# on the reduced ground (about 20 s).
.PHONY: tunnel-save-reload-probe
tunnel-save-reload-probe: results/tunnel/save_reload_probe_provenance.json
results/tunnel/save_reload_probe_provenance.json: $(STALE_GATE) studies/tunnel/save_reload_probe.py \
        data/materials/tunnel_rock.json $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/tunnel/save_reload_probe.py)

# Does the reduced crown hold at full release, bolts or packing? (seeds 1-3, about 6 min)
.PHONY: tunnel-reduced-collapse-probe
tunnel-reduced-collapse-probe: results/tunnel/reduced_collapse_probe_provenance.json
results/tunnel/reduced_collapse_probe_provenance.json: $(STALE_GATE) studies/tunnel/reduced_collapse_probe.py \
        data/materials/tunnel_rock.json $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/tunnel/reduced_collapse_probe.py)

# Which action of a bolt moves the reduced wall: axial grip, transverse push, bending?
# (seeds 1-3, seven variants, about 40 minutes)
.PHONY: tunnel-bolt-action-probe
tunnel-bolt-action-probe: results/tunnel/bolt_action_probe_provenance.json
results/tunnel/bolt_action_probe_provenance.json: $(STALE_GATE) studies/tunnel/bolt_action_probe.py \
        data/materials/tunnel_rock.json $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/tunnel/bolt_action_probe.py)
