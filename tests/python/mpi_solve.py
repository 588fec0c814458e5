"""Run under mpirun by test_mpi.py: every process passes its own share of an
export's intervals (the CLI's split, mapmaker.interval_share) to
mapmaker.solve with MPI.COMM_WORLD, and solves the export with solve_export
too; process 0 saves the results as OUT/<preconditioner>_{arrays,export}.npz.
Then the last process alone puts a NaN in its TOD: every process must raise
(none left waiting in a reduction), each writing its message to OUT/error<rank>.txt.
usage: mpirun -np N python3 mpi_solve.py EXPORT_DIR OUT_DIR"""
import os
import sys

import numpy as np
from mpi4py import MPI

import mapmaker
from conftest import TOLERANCE, load_export

SOLVERS = {"bd": {"preconditioner": "bd"},
           "a_priori": {"preconditioner": "two_level", "coarse_space": "a_priori"}}


def main(export_dir, out_dir):
    comm = MPI.COMM_WORLD
    a = load_export(export_dir)
    first, last = mapmaker.interval_share(a["intervals"], comm.size, comm.rank)
    iv = a["intervals"][first:last]
    t0, t1 = (iv[0, 0], iv[-1, 1]) if last > first else (0, 0)
    for name, solver in SOLVERS.items():
        by_arrays = mapmaker.solve(a["pixels"][t0:t1], a["tod"][t0:t1], iv, nside=a["nside"],
                                   weights=a["weights"][t0:t1], ninv_rows=a["ninv_rows"][first:last], comm=comm,
                                   tolerance=TOLERANCE, **solver)
        by_export = mapmaker.solve_export(export_dir, comm=comm, tolerance=TOLERANCE, **solver)
        if comm.rank == 0:
            for how, r in (("arrays", by_arrays), ("export", by_export)):
                np.savez(os.path.join(out_dir, f"{name}_{how}.npz"), map=r.map, residuals=r.residuals,
                         iterations=r.iterations, hits=r.hits)

    tod = a["tod"][t0:t1].copy()
    if comm.rank == comm.size - 1 and tod.size:
        tod[tod.size // 2] = np.nan
    try:
        mapmaker.solve(a["pixels"][t0:t1], tod, iv, nside=a["nside"], weights=a["weights"][t0:t1],
                       ninv_rows=a["ninv_rows"][first:last], comm=comm)
        message = "no error"
    except mapmaker.DataError as e:
        message = str(e)
    with open(os.path.join(out_dir, f"error{comm.rank}.txt"), "w") as f:
        f.write(message)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
