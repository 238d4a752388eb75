"""Results are written then renamed: an error leaves the previous files, whole."""
import pytest

from yade_scripts.common import atomic_write


def test_a_failed_write_leaves_the_old_file(tmp_path):
    path = tmp_path / "table.csv"
    atomic_write.write_text(path, "old\n")

    class Boom:
        def to_csv(self, index=False):
            raise RuntimeError("interrupted")

    with pytest.raises(RuntimeError):
        atomic_write.write_csv(path, Boom())
    assert path.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["table.csv"]   # no temporary left


def test_files_written_together_are_all_or_none(tmp_path, monkeypatch):
    """A material and its tables: if preparing any of them fails, none is replaced."""
    a, b = tmp_path / "materials.csv", tmp_path / "material.json"
    atomic_write.write_text(a, "old table\n")
    atomic_write.write_text(b, "old material\n")

    texts = {a: "new table\n", b: None}   # the second cannot be written
    with pytest.raises(TypeError):
        atomic_write.write_together(texts)
    assert a.read_text() == "old table\n" and b.read_text() == "old material\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["material.json", "materials.csv"]
    atomic_write.write_together({a: "new table\n", b: "new material\n"})
    assert a.read_text() == "new table\n" and b.read_text() == "new material\n"


def test_a_crash_between_renames_cannot_leave_the_material_older_than_its_tables(tmp_path):
    """The material file, which studies read, is renamed last: the order given."""
    order = []
    import os
    real = os.replace

    def spy(src, dst):
        order.append(str(dst))
        return real(src, dst)

    import yade_scripts.common.atomic_write as aw
    aw.os.replace = spy
    try:
        aw.write_together({tmp_path / "t.csv": "x", tmp_path / "m.json": "y"})
    finally:
        aw.os.replace = real
    assert order[-1].endswith("m.json")


def test_written_files_have_ordinary_permissions(tmp_path):
    import os
    import stat
    path = atomic_write.write_text(tmp_path / "a.txt", "x")
    mode = stat.S_IMODE(os.stat(path).st_mode)
    mask = os.umask(0)
    os.umask(mask)
    assert mode == 0o666 & ~mask
