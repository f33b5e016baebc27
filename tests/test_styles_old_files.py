"""Files an older bondgran wrote stop with the way forward, not with LAMMPS's bare "Unknown
identifier"."""

from bondgran.formats.datafile import REFERENCE_SECTION
from lmpscripts import create, fails_with, preamble, runs_ok, styles, two_spheres


def test_a_data_file_with_the_old_bgref_section_names_its_line_and_the_way_forward(tmp_path):
    """Before 15 Dec 2026 the reference positions were fix property/atom's own section, named
    after its fix (bgref), at 6 digits."""
    runs_ok(tmp_path, two_spheres() + styles() + create() + "write_data bonded.data\n")
    text = (tmp_path / "bonded.data").read_text().replace(REFERENCE_SECTION, "bgref", 1)
    (tmp_path / "old.data").write_text(text)
    line = next(n for n, row in enumerate(text.splitlines(), start=1) if row.startswith("bgref"))
    error = fails_with(tmp_path, preamble() + "bondgran/read_data old.data\n",
                       f"old.data:{line}: section bgref holds the reference positions")
    assert f"sed -i 's/^bgref$/{REFERENCE_SECTION}/' old.data" in error
