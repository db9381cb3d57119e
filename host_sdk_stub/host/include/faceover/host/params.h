// faceover/host/params.h — the operator's `--param name=value`, validated against
// the plugin's own parameter table before anything reaches set_param().
//
// Text forms: bool "true"/"false"/"1"/"0"/"yes"/"no"/"on"/"off"; int a decimal
// integer; double a decimal or exponent number (finite); string anything (UTF-8).
// Ranges are inclusive [min_value, max_value] for bool/int/double.
//
// Errors: faceover::Error naming the flag text, the parameter, its type and range;
// an unknown name lists every valid name. Pure functions, thread-safe.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <vsp/vsp_plugin.h>

#include "faceover/host/plugin_loader.h"

namespace faceover::host {

/// "bool", "int", "double", "string" (or "unknown(N)").
std::string param_type_name(uint32_t type);

/// A validated value, owning its string so the VspParamValue can point into it.
struct ParamAssignment {
  const ParamSpec* spec = nullptr;
  int64_t i = 0;
  double d = 0;
  std::string s;

  /// The ABI form; valid while this object lives and is not moved.
  [[nodiscard]] VspParamValue to_vsp() const;
  /// The value as the operator would type it.
  [[nodiscard]] std::string value_text() const;
};

/// Parses `text` as a value of `spec` and checks its range.
ParamAssignment parse_param_value(const ParamSpec& spec, std::string_view text);

/// Parses "name=value" against `params`.
ParamAssignment parse_param_assignment(const std::vector<ParamSpec>& params, std::string_view assignment);

/// The --list-params table: one row per parameter with name, type, range, default
/// and help, aligned in columns, ending with a newline.
std::string format_param_table(const std::vector<ParamSpec>& params);

}  // namespace faceover::host
