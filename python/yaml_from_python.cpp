#include "python/yaml_from_python.hpp"

namespace mm::py_api {

namespace py = pybind11;

YAML::Node yaml_from_python(const py::handle& value, const std::string& path) {
  if (value.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::dict>(value)) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& [k, v] : py::reinterpret_borrow<py::dict>(value)) {
      if (!py::isinstance<py::str>(k))
        throw py::type_error(path + ": keys must be strings, got " + py::repr(k).cast<std::string>());
      const auto key = k.cast<std::string>();
      map[key] = yaml_from_python(v, path.empty() ? key : path + "." + key);
    }
    return map;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    YAML::Node seq(YAML::NodeType::Sequence);
    std::size_t i = 0;
    for (const auto& v : value) seq.push_back(yaml_from_python(v, path + "[" + std::to_string(i++) + "]"));
    return seq;
  }
  if (py::isinstance<py::str>(value)) return YAML::Node(value.cast<std::string>());
  // bool before int (a Python bool is an int); YAML's spelling of it.
  if (py::isinstance<py::bool_>(value) || py::type::of(value).attr("__name__").cast<std::string>() == "bool_")
    return YAML::Node(std::string(value.cast<bool>() ? "true" : "false"));
  // Integers (numpy's too, through __index__) as their digits; floats as
  // repr, the shortest text that reads back as the same double.
  const auto object = py::reinterpret_borrow<py::object>(value);
  if (py::hasattr(value, "__index__")) return YAML::Node(py::str(py::int_(object)).cast<std::string>());
  if (py::hasattr(value, "__float__")) return YAML::Node(py::repr(py::float_(object)).cast<std::string>());
  throw py::type_error(path + ": expected a dict, list, str, bool, number or None, got " +
                       py::repr(py::type::of(value)).cast<std::string>());
}

}  // namespace mm::py_api
