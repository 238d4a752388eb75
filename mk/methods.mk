# The bolt methods compared (issue 12): each method's back analysis, then the pull-out at
# 3 resolutions x 3 seeds with the fitted values kept. Included by the main Makefile.
# A stored run or fit is kept unless tools/stale.py calls it stale; -j2 runs two at a time.
METHODS_STUDY := studies/methods/pullout_methods.py
METHOD_NAMES  := pim_plain jcfpm_smooth_joint bonded_element strengthened_zone
METHOD_FITS   := $(patsubst %,data/fitted/methods/pullout_%.json,$(METHOD_NAMES))
METHOD_RUNS   := $(foreach m,pim $(METHOD_NAMES),$(foreach r,1 1.5 2.25,$(foreach s,1 2 3,\
                 results/methods/pullout_runs/$(m)_r$(r)_s$(s).json)))
.PHONY: methods methods-fits methods-runs

methods: results/methods/pareto.csv results/methods/stability.csv results/methods/tunnel.csv \
         results/methods/recapture_check.csv results/methods/scene_size.csv
methods-fits: $(METHOD_FITS)
methods-runs: $(METHOD_RUNS)

# What YADE allows for each method, and each method's installed area (the fits' start).
results/methods/method_checks.json: $(STALE_GATE) studies/bolts/method_checks.py $(LAB_DATA) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/bolts/method_checks.py)

# A fit runs when missing or stale (its inputs changed, the checks among them); the runs
# read its values.
data/fitted/methods/pullout_%.json: $(STALE_GATE) | engines results/methods/method_checks.json
	$(call if-stale,$@,$(YADE) -n -j1 -x $(METHODS_STUDY) fit $*)

results/methods/pullout_runs/%.json: $(STALE_GATE) $(METHODS_STUDY) $(METHOD_FITS) $(LAB_DATA) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x $(METHODS_STUDY) run-name $*)

# The direct shear with the methods that can bolt a joint ((a) to (d)): fits, then runs at
# d and d/1.5 x seeds 1-3 (studies/methods/shear_methods.py); they join pareto.csv.
SHEAR_STUDY := studies/methods/shear_methods.py
SHEAR_FITS  := $(patsubst %,data/fitted/methods/shear_%.json,pim_plain jcfpm_smooth_joint bonded_element)
SHEAR_RUNS  := $(foreach m,pim pim_plain jcfpm_smooth_joint bonded_element,$(foreach r,1 1.5,\
               $(foreach s,1 2 3,results/methods/shear_runs/$(m)_r$(r)_s$(s).json)))
.PHONY: methods-shear-fits methods-shear-runs
methods-shear-fits: $(SHEAR_FITS)
methods-shear-runs: $(SHEAR_RUNS)
data/fitted/methods/shear_%.json: $(STALE_GATE) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x $(SHEAR_STUDY) fit $*)
results/methods/shear_runs/%.json: $(STALE_GATE) $(SHEAR_STUDY) $(SHEAR_FITS) data/fitted/shear.json $(LAB_DATA) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x $(SHEAR_STUDY) run-name $*)

results/methods/pareto.csv: $(METHOD_RUNS) $(SHEAR_RUNS)
	$(YADE) -n -j1 -x $(METHODS_STUDY) collect

# Why the PIM's peak drifts with resolution: the same case without surplus force recapture.
.PHONY: methods-recapture-check
RC_DIR := results/methods/recapture_check
methods-recapture-check: results/methods/recapture_check.csv
results/methods/recapture_check.csv: studies/methods/recapture_check.py $(LAB_DATA) \
        results/methods/pullout_runs/pim_r1_s1.json results/methods/pullout_runs/pim_r1.5_s1.json | engines
	@mkdir -p $(RC_DIR)
	$(call if-stale,$(RC_DIR)/no_recapture_r1.json,$(YADE) -n -j1 -x studies/methods/recapture_check.py 1)
	$(call if-stale,$(RC_DIR)/no_recapture_r1.5.json,$(YADE) -n -j1 -x studies/methods/recapture_check.py 1.5)
	$(YADE) -n -j1 -x studies/methods/recapture_check.py collect

# The stability map (issue 12, item 3): time-step scan and sliding to 5 d per method, the
# interface stiffness scan for the methods with an interface law, the density scan for (a).
# The scan's first factor (0.5) stands for the whole scan.
.PHONY: methods-stability
STAB_STUDY := studies/methods/stability.py
STAB_DIR   := results/methods/stability
STAB_RUNS  := $(foreach m,pim $(METHOD_NAMES),$(STAB_DIR)/timestep_$(m)_0.5.json $(STAB_DIR)/sliding_$(m).json) \
              $(foreach m,pim pim_plain jcfpm_smooth_joint,$(foreach k,1e+07 1e+08 1e+09 1e+10 1e+11,\
                $(STAB_DIR)/interface_stiffness_$(m)_$(k).json)) \
              $(foreach s,1 3 12 48 192,$(STAB_DIR)/density_pim_$(s).json)
methods-stability: results/methods/stability.csv
$(STAB_DIR)/timestep_%_0.5.json: $(STALE_GATE) $(STAB_STUDY) $(METHODS_STUDY) $(METHOD_FITS) $(LAB_DATA) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x $(STAB_STUDY) timestep $*)
$(STAB_DIR)/sliding_%.json: $(STALE_GATE) $(STAB_STUDY) $(METHODS_STUDY) $(METHOD_FITS) $(LAB_DATA) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x $(STAB_STUDY) sliding $*)
$(STAB_DIR)/interface_stiffness_%.json: $(STALE_GATE) $(STAB_STUDY) $(METHODS_STUDY) $(METHOD_FITS) $(LAB_DATA) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x $(STAB_STUDY) interface_stiffness \
	    $(word 1,$(subst _1e, 1e,$*)) $(word 2,$(subst _1e, 1e,$*)))
$(STAB_DIR)/density_pim_%.json: $(STALE_GATE) $(STAB_STUDY) $(METHODS_STUDY) $(LAB_DATA) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x $(STAB_STUDY) density pim $*)
results/methods/stability.csv: $(STAB_RUNS)
	$(YADE) -n -j1 -x $(STAB_STUDY) collect

# The basic tunnel case with method (b) beside the tunnel study's (a) and unsupported case.
.PHONY: methods-tunnel
methods-tunnel: results/methods/tunnel.csv
results/methods/tunnel/pim_plain_bolts7_L8_ob86_mu0.83_kn2e08_ks9e07_lam0.3_s1.json: $(STALE_GATE) \
        studies/methods/tunnel_methods.py data/materials/tunnel_rock.json $(PKG_SOURCES) | engines
	@mkdir -p results/methods/tunnel/raw
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/methods/tunnel_methods.py run pim_plain)
results/methods/tunnel.csv: results/methods/tunnel/pim_plain_bolts7_L8_ob86_mu0.83_kn2e08_ks9e07_lam0.3_s1.json
	$(YADE) -n -j1 -x studies/methods/tunnel_methods.py collect

# Model no more than a scene needs (issue 12, item 4, pull-out part): the fitted pull-out on
# blocks cut down around the bolt, 5 domains x seeds 1-3.
.PHONY: methods-scene-size
SCENE_STUDY := studies/methods/scene_size.py
SCENE_RUNS  := $(foreach d,full w600 h350 w600_h350 w540_h300,$(foreach s,1 2 3,\
               results/methods/scene_size/$(d)_s$(s).json))
methods-scene-size: results/methods/scene_size.csv
results/methods/scene_size/%.json: $(STALE_GATE) $(SCENE_STUDY) $(METHODS_STUDY) $(LAB_DATA) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x $(SCENE_STUDY) run-name $*)
results/methods/scene_size.csv: $(SCENE_RUNS)
	$(YADE) -n -j1 -x $(SCENE_STUDY) collect
