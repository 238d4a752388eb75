# Calibration of the bonded rock and concrete (issue 3); included by the main Makefile,
# which defines YADE, PY and deps.
CALIB_DIR     := results/calibration
CALIB_SOURCES := studies/rock/calibrate.py yade_scripts/rock/labtests.py yade_scripts/rock/bonding.py \
                 yade_scripts/rock/specimen.py yade_scripts/rock/materials.py yade_scripts/common/scene.py yade_scripts/rock/calibration.py yade_scripts/rock/calibration_report.py

.PHONY: calibrate specimens-report specimen-size

calibrate: $(CALIB_DIR)/materials.csv

# One single-threaded run calibrates every material and writes data/materials/*.json.
$(CALIB_DIR)/materials.csv: $(CALIB_SOURCES) | deps
	$(YADE) -n -j1 -x studies/rock/calibrate.py

# Particle counts of the paper's specimens (results/calibration/specimens.csv).
specimens-report: | deps
	$(PY) studies/rock/specimens_report.py

# UCS against specimen width, the justification of the calibration specimen size
# (the concrete and the rock, each at its calibrated parameters).
specimen-size: $(CALIB_DIR)/specimen_size.csv $(CALIB_DIR)/specimen_size_tunnel_rock.csv

$(CALIB_DIR)/specimen_size.csv: studies/rock/specimen_size.py $(CALIB_DIR)/materials.csv | deps
	$(YADE) -n -j1 -x studies/rock/specimen_size.py --material=concrete_shear

$(CALIB_DIR)/specimen_size_tunnel_rock.csv: studies/rock/specimen_size.py $(CALIB_DIR)/materials.csv | deps
	$(YADE) -n -j1 -x studies/rock/specimen_size.py --material=tunnel_rock
