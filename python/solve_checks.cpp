#include "python/solve_checks.hpp"

#include "experiments/run/all_or_none.hpp"
#include "experiments/run/validate_problem.hpp"
#include "experiments/spec/thread_count.hpp"

namespace mm::py_api {

namespace py = pybind11;

exp::SolverSpec solver_spec(const exp::RunSpec& run, const Communicator& comm) {
  exp::SolverSpec s = run.solver;
  if (s.threads == 0) s.threads = exp::threads_for_this_process(comm);
  return s;
}

RealArray checked_tod(const py::handle& obj, const char* name, const std::vector<std::size_t>& interval_begin,
                      const exp::SampleOrigin& where, const Communicator& comm) {
  RealArray tod;
  exp::all_or_none(comm, [&] {
    tod = RealArray::from(obj, name);
    const std::size_t n = interval_begin.back();
    expect_shape(name, tod.shape(), {n}, "pixels has " + std::to_string(n) + " samples");
    exp::validate_samples(tod.values(), {}, interval_begin, where);
  });
  return tod;
}

void validate_collectively(const exp::TimeDomain& td, const Communicator& comm) {
  exp::all_or_none(comm, [&] {
    exp::validate_intervals(td.interval_begin, td.ninv_rows, td.lambda_t, td.origin);
    exp::validate_pixels(td.pixels, td.nside, td.interval_begin, td.origin);
    exp::validate_samples(td.tod, td.qu_weights, td.interval_begin, td.origin);
    exp::validate_angles(td.psi_rad, td.interval_begin, td.origin);
  });
}

}  // namespace mm::py_api
