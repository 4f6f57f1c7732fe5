#include "tentacles_ros/params.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <vector>

#include "tentacles/planner_fields.hpp"

namespace tentacles_ros {

namespace {

std::string show(const XmlRpc::XmlRpcValue& value) {
  XmlRpc::XmlRpcValue copy = value;  // toXml is not const
  switch (copy.getType()) {
    case XmlRpc::XmlRpcValue::TypeString:
      return "\"" + static_cast<std::string>(copy) + "\"";
    case XmlRpc::XmlRpcValue::TypeInt:
      return std::to_string(static_cast<int>(copy));
    case XmlRpc::XmlRpcValue::TypeDouble:
      return number(static_cast<double>(copy));
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return static_cast<bool>(copy) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeArray:
      return "a list";
    case XmlRpc::XmlRpcValue::TypeStruct:
      return "a mapping";
    default:
      return "a value of another type";
  }
}

bool numeric(const XmlRpc::XmlRpcValue& value) {
  return value.getType() == XmlRpc::XmlRpcValue::TypeInt ||
         value.getType() == XmlRpc::XmlRpcValue::TypeDouble;
}

double as_double(XmlRpc::XmlRpcValue& value) {
  return value.getType() == XmlRpc::XmlRpcValue::TypeInt ? static_cast<double>(static_cast<int>(value))
                                                         : static_cast<double>(value);
}

}  // namespace

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::vector<tentacles::Vec2> parse_footprint(const std::string& text) {
  const auto bad = [&]() -> ParamError {
    return ParamError("~footprint = \"" + text +
                      "\": must be a list of [x, y] vertices, e.g. [[-0.45, -0.32], "
                      "[0.45, -0.32], [0.45, 0.32], [-0.45, 0.32]]");
  };
  std::string s;
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c))) s += c;
  if (s.size() < 4 || s.compare(0, 2, "[[") != 0 || s.compare(s.size() - 2, 2, "]]") != 0) throw bad();
  std::vector<tentacles::Vec2> points;
  std::size_t at = 1;  // at the '[' of a vertex
  while (at < s.size() - 1) {
    if (s[at] != '[') throw bad();
    const std::size_t close = s.find(']', at);
    const std::string pair = s.substr(at + 1, close - at - 1);
    const std::size_t comma = pair.find(',');
    if (comma == std::string::npos) throw bad();
    const std::string xs = pair.substr(0, comma), ys = pair.substr(comma + 1);
    char* end = nullptr;
    const double x = std::strtod(xs.c_str(), &end);
    if (xs.empty() || *end != '\0') throw bad();
    const double y = std::strtod(ys.c_str(), &end);
    if (ys.empty() || *end != '\0' || !std::isfinite(x) || !std::isfinite(y)) throw bad();
    points.push_back({x, y});
    at = close + 1;
    if (s[at] == ',') ++at;
  }
  return points;
}

ParamReader::ParamReader(const ros::NodeHandle& private_handle) : handle_(private_handle) {}

bool ParamReader::fetch(const std::string& name, XmlRpc::XmlRpcValue& value) {
  asked_.insert(name);
  return handle_.getParam(name, value);
}

bool ParamReader::raw(const std::string& name, XmlRpc::XmlRpcValue& value) {
  return fetch(name, value);
}

std::vector<std::vector<double>> ParamReader::rows(const std::string& name, std::size_t columns,
                                                   const std::string& row_shape) {
  std::vector<std::vector<double>> out;
  XmlRpc::XmlRpcValue list;
  if (!raw(name, list)) return out;
  if (list.getType() != XmlRpc::XmlRpcValue::TypeArray)
    fail(name, "= " + show(list) + ": must be a list of " + row_shape);
  for (int i = 0; i < list.size(); ++i) {
    XmlRpc::XmlRpcValue& row = list[i];
    const auto bad = [&] {
      throw ParamError("~" + name + "[" + std::to_string(i) + "] = " + show(row) + ": must be " + row_shape);
    };
    if (row.getType() != XmlRpc::XmlRpcValue::TypeArray || static_cast<std::size_t>(row.size()) != columns)
      bad();
    std::vector<double> values;
    for (int j = 0; j < row.size(); ++j) {
      if (!numeric(row[j])) bad();
      values.push_back(as_double(row[j]));
      if (!std::isfinite(values.back())) bad();
    }
    out.push_back(std::move(values));
  }
  return out;
}

void ParamReader::fail(const std::string& name, const std::string& what) const {
  throw ParamError("~" + name + " " + what);
}

double ParamReader::real(const std::string& name, double fallback) {
  XmlRpc::XmlRpcValue value;
  if (!fetch(name, value)) return fallback;
  if (!numeric(value)) fail(name, "= " + show(value) + ": must be a number");
  const double x = as_double(value);
  if (!std::isfinite(x)) fail(name, "= " + show(value) + ": must be a finite number");
  return x;
}

int ParamReader::integer(const std::string& name, int fallback) {
  XmlRpc::XmlRpcValue value;
  if (!fetch(name, value)) return fallback;
  if (value.getType() != XmlRpc::XmlRpcValue::TypeInt)
    fail(name, "= " + show(value) + ": must be an integer");
  return static_cast<int>(value);
}

bool ParamReader::boolean(const std::string& name, bool fallback) {
  XmlRpc::XmlRpcValue value;
  if (!fetch(name, value)) return fallback;
  if (value.getType() != XmlRpc::XmlRpcValue::TypeBoolean)
    fail(name, "= " + show(value) + ": must be true or false");
  return static_cast<bool>(value);
}

std::string ParamReader::text(const std::string& name, const std::string& fallback) {
  XmlRpc::XmlRpcValue value;
  if (!fetch(name, value)) return fallback;
  if (value.getType() != XmlRpc::XmlRpcValue::TypeString)
    fail(name, "= " + show(value) + ": must be a string");
  return static_cast<std::string>(value);
}

void ParamReader::renamed(const std::string& old_name, const std::string& new_name) const {
  if (handle_.hasParam(old_name))
    throw ParamError("~" + old_name + ": renamed ~" + new_name +
                     ", the library's name; ros/README.md lists them");
}

void ParamReader::check_no_others() const {
  std::vector<std::string> names;
  if (!handle_.getParamNames(names)) return;  // the master did not answer: nothing to check against
  const std::string prefix = handle_.getNamespace() + "/";
  for (const std::string& full : names) {
    if (full.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = full.substr(prefix.size());
    const std::string top = rest.substr(0, rest.find('/'));
    if (!top.empty() && !asked_.count(top))
      throw ParamError("~" + top + ": unknown parameter (misspelt?); ros/README.md lists them");
  }
}

tentacles::PlannerConfig read_planner_config(ParamReader& p) {
  namespace t = tentacles;
  t::PlannerConfig c;
  std::string method, heuristic;
  t::visit_planner_fields(c, [&](const char* name, auto& field) {
    using Field = std::decay_t<decltype(field)>;
    if constexpr (std::is_same_v<Field, t::Method>) {
      method = p.text(name, std::string(t::to_string(field)));
    } else if constexpr (std::is_same_v<Field, t::Heuristic>) {
      heuristic = p.text(name, std::string(t::to_string(field)));
    } else if constexpr (std::is_same_v<Field, bool>) {
      field = p.boolean(name, field);
    } else if constexpr (std::is_same_v<Field, int>) {
      field = p.integer(name, field);
    } else {
      static_assert(std::is_same_v<Field, double>);
      if (std::string_view(name) != "control_period") field = p.real(name, field);  // the node's
    }
  });
  const std::string check = p.text("check", "fast");
  try {
    c.method = t::parse_method(method);
  } catch (const t::InvalidArgument&) {
    throw ParamError("~method = \"" + method + "\": must be modified, classic or dwa");
  }
  try {
    c.heuristic = t::parse_heuristic(heuristic);
  } catch (const t::InvalidArgument&) {
    throw ParamError("~heuristic = \"" + heuristic + "\": must be euclidean or route");
  }
  if (check == "fast")
    c.check_mode = t::CheckMode::fast;
  else if (check == "reference")
    c.check_mode = t::CheckMode::reference;
  else
    throw ParamError("~check = \"" + check + "\": must be fast or reference");
  c.candidate_checks = t::CandidateChecks::all;  // the candidate markers show every verdict
  validated([&] { t::validate(c); });
  return c;
}

tentacles::Robot read_robot(ParamReader& p) {
  tentacles::Robot robot;
  const std::string name = p.text("robot", "norma");
  if (name == "norma")
    robot = tentacles::norma();
  else if (name == "point")
    robot = tentacles::point_robot();
  else
    throw ParamError("~robot = \"" + name + "\": must be norma or point");
  XmlRpc::XmlRpcValue list;
  if (p.raw("footprint", list) && list.getType() == XmlRpc::XmlRpcValue::TypeString) {
    robot.name = "custom";
    robot.footprint.vertices = parse_footprint(static_cast<std::string>(list));
  } else if (list.valid()) {
    if (list.getType() != XmlRpc::XmlRpcValue::TypeArray)
      p.fail("footprint", "= " + show(list) + ": must be a list of [x, y] vertices");
    robot.name = "custom";
    robot.footprint.vertices.clear();
    for (int i = 0; i < list.size(); ++i) {
      XmlRpc::XmlRpcValue& vertex = list[i];
      if (vertex.getType() != XmlRpc::XmlRpcValue::TypeArray || vertex.size() != 2 || !numeric(vertex[0]) ||
          !numeric(vertex[1]))
        throw ParamError("~footprint[" + std::to_string(i) + "] = " + show(vertex) +
                         ": must be [x, y], two numbers [m]");
      robot.footprint.vertices.push_back({as_double(vertex[0]), as_double(vertex[1])});
    }
  }
  robot.track_width = p.real("track_width", robot.track_width);
  robot.rotational_acceleration = p.real("rotational_acceleration", robot.rotational_acceleration);
  validated([&] { tentacles::validate(robot); });
  return robot;
}

tentacles::RobotModelParams read_model_params(ParamReader& p) {
  namespace t = tentacles;
  t::RobotModelParams m;
  const std::string kind = p.text("robot_model", std::string(t::to_string(m.kind)));
  p.renamed("latency", "command_latency");
  p.renamed("motor_lag", "motor_time_constant");
  p.renamed("wheel_accel", "wheel_acceleration_limit");
  p.renamed("wheel_noise", "wheel_speed_noise");
  m.command_latency = p.real("command_latency", m.command_latency);
  m.motor_time_constant = p.real("motor_time_constant", m.motor_time_constant);
  m.wheel_acceleration_limit = p.real("wheel_acceleration_limit", m.wheel_acceleration_limit);
  m.wheel_speed_noise = p.real("wheel_speed_noise", m.wheel_speed_noise);
  const int seed = p.integer("noise_seed", static_cast<int>(m.noise_seed));
  if (seed < 0) p.fail("noise_seed", "= " + std::to_string(seed) + ": must be >= 0");
  m.noise_seed = static_cast<std::uint64_t>(seed);
  try {
    m.kind = t::parse_robot_model(kind);
  } catch (const t::InvalidArgument&) {
    throw ParamError("~robot_model = \"" + kind + "\": must be thesis or realistic");
  }
  if (m.kind == t::RobotModelKind::thesis &&
      (m.command_latency != 0.0 || m.motor_time_constant != 0.0 || m.wheel_acceleration_limit != 0.0 ||
       m.wheel_speed_noise != 0.0))
    throw ParamError(
        "~robot_model = \"thesis\": command_latency, motor_time_constant, wheel_acceleration_limit and "
        "wheel_speed_noise are the realistic model's; set robot_model realistic or leave them 0");
  validated([&] { t::validate(m); });
  return m;
}

}  // namespace tentacles_ros
