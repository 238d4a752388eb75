# The bolt methods compared (issue 12): each method's back analysis, then the pull-out at
# 3 resolutions x 3 seeds with the fitted values kept. Included by the main Makefile.
# A stored run or fit is kept unless tools/stale.py calls it stale; -j2 runs two at a time.
METHODS_STUDY := studies/methods/pullout_methods.py
METHOD_NAMES  := pim_plain jcfpm_smooth_joint bonded_element strengthened_zone
METHOD_FITS   := $(patsubst %,data/fitted/methods/pullout_%.json,$(METHOD_NAMES))
METHOD_RUNS   := $(foreach m,pim $(METHOD_NAMES),$(foreach r,1 1.5 2.25,$(foreach s,1 2 3,\
                 results/methods/pullout_runs/$(m)_r$(r)_s$(s).json)))
.PHONY: methods methods-fits methods-runs

methods: results/methods/pareto.csv
methods-fits: $(METHOD_FITS)
methods-runs: $(METHOD_RUNS)

# A fit runs when missing or stale (its inputs changed); the runs read its values.
data/fitted/methods/pullout_%.json: | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x $(METHODS_STUDY) fit $*)

results/methods/pullout_runs/%.json: $(METHODS_STUDY) $(METHOD_FITS) $(LAB_DATA) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x $(METHODS_STUDY) run-name $*)

results/methods/pareto.csv: $(METHOD_RUNS)
	$(YADE) -n -j1 -x $(METHODS_STUDY) collect
