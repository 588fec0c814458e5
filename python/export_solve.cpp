#include "python/export_solve.hpp"

#include <chrono>
#include <memory>

#include "experiments/io/problem_import.hpp"
#include "experiments/run/all_or_none.hpp"
#include "experiments/run/validate_problem.hpp"
#include "python/mpi_comm.hpp"
#include "python/progress_observer.hpp"
#include "python/solve_checks.hpp"
#include "python/solve_session.hpp"
#include "python/solver_options.hpp"
#include "solver/clock.hpp"

namespace mm::py_api {

namespace py = pybind11;

Result solve_export(const std::string& dir, py::object comm_obj, const py::dict& options,
                    const py::object& progress) {
  const auto comm = communicator_from(comm_obj);
  const exp::RunSpec run = run_from_options(options, "solve_export()", dir);
  const exp::SolverSpec spec = solver_spec(run, *comm);
  std::unique_ptr<exp::ImportedShare> share;
  exp::all_or_none(*comm, [&] {
    exp::validate_not_empty(run.input.samples, {"input " + run.input.dir});
    share = exp::read_input_share(run.input, comm->rank(), comm->size(), /*count_hits=*/true);
  });
  validate_collectively(share->td, *comm);
  PythonProgress observer(progress, comm->size() == 1);
  SolveOutcome out;
  std::unique_ptr<SolveSession> session;
  std::vector<int64_t> hits;
  double assemble_s = 0;
  {
    py::gil_scoped_release release;
    const auto t0 = std::chrono::steady_clock::now();
    exp::Problem pb = exp::assemble_problem(std::move(share->td), spec, *comm);
    pb.total_intervals = share->total_intervals;
    hits = summed_hits(std::move(share->hits), *comm);
    session = std::make_unique<SolveSession>(std::move(pb), spec, std::vector<double>{});
    assemble_s = seconds_since(t0);
    out = session->solve(session->problem().b, &observer);
  }
  return make_result(out, session->problem(), run.scan.nside, hits, session->problem().binned_b, share->total_samples,
                     share->total_intervals, assemble_s);
}

}  // namespace mm::py_api
