#include "python/yaml_from_python.hpp"

#include <vector>

namespace mm::py_api {

namespace py = pybind11;

namespace {

// ancestors: the dicts and lists from the top down to value's container. A
// container that is its own ancestor (d["x"] = d) would recurse for ever and
// kill the interpreter with a stack overflow (issue 31).
YAML::Node convert(const py::handle& value, const std::string& path, std::vector<PyObject*>& ancestors);

// convert() of a dict or list, with it on the ancestors' stack.
template <class F>
YAML::Node container(const py::handle& value, const std::string& path, std::vector<PyObject*>& ancestors, F&& body) {
  for (PyObject* a : ancestors)
    if (a == value.ptr())
      throw py::value_error((path.empty() ? std::string("the spec") : path) +
                            ": a dict or list that contains itself (a cycle)");
  ancestors.push_back(value.ptr());
  YAML::Node node = body();
  ancestors.pop_back();
  return node;
}

YAML::Node convert(const py::handle& value, const std::string& path, std::vector<PyObject*>& ancestors) {
  if (value.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::dict>(value)) return container(value, path, ancestors, [&] {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& [k, v] : py::reinterpret_borrow<py::dict>(value)) {
      if (!py::isinstance<py::str>(k))
        throw py::type_error(path + ": keys must be strings, got " + py::repr(k).cast<std::string>());
      const auto key = k.cast<std::string>();
      map[key] = convert(v, path.empty() ? key : path + "." + key, ancestors);
    }
    return map;
  });
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value))
    return container(value, path, ancestors, [&] {
      YAML::Node seq(YAML::NodeType::Sequence);
      std::size_t i = 0;
      for (const auto& v : value) seq.push_back(convert(v, path + "[" + std::to_string(i++) + "]", ancestors));
      return seq;
    });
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

}  // namespace

YAML::Node yaml_from_python(const py::handle& value, const std::string& path) {
  std::vector<PyObject*> ancestors;
  return convert(value, path, ancestors);
}

}  // namespace mm::py_api
