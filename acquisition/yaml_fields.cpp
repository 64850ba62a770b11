#include "acquisition/yaml_fields.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>
#include <vector>

namespace cadinspect::yaml_fields {

bool Range::Contains(double x) const {
  if (!std::isfinite(x)) return false;
  return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
}

std::string Range::Describe() const {
  std::ostringstream s;
  if (hi == kInf) {
    s << (lo_open ? "> " : ">= ") << lo;
  } else {
    s << "in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  }
  return s.str();
}

std::string FieldError(const std::string& field, double value, const Range& range) {
  std::ostringstream s;
  s << field << " = " << value << ", must be " << range.Describe();
  return s.str();
}

Status Error(const std::string& source, const YAML::Node& node, const std::string& what) {
  std::ostringstream s;
  s << source;
  if (node.IsDefined() && node.Mark().line >= 0) s << ": line " << node.Mark().line + 1;
  s << ": " << what;
  return Status::InvalidInput(s.str());
}

namespace {

// Records where each document of a YAML stream starts (the mark of its root node) and nothing
// else. Used to count documents with a bound: yaml-cpp 0.7's LoadAll never returns on some
// malformed streams (a stray ',' parses as empty documents without end).
class DocumentRoots : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> roots;
  void OnDocumentStart(const YAML::Mark&) override { expect_root_ = true; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { Node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { Node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string&) override {
    Node(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Node(mark);
  }
  void OnMapEnd() override {}

 private:
  void Node(const YAML::Mark& mark) {
    if (expect_root_) roots.push_back(mark);
    expect_root_ = false;
  }
  bool expect_root_ = false;
};

}  // namespace

Status LoadText(const std::string& text, const std::string& source, YAML::Node* root) {
  try {
    // A spec file holds one document: YAML::Load alone would read the first and ignore the
    // rest, so the documents are counted first, at most two.
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentRoots documents;
    for (int i = 0; i < 2 && parser.HandleNextDocument(documents); ++i) {
    }
    if (documents.roots.size() > 1) {
      return Status::InvalidInput(source + ": line " + std::to_string(documents.roots[1].line + 1) +
                                  ": a second YAML document begins here ('---', or text that is not valid YAML): a spec file holds one");
    }
    *root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Status::InvalidInput(source + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return Status::Ok();
}

Status ReadDouble(const std::string& source, const std::string& key, const YAML::Node& node,
                  double* value) {
  if (!node.IsScalar()) return Error(source, node, key + " must be a number");
  try {
    *value = node.as<double>();
  } catch (const YAML::Exception&) {
    return Error(source, node, key + " = '" + node.Scalar() + "' is not a number");
  }
  return Status::Ok();
}

Status ReadDoubleIn(const std::string& source, const std::string& key, const YAML::Node& node,
                    const Range& range, double* value) {
  double v = 0.0;
  Status st = ReadDouble(source, key, node, &v);
  if (!st.ok()) return st;
  if (!range.Contains(v)) return Error(source, node, FieldError(key, v, range));
  *value = v;
  return Status::Ok();
}

Status ReadIntIn(const std::string& source, const std::string& key, const YAML::Node& node,
                 const Range& range, int* value) {
  double v = 0.0;
  Status st = ReadDouble(source, key, node, &v);
  if (!st.ok()) return st;
  if (v != std::floor(v) || !range.Contains(v)) {
    return Error(source, node, FieldError(key, v, range) + " (a whole number)");
  }
  *value = static_cast<int>(v);
  return Status::Ok();
}

Status ReadBool(const std::string& source, const std::string& key, const YAML::Node& node, bool* value) {
  if (!node.IsScalar() || (node.Scalar() != "true" && node.Scalar() != "false")) {
    return Error(source, node, key + " must be true or false");
  }
  *value = node.Scalar() == "true";
  return Status::Ok();
}

Status ReadVector(const std::string& source, const std::string& key, const YAML::Node& node,
                  int size, double* out) {
  if (!node.IsSequence() || static_cast<int>(node.size()) != size) {
    return Error(source, node, key + " must be a list of " + std::to_string(size) + " numbers");
  }
  for (int i = 0; i < size; ++i) {
    Status st = ReadDouble(source, key + "[" + std::to_string(i) + "]", node[i], &out[i]);
    if (!st.ok()) return st;
  }
  return Status::Ok();
}

Status CheckKeys(const std::string& source, const YAML::Node& map, const std::string& where,
                 const std::vector<std::string>& known) {
  std::vector<std::pair<std::string, int>> seen;  // key, line (0-based; -1 unknown)
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    // YAML maps have unique keys, but the parser keeps the first of two: the second would be ignored.
    for (const auto& [other, line] : seen) {
      if (other != key) continue;
      return Error(source, kv.first, "key '" + where + key + "' given twice" +
                                         (line >= 0 ? " (first on line " + std::to_string(line + 1) + ")" : std::string()));
    }
    seen.emplace_back(key, kv.first.Mark().line);
    bool found = false;
    for (const std::string& k : known) found = found || k == key;
    if (!found) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      return Error(source, kv.first, "unknown key '" + where + key + "'; known keys: " + list);
    }
  }
  return Status::Ok();
}

}  // namespace cadinspect::yaml_fields
