# Calibration of the bonded rock and concrete; included by the main Makefile (PY, YADE,
# deps, if-stale). Hours on this machine (README): the materials are data that every study
# reads, so a calibration only runs when its result is stale.
CALIB_DIR := results/calibration
MATERIALS := data/materials/tunnel_rock.json data/materials/concrete_pullout.json \
             data/materials/concrete_shear.json

.PHONY: calibrate specimens-report specimen-size tunnel-envelope

# Explicit, never a side effect of another target: studies list the material files as
# prerequisites (data), and no rule rebuilds them. Calibrates each stale material (or all
# with FORCE=1); each is written with its tables, together. A calibration records the
# revision it started from, "-dirty" if a tracked file outside results/ was modified: so it
# refuses to start from such a tree (the first material's new file
# would make the second one's record dirty). Commit the material it wrote, then run again.
calibrate: | deps
	@for m in tunnel_rock concrete_pullout concrete_shear; do \
	    if [ "$(FORCE)" = "1" ] || ! $(PY) tools/stale.py data/materials/$$m.json; then \
	        $(PY) tools/stale.py --require-clean-tree || exit 1; \
	        $(YADE) -n -j1 -x studies/rock/calibrate.py $$m --processes=2 || exit 1; fi; done

# Particle counts of the paper's specimens (results/calibration/specimens.csv).
specimens-report: $(CALIB_DIR)/specimens.json
$(CALIB_DIR)/specimens.json: $(STALE_GATE) studies/rock/specimens_report.py $(PKG_SOURCES) | deps
	$(call if-stale,$@,$(PY) studies/rock/specimens_report.py)

# UCS against specimen width, the justification of the calibration specimen size.
specimen-size: $(CALIB_DIR)/specimen_size.json $(CALIB_DIR)/specimen_size_tunnel_rock.json
$(CALIB_DIR)/specimen_size.json: $(STALE_GATE) studies/rock/specimen_size.py $(MATERIALS) | deps
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/rock/specimen_size.py --material=concrete_shear)
$(CALIB_DIR)/specimen_size_tunnel_rock.json: $(STALE_GATE) studies/rock/specimen_size.py $(MATERIALS) | deps
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/rock/specimen_size.py --material=tunnel_rock)

# tunnel_rock's strength at the tunnel's stresses (sigma_3 0.5-3 MPa, seeds 1-3), read
# from the calibration's tests (tests.csv).
tunnel-envelope: $(CALIB_DIR)/tunnel_envelope.json
$(CALIB_DIR)/tunnel_envelope.json: $(STALE_GATE) studies/rock/tunnel_envelope.py data/materials/tunnel_rock.json \
                                   $(CALIB_DIR)/tests.csv | deps
	$(call if-stale,$@,$(PY) studies/rock/tunnel_envelope.py)

# How far CPM's contact parameters move the concrete's UCS / tensile strength (issue 13
# item 4): 10 variants x 3 seeds of uniaxial compression and direct tension, 20-wide.
.PHONY: tension-ratio
tension-ratio: $(CALIB_DIR)/tension_ratio_provenance.json
$(CALIB_DIR)/tension_ratio_provenance.json: $(STALE_GATE) studies/rock/tension_ratio.py $(PKG_SOURCES) \
                                            data/materials/concrete_pullout.json | deps
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/rock/tension_ratio.py)
