#include "python/array_solver.hpp"

#include <chrono>

#include "experiments/run/all_or_none.hpp"
#include "experiments/run/map_products.hpp"
#include "experiments/run/scan_coverage.hpp"
#include "python/mpi_comm.hpp"
#include "python/progress_observer.hpp"
#include "python/solve_checks.hpp"
#include "python/solver_options.hpp"
#include "solver/clock.hpp"

namespace mm::py_api {

namespace py = pybind11;

ArraySolver::ArraySolver(const ArrayArguments& args, const py::handle& tod, const py::handle& prior_tod,
                         py::object comm, py::dict options, const std::string& caller)
    : comm_obj_(std::move(comm)), comm_(communicator_from(comm_obj_)), nside_(args.nside) {
  // The options, on every process before its first reduction (a process
  // whose ninv_rows are malformed must not leave the others waiting).
  exp::RunSpec run;
  exp::all_or_none(*comm_, [&] {
    // The rows fix λ: lambda_t is theirs, apodization already in them.
    const long lambda = rows_lambda(args);
    if (lambda >= 0) {
      if (options.contains("lambda_t") && options["lambda_t"].cast<long>() != lambda)
        throw py::value_error(caller + ": lambda_t = " + py::str(options["lambda_t"]).cast<std::string>() +
                              ", but ninv_rows has " + std::to_string(lambda + 1) +
                              " columns (lambda_t + 1): leave lambda_t out, the rows decide it");
      if (options.contains("apodize") && options["apodize"].cast<bool>())
        throw py::value_error(caller +
                              ": apodize applies to rows built from a PSD (noise=); ninv_rows are used "
                              "as given, apodized or not");
      options["lambda_t"] = lambda;
    }
    run = run_from_options(options, caller);
  });
  const exp::SolverSpec spec = solver_spec(run, *comm_);
  auto share = array_share(args, spec, *comm_);
  exp::TimeDomain& td = share->td;
  std::vector<double> zeros;  // the operators need a TOD for their b; none given: zeros
  RealArray first_tod;
  if (!tod.is_none()) {
    first_tod = checked_tod(tod, "tod", td.interval_begin, td.origin, *comm_);
    td.tod = first_tod.values();
  } else {
    zeros.assign(td.interval_begin.back(), 0.0);
    td.tod = zeros;
  }
  validate_collectively(td, *comm_);
  RealArray prior;
  if (!prior_tod.is_none()) prior = checked_tod(prior_tod, "prior_tod", td.interval_begin, td.origin, *comm_);
  interval_begin_ = td.interval_begin;
  origin_ = td.origin;
  samples_ = share->total_samples;
  intervals_ = share->total_intervals;
  py::gil_scoped_release release;
  const auto t0 = std::chrono::steady_clock::now();
  exp::Problem pb = exp::assemble_problem(std::move(td), spec, *comm_);
  pb.total_intervals = intervals_;
  hits_ = hit_counts(share->pixels.values(), nside_, *comm_);
  std::vector<double> prior_b;
  if (!prior_tod.is_none()) {
    prior_b.assign(pb.domain->size(), 0.0);
    pb.a->rhs(prior.values(), prior_b);
  }
  session_ = std::make_unique<SolveSession>(std::move(pb), spec, std::move(prior_b));
  assemble_s_ = seconds_since(t0);
}

namespace {

// Takes the solver's lock without holding the GIL, so that the thread in the
// solve can take the GIL for its progress callback meanwhile.
std::unique_lock<std::mutex> lock_released(std::mutex& m) {
  std::unique_lock<std::mutex> lock(m, std::defer_lock);
  py::gil_scoped_release release;
  lock.lock();
  return lock;
}

}  // namespace

Result ArraySolver::solve(const py::handle& tod, const py::object& progress) {
  const auto lock = lock_released(solving_);
  RealArray d = checked_tod(tod, "tod", interval_begin_, origin_, *comm_);
  PythonProgress observer(progress, comm_->size() == 1);
  SolveOutcome out;
  std::vector<double> binned_b;
  {
    py::gil_scoped_release release;
    binned_b = exp::binned_rhs(session_->problem(), d.values());  // collective
    out = session_->solve(session_->rhs(d.values()), &observer);
  }
  return result(out, binned_b);
}

Result ArraySolver::solve_first(const py::object& progress) {
  const auto lock = lock_released(solving_);
  PythonProgress observer(progress, comm_->size() == 1);
  SolveOutcome out;
  {
    py::gil_scoped_release release;
    out = session_->solve(session_->problem().b, &observer);
  }
  return result(out, session_->problem().binned_b);
}

void ArraySolver::warn_if_many_excluded() const {
  const exp::Problem& pb = session_->problem();
  if (comm_->rank() != 0 || pb.excluded_pixels == 0 || pb.observed_pixels == 0) return;
  const double percent = 100.0 * static_cast<double>(pb.excluded_pixels) / static_cast<double>(pb.observed_pixels);
  if (percent <= exp::kExcludedWarnPercent) return;
  const std::string text =
      exp::excluded_pixels_warning(pb.excluded_pixels, pb.observed_pixels, session_->spec().rcond_threshold);
  if (PyErr_WarnEx(PyExc_UserWarning, text.c_str(), 1) != 0) throw py::error_already_set();
}

Result ArraySolver::result(const SolveOutcome& out, std::span<const double> binned_b) {
  Result r = make_result(out, session_->problem(), nside_, hits_, binned_b, samples_, intervals_, assemble_s_);
  assemble_s_ = 0;  // the operators' set-up is reported with the first solve only
  return r;
}

}  // namespace mm::py_api
