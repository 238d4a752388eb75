"""Guards: a time step above the scene's limits is refused before any step; a run whose
kinetic energy explodes is stopped with a message."""
import pytest

from yade_scripts.bolts.bolted_block import BoltedBlock, build_bolted_block
from yade_scripts.common.guards import (EnergyWatch, RunawayError, check_timestep, run_guarded,
                                 scene_timestep_limits_s)


def test_timestep_above_the_interface_or_pwave_limit_is_refused(fresh_scene):
    O = fresh_scene
    pim, bolts, rock = build_bolted_block(BoltedBlock())
    limits = scene_timestep_limits_s(pim)
    assert limits["interface"] > 0 and limits["pwave"] > 0
    assert limits["combined"] <= min(limits["interface"], limits["pwave"])
    assert O.dt <= limits["combined"]
    with pytest.raises(ValueError, match="dt_s.*exceeds"):
        check_timestep(1.01 * limits["combined"] * 2, pim)


def test_exploding_run_is_stopped_by_the_energy_watch(fresh_scene):
    O = fresh_scene
    watch = EnergyWatch(max_kinetic_energy_J=1.0, period=10)
    pim, bolts, rock = build_bolted_block(BoltedBlock(), after_newton=[watch.engine()])
    O.dt = 20 * O.dt  # far beyond the stable step: the bonded block blows up
    for b in O.bodies:
        b.state.vel = (1e-3, 0, 0) if b.id % 2 else (-1e-3, 0, 0)
    with pytest.raises(RunawayError, match="kinetic energy"):
        run_guarded(5000, watch)
    assert O.iter < 5000
