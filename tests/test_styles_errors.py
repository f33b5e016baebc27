"""Bad input to the styles stops with a clear message (LAMMPS error->all), never a crash or a
silent default; a script names only the styles, which make their companions."""

import pytest

from bondgran.formats.datafile import REFERENCE_SECTION
from bondgran.engine import REFERENCE_FIX, run_subprocess
from lmpscripts import create, fails_with, preamble, run, runs_ok, styles, two_spheres


def test_the_base_script_runs(tmp_path):
    """The scripts below differ from this working one by one mistake each."""
    path = tmp_path / "in.ok"
    path.write_text(two_spheres() + styles() + create() + run())
    run_subprocess(path, cwd=tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("line, message", [
    ("bond_coeff 1 1000 1e-3", "bond_coeff for bondgran needs"),
    ("bond_coeff 1 -5 1e-3 1e-3", "stiffness k = -5 must be finite and > 0"),
    ("bond_coeff 1 1000 0 1e-3", "break limits must be > 0"),
    ("bond_coeff 1 1000 1e-3 -1e-3", "break limits must be > 0"),
    ("bond_coeff 1 1000 strain 0.1", "bond_coeff for bondgran needs"),
    ("bond_coeff 1 abc 1e-3 1e-3", "Expected floating point parameter"),
    ("pair_coeff * * 0", "stiffness k_c = 0 must be finite and > 0"),
    ("pair_coeff * *", "pair_coeff for bondgran/contact needs"),
    ("pair_style bondgran/contact 2.0", "takes no arguments"),
    ("bond_style bondgran dt/safety -1", "dt/safety must be > 0"),
    ("bond_style bondgran colour red", "unknown keyword colour"),
    ("bond_style bondgran log", "keyword log needs a value"),
    ("fix w all wall/bondgran -1 zlo 0 0 0", "stiffness k_w = -1"),
    ("fix w all wall/bondgran 1000 top 0 0 0", "expected a face"),
    ("fix w all wall/bondgran 1000 zlo 0 0", "needs three numbers"),
    ("fix w all wall/bondgran 1000 zlo 0 0 0 zlo 1 0 0", "face zlo given twice"),
    # LAMMPS 2021 reads 1e999 as inf, which the fix refuses; 2025 refuses it as it reads it
    ("fix w all wall/bondgran 1000 zlo 1e999 0 0", ("all three must be finite", "out of range")),
    ("fix w all wall/bondgran 1000 zlo 0 0 1e999", ("all three must be finite", "out of range")),
])
def test_bad_coefficients_and_keywords(tmp_path, line, message):
    script = two_spheres() + styles() + line + "\n" + create() + run()
    if isinstance(message, tuple):
        error = fails_with(tmp_path, script, "")
        assert any(m in error for m in message), error
    else:
        fails_with(tmp_path, script, message)


def test_overlap_deeper_than_dp_names_the_pair(tmp_path):
    script = two_spheres(x2=0.0017) + styles() + create() + run()
    error = fails_with(tmp_path, script, "atoms 1 and 2 overlap by 0.0003")
    assert "more than dp = 0.0001" in error


def test_missing_rest_lengths(tmp_path):
    """A bonded data file without the reference section has no rest lengths."""
    write = two_spheres() + styles() + create() + "write_data bonded.data\n"
    (tmp_path / "in.write").write_text(write)
    run_subprocess(tmp_path / "in.write", cwd=tmp_path)
    text = (tmp_path / "bonded.data").read_text()
    cut = text.index(f"\n{REFERENCE_SECTION}")
    (tmp_path / "norest.data").write_text(text[:cut] + "\n")
    script = preamble("p p p") + "read_data norest.data nocoeff\n" + styles() + run()
    fails_with(tmp_path, script, "bond 1-2 has rest length 0")


def test_ghost_cutoff_too_short_for_a_stretched_bond(tmp_path):
    script = two_spheres() + styles(ghost=0.0025) + create() + run()
    fails_with(tmp_path, script, "longer than the ghost cut-off")


def test_atom_style_without_radius(tmp_path):
    # not the preamble: its atom style is the point of the test
    script = """
units si
atom_style bond
region box block -0.05 0.05 -0.05 0.05 -0.05 0.05
create_box 1 box bond/types 1 extra/bond/per/atom 4
create_atoms 1 single 0 0 0
mass 1 1e-3
pair_style bondgran/contact
pair_coeff * * 1000
run 0
"""
    fails_with(tmp_path, script, "requires per-atom radius")


@pytest.mark.parametrize("spheres, message", [
    ({"special_bonds": "lj/coul 1 1 1"},               # bonded pairs as contacts too
     "requires 'special_bonds lj/coul 0 1 1'"),
    ({"special_bonds": "lj 0 1 1 coul 1 1 1"},
     "special_bonds lj and coul weights of bonded pairs differ"),
], ids=["special_bonds 1 1 1", "lj and coul differ"])
def test_special_bonds_the_model_cannot_use(tmp_path, spheres, message):
    """Weights other than LAMMPS's defaults (which the styles set to lj/coul 0 1 1) are
    refused."""
    script = two_spheres(**spheres) + styles() + "write_data x.data\n" + run()
    fails_with(tmp_path, script, message)


def test_a_script_names_only_the_styles(tmp_path):
    """Units, atom style, a box, the pair and bond styles and the bond rule: the styles set
    special_bonds, make the reference-position store and the break bookkeeper, and say so."""
    output = runs_ok(tmp_path, two_spheres() + styles(settings="log breaks.txt") + create()
                     + "write_data x.data\n" + run()
                     + 'variable b equal f_bondgran[1]\nprint "intact bonds ${b}"\n')
    assert "bond_style bondgran: special_bonds lj/coul 0 1 1" in output
    assert "intact bonds 1" in output
    assert (tmp_path / "breaks.txt").read_text().startswith("# bond breaks")
    assert REFERENCE_SECTION in (tmp_path / "x.data").read_text()


@pytest.mark.slow
@pytest.mark.parametrize("line, message", [
    ("fix bonds all bondgran/bonds log breaks.txt", "bond_style bondgran creates its companion"),
    ("fix mine all BONDGRAN/BREAKS", "created by bond_style bondgran itself"),
    ("fix bondgran_dt all BONDGRAN/TIMESTEP 0.5 x", "created by bond_style bondgran itself"),
    ("fix x all BONDGRAN/REFERENCE", "created by the bondgran styles themselves"),
], ids=["the old fix bondgran/bonds", "breaks", "timestep", "reference"])
def test_companions_are_not_made_by_hand(tmp_path, line, message):
    """An old script's fix bondgran/bonds stops with the new way; the companions' styles are the
    styles' own."""
    fails_with(tmp_path, two_spheres() + styles() + line + "\n" + create() + run(), message)


@pytest.mark.slow
def test_a_reference_store_of_another_kind_is_refused(tmp_path):
    """The styles make the store 'fix bgref all property/atom d2_bgref 3 ghost yes'; a fix of
    that ID that is not the same is refused, one defined by hand the same way is taken."""
    no_ghosts = f"fix {REFERENCE_FIX} all property/atom d2_{REFERENCE_FIX} 3 ghost no"
    fails_with(tmp_path, two_spheres(reference_fix=no_ghosts) + styles(),
               f"fix {REFERENCE_FIX} is the store of the bonds' reference positions")
    other = f"fix {REFERENCE_FIX} all property/atom d_other"
    fails_with(tmp_path, two_spheres(reference_fix=other) + styles(),
               f"fix {REFERENCE_FIX} is the store of the bonds' reference positions")
    same = f"fix {REFERENCE_FIX} all property/atom d2_{REFERENCE_FIX} 3 ghost yes"
    runs_ok(tmp_path, two_spheres(reference_fix=same) + styles() + create() + run())
