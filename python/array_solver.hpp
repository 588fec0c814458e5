#pragma once
// mapmaker.Solver (and the one-shot solve()): a problem given as numpy arrays
// (array_problem.hpp) assembled once into the CLI's operators, then solved
// for one right-hand side after another (solve_session.hpp), each result a
// mapmaker.Result.
#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "python/array_problem.hpp"
#include "python/result_bindings.hpp"
#include "python/solve_session.hpp"
#include "solver/communicator.hpp"

namespace mm::py_api {

// mapmaker.Solver: the problem's operators and preconditioner, kept for one
// right-hand side after another.
class ArraySolver {
 public:
  // args: the problem's arrays; tod: None, or the first TOD (solve_first()
  // solves the right-hand side built with the operators); prior_tod: None or
  // a noise-only TOD for the a posteriori spaces; comm: None or an mpi4py
  // communicator; options: the solver keys; caller: names the call in messages.
  ArraySolver(const ArrayArguments& args, const pybind11::handle& tod, const pybind11::handle& prior_tod,
              pybind11::object comm, pybind11::dict options, const std::string& caller);

  // The right-hand side of tod (this process's n_samples), solved. Collective.
  // Calls from several threads are served one after another.
  // progress: None or a callable(iteration, rel_residual) (progress_observer.hpp).
  Result solve(const pybind11::handle& tod, const pybind11::object& progress);
  // The right-hand side built with the operators (the constructor's tod). Collective.
  Result solve_first(const pybind11::object& progress);

  std::size_t dim_z() const { return session_->dim_z(); }
  std::size_t solved_pixels() const { return session_->problem().domain->n_global_pixels(); }
  std::size_t excluded_pixels() const { return session_->problem().excluded_pixels; }
  const exp::SolverSpec& spec() const { return session_->spec(); }
  // A Python UserWarning, as `mapmaker run` warns, when more than
  // kExcludedWarnPercent of the observed pixels are excluded (rcond below the
  // threshold): solve() excluded them without a word. Process 0 only; the GIL held.
  void warn_if_many_excluded() const;
  int nside() const { return nside_; }

 private:
  Result result(const SolveOutcome& out, std::span<const double> binned_b);

  pybind11::object comm_obj_;           // keeps the mpi4py communicator alive
  std::unique_ptr<Communicator> comm_;  // before session_: the problem's domain refers to it
  int nside_;
  std::vector<std::size_t> interval_begin_;
  exp::SampleOrigin origin_;
  std::size_t samples_ = 0, intervals_ = 0;
  std::vector<int64_t> hits_;
  double assemble_s_ = 0;
  std::unique_ptr<SolveSession> session_;
  // One solve at a time: the session's work vectors are shared, and two
  // Python threads in one solve (the GIL is released there) made garbage.
  std::mutex solving_;
};

}  // namespace mm::py_api
