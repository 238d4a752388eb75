# The PIM interface studies and the coupling benchmark. Included by the main Makefile.
.PHONY: interface bench

interface: results/interface/invariance_provenance.json
results/interface/invariance_provenance.json: studies/bolts/interface_invariance.py \
        studies/bolts/interface_invariance.table $(PKG_SOURCES) $(PIM_MODULE) | engines
	$(call if-stale,$@,$(YADE) -n -x studies/bolts/interface_invariance.py)

# A benchmark: nothing else may run on the machine meanwhile (README).
bench: results/bench/coupling_provenance.json
results/bench/coupling_provenance.json: studies/bolts/bench_coupling.py $(PKG_SOURCES) \
                                         $(PIM_MODULE) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/bolts/bench_coupling.py)
