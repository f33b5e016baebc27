"""Latency of the two MPI operations a bondgran step needs between 2 ranks: a 3-double
MPI_Allreduce (fix bondgran/bonds, every step) and exchanging 96 KB (the ghost positions of
the 100k-sphere benchmark pack).

    mpirun --allow-run-as-root -np 2 /usr/bin/python3 scripts/mpi_latency.py
"""

import time

import numpy as np
from mpi4py import MPI

comm = MPI.COMM_WORLD
if comm.size != 2:
    raise SystemExit("run with mpirun -np 2")
other = 1 - comm.rank
small, small_sum = np.zeros(3), np.zeros(3)
ghosts, received = np.zeros(12000), np.zeros(12000)
for _ in range(100):    # warm-up
    comm.Allreduce(small, small_sum)
comm.Barrier()
start = time.perf_counter()
for _ in range(10000):
    comm.Allreduce(small, small_sum)
allreduce = (time.perf_counter() - start) / 10000
comm.Barrier()
start = time.perf_counter()
for _ in range(1000):
    comm.Sendrecv(ghosts, other, recvbuf=received, source=other)
exchange = (time.perf_counter() - start) / 1000
if comm.rank == 0:
    print(f"MPI_Allreduce of 3 doubles: {1e6 * allreduce:.1f} us; "
          f"exchange of 96 KB: {1e6 * exchange:.1f} us")
