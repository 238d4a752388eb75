# Laboratory validation (issue 4): back analysis, pull-out, direct shear, sensitivity.
# Included by the main Makefile, which defines YADE, PY, deps and the engine build.
LAB_SOURCES := yade_scripts/lab/pullout.py yade_scripts/lab/direct_shear.py \
               yade_scripts/lab/cases.py yade_scripts/lab/back_analysis.py yade_scripts/analysis/cracks.py \
               yade_scripts/analysis/force_balance.py yade_scripts/bolts/bolted_block.py \
               yade_scripts/bolts/pim_engine.py yade_scripts/bolts/body.py yade_scripts/bolts/interface.py \
               data/materials/concrete_pullout.json data/materials/concrete_shear.json

.PHONY: back-analysis pullout shear lab-sensitivity lab

# Fitted values are data (committed); rebuilt when missing or older than their sources.
back-analysis: data/fitted/pullout.json data/fitted/shear.json

data/fitted/%.json: $(LAB_SOURCES) studies/lab/back_analysis.py | engines
	$(YADE) -n -j1 -x studies/lab/back_analysis.py $*

# Base case, quasi-static checks, figures; then the sensitivity rows rejoin summary.csv.
pullout: data/fitted/pullout.json | engines
	$(YADE) -n -j1 -x studies/lab/pullout.py

shear: data/fitted/shear.json | engines
	$(YADE) -n -j1 -x studies/lab/shear.py

# Both tables in parallel jobs (yade-batch, one thread each), then figures and CSV.
lab-sensitivity: data/fitted/pullout.json data/fitted/shear.json | engines
	@mkdir -p results/lab
	yade-batch -j2 --job-threads=1 --log 'results/lab/batch.@.log' \
	    studies/lab/pullout_sensitivity.table studies/lab/lab_sensitivity.py
	yade-batch -j2 --job-threads=1 --log 'results/lab/batch.@.log' \
	    studies/lab/shear_sensitivity.table studies/lab/lab_sensitivity.py
	$(YADE) -n -j1 -x studies/lab/lab_sensitivity.py collect

lab: pullout shear lab-sensitivity
