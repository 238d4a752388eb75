# Laboratory validation (issue 4): back analysis, pull-out, direct shear, sensitivity.
# Included by the main Makefile, which defines YADE, PY, deps and the engine build.
LAB_SOURCES := yade_scripts/pullout_test.py yade_scripts/bolt_shear_test.py \
               yade_scripts/lab_study.py yade_scripts/back_analysis.py yade_scripts/cracks.py \
               yade_scripts/force_balance.py yade_scripts/bolted_block.py \
               yade_scripts/pim_engine.py yade_scripts/bolt.py yade_scripts/interface.py \
               data/materials/concrete_pullout.json data/materials/concrete_shear.json

.PHONY: back-analysis pullout shear lab-sensitivity lab

# Fitted values are data (committed); rebuilt when missing or older than their sources.
back-analysis: data/fitted/pullout.json data/fitted/shear.json

data/fitted/%.json: $(LAB_SOURCES) studies/back_analysis.py | engines
	$(YADE) -n -j1 -x studies/back_analysis.py $*

# Base case, quasi-static checks, figures; then the sensitivity rows rejoin summary.csv.
pullout: data/fitted/pullout.json | engines
	$(YADE) -n -j1 -x studies/pullout.py

shear: data/fitted/shear.json | engines
	$(YADE) -n -j1 -x studies/shear.py

# Both tables in parallel jobs (yade-batch, one thread each), then figures and CSV.
lab-sensitivity: data/fitted/pullout.json data/fitted/shear.json | engines
	@mkdir -p results/lab
	yade-batch -j2 --job-threads=1 --log 'results/lab/batch.@.log' \
	    studies/pullout_sensitivity.table studies/lab_sensitivity.py
	yade-batch -j2 --job-threads=1 --log 'results/lab/batch.@.log' \
	    studies/shear_sensitivity.table studies/lab_sensitivity.py
	$(YADE) -n -j1 -x studies/lab_sensitivity.py collect

lab: pullout shear lab-sensitivity
