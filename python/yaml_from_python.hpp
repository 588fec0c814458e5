#pragma once
// A Python value as a YAML node, so that a dict given to simulate() or run(),
// and the keyword options of solve(), go through the parser the experiment
// files go through (experiments/spec/parse_spec.hpp): the same keys, defaults,
// checks and messages.
#include <pybind11/pybind11.h>
#include <yaml-cpp/yaml.h>

#include <string>

namespace mm::py_api {

// value: dict (string keys), list or tuple, str, bool, int, float (numpy
// scalars too), None. path: where value sits, for the TypeError of any other type.
YAML::Node yaml_from_python(const pybind11::handle& value, const std::string& path);

}  // namespace mm::py_api
