# The PIM interface studies and the coupling benchmark. Included by the main Makefile.
.PHONY: interface interface-law interface-boundary shear-lag interface-ablation bench \
        interface-dilation-probe

# Every interface result (issue 11, item 7): the law's own ratios, the boundary direct shear,
# the shear-lag closed form and the ablation. Each runs only when its result is stale.
interface: interface-law interface-boundary shear-lag interface-ablation

interface-law: results/interface/invariance_provenance.json
results/interface/invariance_provenance.json: $(STALE_GATE) studies/bolts/interface_invariance.py \
        studies/bolts/interface_invariance.table $(PKG_SOURCES) $(PIM_MODULE) | engines
	$(call if-stale,$@,$(YADE) -n -x studies/bolts/interface_invariance.py)

# A benchmark: one process per measurement, alternated over 5 repetitions (3 for the scaling; coupling.csv,
# scaling.csv); nothing else may run on the machine meanwhile (README).
bench: results/bench/coupling_provenance.json
results/bench/coupling_provenance.json: $(STALE_GATE) studies/bolts/bench_coupling.py $(PKG_SOURCES) \
                                         $(PIM_MODULE) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/bolts/bench_coupling.py)

# The interface direct shear read from the boundary (platen force over W t, applied normal
# stress, platen displacement less the block's own compliance): 3 sizes x 3 seeds, on/off.
interface-boundary: results/interface/boundary_provenance.json
results/interface/boundary_provenance.json: $(STALE_GATE) studies/bolts/interface_invariance.py \
        $(PKG_SOURCES) $(PIM_MODULE) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/bolts/interface_invariance.py --boundary)

# Progressive slip of an elastic bolt against the grouted-bolt (shear-lag) closed form.
shear-lag: results/interface/shear_lag_provenance.json
results/interface/shear_lag_provenance.json: $(STALE_GATE) studies/bolts/shear_lag.py $(PKG_SOURCES) \
        $(PIM_MODULE) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/bolts/shear_lag.py --rate-check)

# Each correction alone off, over the boundary shear, shear-lag and non-uniform cases.
interface-ablation: results/interface/ablation_provenance.json
results/interface/ablation_provenance.json: $(STALE_GATE) studies/bolts/ablation.py $(PKG_SOURCES) \
        $(PIM_MODULE) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/bolts/ablation.py)

# How far the interface's dilation goes in a sheared block, with and without its end
# (two coarse direct-shear runs, a few minutes).
interface-dilation-probe: results/interface/dilation_probe_provenance.json
results/interface/dilation_probe_provenance.json: $(STALE_GATE) studies/bolts/dilation_probe.py $(PIM_MODULE) \
        $(PKG_SOURCES) | engines
	$(call if-stale,$@,$(YADE) -n -j1 -x studies/bolts/dilation_probe.py)
