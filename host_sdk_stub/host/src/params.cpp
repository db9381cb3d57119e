#include "faceover/host/params.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <sstream>

#include "faceover/support/error.h"

namespace faceover::host {
namespace {

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(15);
  os << v;
  return os.str();
}

std::string range_text(const ParamSpec& p) {
  if (p.type == VSP_PARAM_STRING) return "any text";
  if (p.type == VSP_PARAM_BOOL) return "true|false";
  return "[" + number_text(p.min_value) + ", " + number_text(p.max_value) + "]";
}

std::string default_text(const ParamSpec& p) {
  switch (p.type) {
    case VSP_PARAM_BOOL: return p.default_value != 0 ? "true" : "false";
    case VSP_PARAM_STRING: return "\"" + p.default_string + "\"";
    default: return number_text(p.default_value);
  }
}

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

}  // namespace

std::string param_type_name(uint32_t type) {
  switch (type) {
    case VSP_PARAM_BOOL: return "bool";
    case VSP_PARAM_INT: return "int";
    case VSP_PARAM_DOUBLE: return "double";
    case VSP_PARAM_STRING: return "string";
    default: return "unknown(" + std::to_string(type) + ")";
  }
}

VspParamValue ParamAssignment::to_vsp() const {
  VspParamValue v{};
  v.struct_size = sizeof(v);
  v.type = spec->type;
  v.i = i;
  v.d = d;
  v.s = spec->type == VSP_PARAM_STRING ? s.c_str() : nullptr;
  return v;
}

std::string ParamAssignment::value_text() const {
  switch (spec->type) {
    case VSP_PARAM_BOOL: return i != 0 ? "true" : "false";
    case VSP_PARAM_INT: return std::to_string(i);
    case VSP_PARAM_DOUBLE: return number_text(d);
    default: return s;
  }
}

ParamAssignment parse_param_value(const ParamSpec& spec, std::string_view text) {
  ParamAssignment a;
  a.spec = &spec;
  const std::string what = "parameter '" + spec.name + "' (" + param_type_name(spec.type) + ", " + range_text(spec) + ")";
  const char* first = text.data();
  const char* last = text.data() + text.size();
  switch (spec.type) {
    case VSP_PARAM_BOOL: {
      const std::string t = lower(text);
      if (t == "true" || t == "1" || t == "yes" || t == "on") {
        a.i = 1;
      } else if (t == "false" || t == "0" || t == "no" || t == "off") {
        a.i = 0;
      } else {
        throw Error(what + ": '" + std::string(text) + "' is not a bool (true/false/1/0/yes/no/on/off)");
      }
      if (static_cast<double>(a.i) < spec.min_value || static_cast<double>(a.i) > spec.max_value) {
        throw Error(what + ": " + a.value_text() + " is outside the range [" + number_text(spec.min_value) + ", " +
                    number_text(spec.max_value) + "]");
      }
      a.d = static_cast<double>(a.i);
      return a;
    }
    case VSP_PARAM_INT: {
      const auto [ptr, ec] = std::from_chars(first, last, a.i);
      if (text.empty() || ec != std::errc() || ptr != last) {
        throw Error(what + ": '" + std::string(text) + "' is not an integer");
      }
      if (static_cast<double>(a.i) < spec.min_value || static_cast<double>(a.i) > spec.max_value) {
        throw Error(what + ": " + std::string(text) + " is outside the range " + range_text(spec));
      }
      a.d = static_cast<double>(a.i);
      return a;
    }
    case VSP_PARAM_DOUBLE: {
      const auto [ptr, ec] = std::from_chars(first, last, a.d);
      if (text.empty() || ec != std::errc() || ptr != last || !std::isfinite(a.d)) {
        throw Error(what + ": '" + std::string(text) + "' is not a finite number");
      }
      if (a.d < spec.min_value || a.d > spec.max_value) {
        throw Error(what + ": " + std::string(text) + " is outside the range " + range_text(spec));
      }
      return a;
    }
    case VSP_PARAM_STRING:
      if (text.find('\0') != std::string_view::npos) throw Error(what + ": the value contains a NUL byte");
      a.s = std::string(text);
      return a;
    default:
      throw Error(what + ": the host cannot set a parameter of this type");
  }
}

ParamAssignment parse_param_assignment(const std::vector<ParamSpec>& params, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw Error("--param '" + std::string(assignment) + "': expected name=value");
  }
  const std::string name(assignment.substr(0, eq));
  const auto it = std::find_if(params.begin(), params.end(), [&](const ParamSpec& p) { return p.name == name; });
  if (it == params.end()) {
    std::string valid;
    for (const auto& p : params) valid += (valid.empty() ? "" : ", ") + p.name;
    throw Error("--param '" + std::string(assignment) + "': unknown parameter '" + name + "'; valid names: " +
                (valid.empty() ? "(the plugin has no parameters)" : valid));
  }
  try {
    return parse_param_value(*it, assignment.substr(eq + 1));
  } catch (const Error& e) {
    throw Error("--param '" + std::string(assignment) + "': " + e.what());
  }
}

std::string format_param_table(const std::vector<ParamSpec>& params) {
  std::vector<std::array<std::string, 5>> rows;
  rows.push_back({"NAME", "TYPE", "RANGE", "DEFAULT", "HELP"});
  for (const auto& p : params) {
    std::string help = p.help;
    if ((p.flags & VSP_PARAM_FLAG_RESTART) != 0) help += " [restart]";
    rows.push_back({p.name, param_type_name(p.type), range_text(p), default_text(p), help});
  }
  std::array<size_t, 4> widths{};
  for (const auto& r : rows) {
    for (size_t c = 0; c < widths.size(); ++c) widths[c] = std::max(widths[c], r[c].size());
  }
  std::string out;
  for (const auto& r : rows) {
    for (size_t c = 0; c < widths.size(); ++c) {
      out += r[c];
      out.append(widths[c] - r[c].size() + 2, ' ');
    }
    out += r[4];
    out += '\n';
  }
  return out;
}

}  // namespace faceover::host
