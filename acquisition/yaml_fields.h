#pragma once
// YAML reading plumbing shared by the acquisition spec files (sensor.yaml, defects.yaml):
// allowed ranges described in messages, typed scalar/list reads and unknown-key checks, every
// error naming the source file, the line and the key. yaml-cpp stays out of this header.

#include <limits>
#include <string>
#include <vector>

#include "common/status.h"

namespace YAML {
class Node;
}

namespace cadinspect::yaml_fields {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// An interval of allowed values; open or closed at each end, hi = kInf for "> lo" / ">= lo".
struct Range {
  double lo, hi;
  bool lo_open, hi_open;
  bool Contains(double x) const;  // false for NaN/Inf
  std::string Describe() const;   // "in (0, 120]", "> 0", ">= 0"
};

// "field = value, must be <range>".
std::string FieldError(const std::string& field, double value, const Range& range);
// kInvalidInput "source: line N: what" (line of node when it has one).
Status Error(const std::string& source, const YAML::Node& node, const std::string& what);
// kInvalidInput for a YAML syntax error while loading text, or for a second document in it.
Status LoadText(const std::string& text, const std::string& source, YAML::Node* root);
// A number.
Status ReadDouble(const std::string& source, const std::string& key, const YAML::Node& node,
                  double* value);
// A number that must lie in range.
Status ReadDoubleIn(const std::string& source, const std::string& key, const YAML::Node& node,
                    const Range& range, double* value);
// A whole number in range.
Status ReadIntIn(const std::string& source, const std::string& key, const YAML::Node& node,
                 const Range& range, int* value);
// true / false.
Status ReadBool(const std::string& source, const std::string& key, const YAML::Node& node, bool* value);
// A list of exactly `size` numbers into out[0..size).
Status ReadVector(const std::string& source, const std::string& key, const YAML::Node& node,
                  int size, double* out);
// Every key of map is one of known (otherwise the message lists them) and appears once. where
// prefixes the key in the message ("views[2].").
Status CheckKeys(const std::string& source, const YAML::Node& map, const std::string& where,
                 const std::vector<std::string>& known);
}  // namespace cadinspect::yaml_fields
