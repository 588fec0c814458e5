#include "python/solver_options.hpp"

#include "experiments/spec/parse_spec.hpp"
#include "python/yaml_from_python.hpp"

#ifndef MAPMAKER_SOURCE_ROOT
#define MAPMAKER_SOURCE_ROOT ""
#endif

namespace mm::py_api {

namespace py = pybind11;

py::object pop_option(py::dict& options, const char* key) {
  if (!options.contains(key)) return py::none();
  py::object v = options[key];
  PyDict_DelItemString(options.ptr(), key);
  return v;
}

exp::RunSpec run_from_options(const py::dict& options, const std::string& caller, const std::string& input_dir) {
  if (options.contains("reference_tolerance"))
    throw py::value_error(caller +
                          ": reference_tolerance is a runner option (runs.tsv's ref_err_uk): solve again "
                          "with preconditioner=\"bd\" at that tolerance and compare the maps");
  // A minimal experiment around the solver section: no sky to draw, no plots.
  YAML::Node root(YAML::NodeType::Map);
  root["name"] = "python";
  root["sky"]["enabled"] = "false";
  root["output"]["plots"] = "false";
  root["solver"] = yaml_from_python(options, "solver");
  if (options.size() == 0) root["solver"] = YAML::Node(YAML::NodeType::Map);
  if (!input_dir.empty()) root["input"]["dir"] = input_dir;
  const exp::ExperimentSpec spec = exp::parse_experiment(root, caller, MAPMAKER_SOURCE_ROOT);
  return spec.runs.front();
}

}  // namespace mm::py_api
