"""tools/rerun_tables.py writes tables whose rows are the named cases: read back by the
runner's own reader, each table gives exactly the cases asked for (those a table names),
under one header per table."""
import importlib.util
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("rerun_tables_tool", REPO / "tools" / "rerun_tables.py")
rerun_tables = importlib.util.module_from_spec(spec)
spec.loader.exec_module(rerun_tables)


def test_tables_read_back_as_the_named_cases(tmp_path, capsys):
    from yade_scripts.tunnel import study
    wanted = ["none_ob30_lam0.3_s1",                                  # shallow.table
              "bolts7_L8_ob86_mu0.83_kn2e08_ks9e07_lam0.3_ts0.8_s1",  # timestep's extra column
              "bolts7_L8_ob86_mu0.83_kn2e08_ks9e07_lam0.3_s1",        # in every table
              "no_such_case_s9"]
    rerun_tables.write_tables(str(tmp_path / "t"), wanted)
    assert "no table names no_such_case_s9" in capsys.readouterr().out
    tables = sorted(tmp_path.glob("t_*.table"))
    assert len(tables) == 2                                           # two headers
    read = [study.case_name(r) for t in tables for r in study.read_table(t)]
    assert sorted(read) == sorted(wanted[:3])
