# Laboratory validation: back analysis, pull-out, direct shear, sensitivity. Included by the
# main Makefile (YADE, PY, deps, engines, if-stale).
LAB_DATA := data/materials/concrete_pullout.json data/materials/concrete_shear.json

.PHONY: back-analysis pullout shear lab-sensitivity lab

# A refit is an explicit act: it overwrites data/fitted/*.json, which the lab studies read.
back-analysis: engines
	$(YADE) -n -j1 -x studies/lab/back_analysis.py

data/fitted/%.json:
	@echo "data/fitted/$*.json is missing: run make back-analysis (it overwrites the fitted values)"; exit 1

pullout: results/pullout/runs/base.json
results/pullout/runs/base.json: $(STALE_GATE) studies/lab/pullout.py data/fitted/pullout.json $(LAB_DATA) \
                                $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/lab/pullout.py)

shear: results/shear/runs/base.json
results/shear/runs/base.json: $(STALE_GATE) studies/lab/shear.py data/fitted/shear.json $(LAB_DATA) \
                              $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/lab/shear.py)

# Both tables in parallel jobs (yade-batch, one thread each; a stored, up-to-date run is
# skipped), then figures and CSV.
lab-sensitivity: results/pullout/sensitivity.csv
results/pullout/sensitivity.csv: studies/lab/lab_sensitivity.py studies/lab/pullout_sensitivity.table \
                                 studies/lab/shear_sensitivity.table data/fitted/pullout.json \
                                 data/fitted/shear.json $(LAB_DATA) $(PKG_SOURCES) | engines
	@mkdir -p results/lab
	yade-batch -j2 --job-threads=1 --log 'results/lab/batch.@.log' \
	    studies/lab/pullout_sensitivity.table studies/lab/lab_sensitivity.py
	yade-batch -j2 --job-threads=1 --log 'results/lab/batch.@.log' \
	    studies/lab/shear_sensitivity.table studies/lab/lab_sensitivity.py
	$(YADE) -n -j1 -x studies/lab/lab_sensitivity.py collect

lab: pullout shear lab-sensitivity

# Pull-out with Table 1's interface and the normal-stress mechanisms (issue 13 item 2): a
# psi scan, then lateral stress. A stored run is kept unless tools/stale.py calls it stale.
T1_DIR := results/pullout/table1_mechanisms
.PHONY: table1-mechanisms
table1-mechanisms: $(T1_DIR)/summary.csv
$(T1_DIR)/summary.csv: studies/lab/table1_mechanisms.py $(LAB_DATA) $(PKG_SOURCES) | engines
	@for f in $(wildcard $(T1_DIR)/psi*.json); do $(PY) tools/stale.py $$f || rm -f $$f; done
	$(YADE) -n -j1 -x studies/lab/table1_mechanisms.py --psi 0,10,1
	$(YADE) -n -j1 -x studies/lab/table1_mechanisms.py --psi 0 --confining-MPa 1,2,4

# Pull-out by the paper's mechanism (issue 13 item 2): Table 1's interface, the bolt
# included, a dilation that ends; psi and s_d fitted on 3 seeds, then the figure 7 trends
# (yade-batch, one thread each; a stored, up-to-date run is skipped).
TF_DIR := results/pullout/table1_fit
.PHONY: table1-pullout-fit table1-pullout-trends
table1-pullout-fit: $(TF_DIR)/fitted.json
$(TF_DIR)/fitted.json: $(STALE_GATE) studies/lab/table1_pullout_fit.py $(LAB_DATA) $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/lab/table1_pullout_fit.py)
table1-pullout-trends: $(TF_DIR)/sensitivity.csv
$(TF_DIR)/sensitivity.csv: $(TF_DIR)/fitted.json studies/lab/table1_pullout_trends.py \
        studies/lab/table1_pullout_trends.table $(PKG_SOURCES) | engines
	@for f in $(wildcard $(TF_DIR)/trends/*.json); do $(PY) tools/stale.py $$f || rm -f $$f; done
	yade-batch -j2 --job-threads=1 --log '$(TF_DIR)/trends/batch.@.log' \
	    studies/lab/table1_pullout_trends.table studies/lab/table1_pullout_trends.py
	$(YADE) -n -j1 -x studies/lab/table1_pullout_trends.py collect

# Direct shear with Table 1's bolt bonds breaking on force, or on force and moment as
# PFC's parallel bonds, and the fitted case on the parallel-bond rule (issue 13 item 3).
TS_DIR := results/shear/table1_mechanisms
.PHONY: table1-shear
table1-shear: $(TS_DIR)/summary.csv
$(TS_DIR)/%.json: $(STALE_GATE) studies/lab/table1_shear.py $(LAB_DATA) data/fitted/shear.json | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/lab/table1_shear.py run $*)
$(TS_DIR)/summary.csv: $(foreach c,table1_force table1_moment fitted_moment,$(TS_DIR)/$(c).json)
	$(YADE) -n -j1 -x studies/lab/table1_shear.py collect

# Where the lab cases depart from Table 1, with the measured reason for each (issue 13
# item 5); reads stored results only (no YADE).
.PHONY: table1-deviation
table1-deviation: results/lab/table1_deviation.csv
results/lab/table1_deviation.csv: studies/lab/table1_deviation.py data/fitted/pullout.json \
        data/fitted/shear.json results/pullout/summary.csv results/pullout/quasi_static_checks.csv \
        results/shear/sensitivity.csv results/pullout/table1_mechanisms/summary.csv \
        results/shear/table1_mechanisms/summary.csv $(wildcard $(TF_DIR)/fitted.json)
	$(PY) studies/lab/table1_deviation.py

# Each PIM correction alone off in the fitted pull-out and direct shear (issue 11 item 5),
# with a time-step noise run; seed 1.
AB_DIR := results/lab/ablation
AB_VARIANTS := none area_equalization normal_stiffness_adjustment shear_stiffness_adjustment \
               surplus_force_recapture normal_force_redistribution \
               timestep_0.9
.PHONY: lab-ablation
lab-ablation: results/lab/correction_ablation.csv
$(AB_DIR)/pullout_%.json: $(STALE_GATE) studies/lab/correction_ablation.py $(LAB_DATA) data/fitted/pullout.json $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/lab/correction_ablation.py run pullout $*)
$(AB_DIR)/shear_%.json: $(STALE_GATE) studies/lab/correction_ablation.py $(LAB_DATA) data/fitted/shear.json $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/lab/correction_ablation.py run shear $*)
results/lab/correction_ablation.csv: $(foreach t,pullout shear,$(foreach v,$(AB_VARIANTS),$(AB_DIR)/$(t)_$(v).json))
	$(YADE) -n -j1 -x studies/lab/correction_ablation.py collect

# Do the lab tests' cracks depend on the concrete's tensile strength? Three cases on each
# concrete and on its variant with the tensile strength halved (issue 13 item 4).
TP_DIR := results/lab/tension_probe
# The psi = 10 deg pull-out on the weak concrete ends at the kinetic-energy guard: its stored
# outcome is the guard's record (<run>_runaway.json), and the run's exit status is not 0.
TP_RUNAWAY := pullout_psi10_tension_half
TP_RUNS := $(filter-out $(TP_DIR)/$(TP_RUNAWAY).json,$(foreach c,pullout_psi10 pullout_fitted shear_fitted,$(foreach m,calibrated tension_half,$(TP_DIR)/$(c)_$(m).json))) \
           $(TP_DIR)/$(TP_RUNAWAY)_runaway.json
.PHONY: lab-tension-probe
lab-tension-probe: $(TP_DIR)/summary.csv
data/materials/concrete_pullout_tension_half.json data/materials/concrete_shear_tension_half.json &: studies/lab/tension_probe.py studies/rock/tension_ratio.py $(LAB_DATA)
	$(YADE) -n -j1 -x studies/lab/tension_probe.py derive
$(TP_DIR)/%.json: $(STALE_GATE) studies/lab/tension_probe.py $(LAB_DATA) data/materials/concrete_pullout_tension_half.json \
        data/materials/concrete_shear_tension_half.json data/fitted/shear.json $(TF_DIR)/fitted.json | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/lab/tension_probe.py run $*)
$(TP_DIR)/$(TP_RUNAWAY)_runaway.json: $(STALE_GATE) studies/lab/tension_probe.py $(LAB_DATA) \
        data/materials/concrete_pullout_tension_half.json | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/lab/tension_probe.py run $(TP_RUNAWAY) || test -f $@)
$(TP_DIR)/summary.csv: $(TP_RUNS)
	$(YADE) -n -j1 -x studies/lab/tension_probe.py collect

# The shear's sensitivity again with the bolt bonds breaking as parallel bonds (issue 13
# item 8: the paper's figure 9 on the new rule); stale rows are removed, then rerun.
TST_DIR := $(TS_DIR)/trends
.PHONY: table1-shear-trends
table1-shear-trends: $(TS_DIR)/sensitivity.csv
$(TS_DIR)/sensitivity.csv: $(TS_DIR)/fitted_moment.json studies/lab/table1_shear_trends.py \
        studies/lab/shear_sensitivity.table results/shear/sensitivity.csv $(PKG_SOURCES) | engines
	@for f in $(wildcard $(TST_DIR)/*.json); do $(PY) tools/stale.py $$f || rm -f $$f; done
	yade-batch -j2 --job-threads=1 --log '$(TST_DIR)/batch.@.log' \
	    studies/lab/shear_sensitivity.table studies/lab/table1_shear_trends.py
	$(YADE) -n -j1 -x studies/lab/table1_shear_trends.py collect
