"""A lab test continued from its checkpoints: a test run with ucs.restart_every > 0 writes
restart.<step> files into its folder beside base.TEST_START (what it runs with); resume_test
cuts its table and break log back to the newest complete one and runs its script on from
there, to the result an uninterrupted test with the same checkpoints gives, bit for bit on the
rank count and processor grid it began on. The uniaxial test checkpoints (inputs/ucs.in); the
others do not yet."""

import numpy as np

from . import base
from ..errors import OutputError
from ..formats import breaklog, runinfo, steptable
from ..formats.runinfo import BREAKS
from ..pipeline.compress import logged_grid, restart_to_resume


def record(folder):
    """A lab test folder's record: test.json once it has finished, its start record before."""
    finished = folder / runinfo.TEST_INFO
    return finished if finished.exists() else folder / base.TEST_START


def is_test_folder(folder):
    """Whether `folder` holds a lab test, finished or not (a record of it)."""
    return record(folder).exists()


def recorded_ranks(folder):
    """The rank count the test in `folder` began on."""
    return int(runinfo.read(record(folder))["ranks"])


def resume_test(runner, folder, resumable):
    """Continues the unfinished lab test in `folder` from its newest complete restart file
    (one a kill cut short is passed over); resumable: {test name: LabTest} of the tests whose
    scripts continue from a restart file. Returns its info, as base.run_test does."""
    if (folder / runinfo.TEST_INFO).exists():
        raise OutputError(f"{folder}: the test has finished ({runinfo.TEST_INFO} is there): "
                          "nothing to resume")
    info = runinfo.read(folder / base.TEST_START)
    test = resumable.get(info["test"])
    if test is None:
        raise OutputError(f"{folder}: a {info['test']} test cannot be resumed (only the "
                          f"{', '.join(resumable)} test writes restart files so far): run it "
                          "again")
    step, restart = restart_to_resume(runner, folder, test.report,
                                      "run the test with --set ucs.restart_every=N")
    if runner.root:
        steptable.cut_back(folder / test.table, lambda s: s < step)
        if (folder / BREAKS).exists():
            breaklog.cut_back(folder / BREAKS, lambda s: s <= step)
    runner.barrier()
    variables = dict(info["variables"], out=folder, resume="yes", restart_file=restart)
    # read_restart does not restore the processor grid, and another grid sums the forces in
    # another order: the resumed run takes the first one's
    grid = logged_grid(folder / f"{test.script.rsplit('.', 1)[0]}.log")
    if grid and int(np.prod(grid)) == runner.size:
        variables["procs"] = " ".join(map(str, grid))

    def tidy():         # the title lines the resumed run wrote again
        steptable.cut_back(folder / test.table, lambda s: True)
        if (folder / BREAKS).exists():
            breaklog.cut_back(folder / BREAKS, lambda s: True)

    return base.finish_test(test, runner, folder, info, variables, f"resume_{step}.log", tidy)
