"""The members of an ensemble spread over MPI: MPI.COMM_WORLD split into groups of ranks, each
with its own engine.Runner on its own communicator, taking the members round-robin; world rank
0 gathers what they found. The same code fills the cores of one machine or the nodes of a
cluster. Each member has its folder (member_<i>/); its pack and bonds are made by
stages.prepare_members, then any test runs on every member (test_members)."""

from copy import deepcopy
from pathlib import Path

from ..engine import Runner
from ..errors import SceneError

DEFAULT_MEMBERS = 8


class Groups:
    """MPI.COMM_WORLD split into groups of `ranks_per_member` consecutive ranks, each with a
    Runner on its own communicator; member i runs on group i mod (number of groups). live:
    whether world rank 0 shows the tests' updating progress lines (not --quiet)."""

    def __init__(self, ranks_per_member=1, live=False):
        self.world = Runner(screen=False)
        size = self.world.size
        if ranks_per_member < 1 or size % ranks_per_member:
            raise SceneError(f"--ranks-per-member {ranks_per_member} must divide the {size} MPI "
                             "rank(s)")
        self.count = size // ranks_per_member
        self.index = self.world.rank // ranks_per_member
        comm = self.world.comm.Split(self.index, self.world.rank) if self.world.comm else None
        self.runner = Runner(screen=False, comm=comm)
        self.runner.t0 = self.world.t0
        self.runner.show_live = live

    def mine(self, members):
        return range(self.index, members, self.count)

    def gather(self, items):
        """{key: value} of each group's rank 0 merged on world rank 0 (None elsewhere)."""
        if self.world.comm is None:
            return items
        parts = self.world.comm.gather(items if self.runner.root else {}, root=0)
        return {k: v for part in parts for k, v in part.items()} if self.world.root else None

    def share(self, value):
        """World rank 0's value on every rank."""
        return self.world.comm.bcast(value, root=0) if self.world.comm else value


def seeds(params, members):
    """The packs of an ensemble: pack.seed, pack.seed + 1, ... (member 0 is the scene's own
    pack)."""
    return [params["pack"]["seed"] + i for i in range(members)]


def check_count(members):
    if members < 2:
        raise SceneError(f"--members {members}: an ensemble needs at least 2 packs for a "
                         "standard deviation")


def member_folder(out, i):
    """The folder of member i of an ensemble in `out`."""
    return Path(out) / f"member_{i:02d}"


def test_members(groups, prepared, seeds, variants, out, test, observe, describe):
    """Every variant {label: parameters} of a test on each prepared member (prepare_members),
    in out/member_<i>/<label>/: test(runner, parameters, bonded data, d0, folder) runs it,
    observe(folder) reads it (on a group's rank 0) and describe(observation) is its progress
    line. Returns on world rank 0 {label: [observation of each member, in seed order]} (None
    elsewhere); each observation also carries its seed, group and set-up time."""
    runner = groups.runner
    done = {}
    for i, (d0, setup) in prepared.items():
        folder = member_folder(out, i)
        for label, vp in variants.items():
            vp = deepcopy(vp)
            vp["pack"]["seed"] = seeds[i]
            test(runner.quiet(), vp, folder / "bond" / "bonded.data", d0, folder / label)
            if runner.root:
                o = observe(folder / label)
                o.update(seed=seeds[i], group=groups.index, setup_s=setup)
                done[(label, i)] = o
                runner.say(f"member {i} (seed {seeds[i]}) {label}: {describe(o)}")
    gathered = groups.gather(done)
    if gathered is None:
        return None
    return {label: [gathered[(label, i)] for i in range(len(seeds))] for label in variants}
