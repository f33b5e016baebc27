"""The packs a laboratory test runs on: an ensemble's (each member's pack and bonds made once by
stages.prepare_members, then every variant of one or more tests on them, spread over the MPI
groups of pipeline.ensemble), or a pack of one's own bonded by the gap rule. Each returns the
observations (LabTest.observe) as the reports take them: [observation of each member]."""

from . import base
from ..pipeline import ensemble, stages


def run_members(test, groups, params, seeds, variants, out, extra=None):
    """Each member's pack and bonds once, then the test of every variant {label: parameters}
    on it, in out/member_<i>/<label>/; extra: {label: further -var values}. Returns on world
    rank 0 {label: [observation of each member, in seed order]} (None elsewhere)."""
    prepared = stages.prepare_members(groups, params, seeds, out)

    def run(runner, p, data, d0, folder):
        return base.run_test(test, runner, p, data, d0, folder, (extra or {}).get(folder.name))

    return ensemble.test_members(groups, prepared, seeds, variants, out, run, test.observe,
                                 test.describe)


def run_tests(tests, groups, prepared, seeds, params, label, out):
    """Each of `tests` with `params` on the prepared members (stages.prepare_members), in
    out/member_<i>/<label>_<test report>/: {test report: [observation of each member]} on every
    rank (what a calibration compares pack by pack)."""
    found = {}
    for test in tests:
        def run(runner, p, data, d0, folder, test=test):
            return base.run_test(test, runner, p, data, d0, folder)

        name = f"{label}_{test.report}"
        results = ensemble.test_members(groups, prepared, seeds, {name: params}, out, run,
                                        test.observe, test.describe)
        found[test.report] = None if results is None else results[name]
    return groups.share(found)


def bond_pack(runner, params, pack, unit, out):
    """A pack of one's own (a CSV, a GenGeo .geo file in `unit`, or a data file) in out/pack,
    bonded by the gap rule in out/bond: (the bonded data file, its d0)."""
    data, _, _ = stages.prepare_pack(runner, params, out, pack, unit)
    bond = stages.run_bond(runner, params, data, out / "bond")
    return out / "bond" / "bonded.data", bond["d0"]


def test_pack(test, runner, params, data, d0, folder, extra=None):
    """The test on one bonded pack (bond_pack) in `folder`: [its observation] on rank 0 ([None]
    elsewhere), as the reports take an ensemble's."""
    base.run_test(test, runner, params, data, d0, folder, extra)
    if not runner.root:
        return [None]
    o = test.observe(folder)
    o.update(seed=None, group=0, setup_s=0.0)
    return [o]
