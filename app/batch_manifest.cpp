#include "app/batch_manifest.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <set>

#include "acquisition/yaml_fields.h"
#include "common/file_read.h"

namespace cadinspect {
namespace {

namespace fs = std::filesystem;
const char* const kRequired[] = {"serial", "scan", "cad", "tolerances"};

std::string Resolve(const fs::path& base, const std::string& path) {
  if (path.empty()) return path;
  const fs::path p(path);
  return p.is_absolute() ? path : (base / p).lexically_normal().string();
}

// Splits one CSV line into fields (RFC 4180 quotes; no newline inside a quoted field).
bool SplitCsv(const std::string& line, std::vector<std::string>* fields) {
  fields->clear();
  std::string field;
  bool quoted = false, was_quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') field += '"', ++i;
      else if (c == '"') quoted = false;
      else field += c;
    } else if (c == '"' && field.empty() && !was_quoted) {
      quoted = was_quoted = true;
    } else if (c == ',') {
      fields->push_back(field);
      field.clear();
      was_quoted = false;
    } else if (c != '\r') {
      field += c;
    }
  }
  fields->push_back(field);
  return !quoted;
}

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// Checks one row's fields and appends it (or its problem).
void AddRow(const std::string& path, const fs::path& base, int line, int index,
            const std::map<std::string, std::string>& fields, std::set<std::string>* serials,
            std::map<std::string, int>* serial_lines, std::vector<ManifestRow>* rows,
            std::vector<ManifestProblem>* problems) {
  auto get = [&](const char* key) {
    const auto it = fields.find(key);
    return it == fields.end() ? std::string() : Trim(it->second);
  };
  std::string missing;
  for (const char* key : kRequired) {
    if (get(key).empty()) missing += std::string(missing.empty() ? "" : ", ") + key;
  }
  const std::string where = path + ": line " + std::to_string(line) + ": ";
  if (!missing.empty()) return problems->push_back({line, index, where + "missing " + missing});
  ManifestRow row{line, index, get("serial"), Resolve(base, get("scan")), Resolve(base, get("cad")),
                  Resolve(base, get("tolerances")), Resolve(base, get("setup"))};
  if (!IsUsableSerial(row.serial)) {
    return problems->push_back({line, index, where + "serial '" + row.serial + "' cannot name a result folder"});
  }
  if (!serials->insert(row.serial).second) {
    return problems->push_back({line, index, where + "serial '" + row.serial + "' is already on line " +
                                                 std::to_string((*serial_lines)[row.serial])});
  }
  (*serial_lines)[row.serial] = line;
  rows->push_back(std::move(row));
}

Status ReadCsvManifest(const std::string& path, const std::string& text, std::vector<ManifestRow>* rows,
                       std::vector<ManifestProblem>* problems) {
  const fs::path base = fs::path(path).parent_path();
  std::vector<std::string> header, fields;
  std::set<std::string> serials;
  std::map<std::string, int> serial_lines;
  int line = 0, index = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    const std::string raw = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (Trim(raw).empty() || Trim(raw)[0] == '#') continue;
    const bool balanced = SplitCsv(raw, &fields);
    if (header.empty()) {
      for (std::string& f : fields) header.push_back(Trim(f));
      std::string missing;
      for (const char* key : kRequired) {
        if (std::find(header.begin(), header.end(), key) == header.end()) missing += std::string(missing.empty() ? "" : ", ") + key;
      }
      for (const std::string& h : header) {
        if (h != "setup" && std::find(std::begin(kRequired), std::end(kRequired), h) == std::end(kRequired)) {
          return Status::InvalidInput(path + ": line " + std::to_string(line) + ": unknown column '" + h +
                                      "' (columns: serial, scan, cad, tolerances, setup)");
        }
      }
      if (!missing.empty()) {
        return Status::InvalidInput(path + ": line " + std::to_string(line) + ": the header lacks " + missing +
                                    " (columns: serial, scan, cad, tolerances, setup)");
      }
      continue;
    }
    const int row_index = index++;
    if (!balanced || fields.size() > header.size()) {
      problems->push_back({line, row_index, path + ": line " + std::to_string(line) + ": " +
                                                (balanced ? std::to_string(fields.size()) + " fields, the header has " +
                                                                std::to_string(header.size())
                                                          : std::string("unterminated quote"))});
      continue;
    }
    std::map<std::string, std::string> named;
    for (size_t i = 0; i < fields.size(); ++i) named[header[i]] = fields[i];
    AddRow(path, base, line, row_index, named, &serials, &serial_lines, rows, problems);
  }
  if (header.empty()) return Status::InvalidInput(path + ": no header line (serial,scan,cad,tolerances[,setup])");
  return Status::Ok();
}

Status ReadYamlManifest(const std::string& path, const std::string& text, std::vector<ManifestRow>* rows,
                        std::vector<ManifestProblem>* problems) {
  YAML::Node root;
  if (Status s = yaml_fields::LoadText(text, path, &root); !s.ok()) return s;
  const YAML::Node parts = root.IsMap() ? root["parts"] : YAML::Node();
  if (!parts || !parts.IsSequence()) return Status::InvalidInput(path + ": expected a map with a list 'parts:'");
  const fs::path base = fs::path(path).parent_path();
  std::set<std::string> serials;
  std::map<std::string, int> serial_lines;
  for (size_t i = 0; i < parts.size(); ++i) {
    const YAML::Node p = parts[i];
    const int line = p.Mark().line + 1, index = static_cast<int>(i);
    if (!p.IsMap()) {
      problems->push_back({line, index, path + ": line " + std::to_string(line) + ": a part must be a map"});
      continue;
    }
    std::map<std::string, std::string> named;
    std::string unknown;
    for (const auto& kv : p) {
      const std::string key = kv.first.as<std::string>();
      if (key != "setup" && std::find(std::begin(kRequired), std::end(kRequired), key) == std::end(kRequired)) {
        unknown = key;
      } else if (kv.second.IsScalar()) {
        named[key] = kv.second.as<std::string>();
      }
    }
    if (!unknown.empty()) {
      problems->push_back({line, index, path + ": line " + std::to_string(line) + ": unknown key '" + unknown +
                                            "' (keys: serial, scan, cad, tolerances, setup)"});
      continue;
    }
    AddRow(path, base, line, index, named, &serials, &serial_lines, rows, problems);
  }
  return Status::Ok();
}

}  // namespace

bool IsUsableSerial(const std::string& serial) {
  if (serial.empty() || serial == "." || serial == "..") return false;
  for (char c : serial) {
    if (c == '/' || c == '\\' || static_cast<unsigned char>(c) < 0x20) return false;
  }
  return true;
}

Status ReadManifest(const std::string& path, std::vector<ManifestRow>* rows, std::vector<ManifestProblem>* problems) {
  rows->clear();
  problems->clear();
  std::string text;
  if (Status s = ReadFileBytes(path, &text); !s.ok()) return s;
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  try {
    if (ext == ".yaml" || ext == ".yml") return ReadYamlManifest(path, text, rows, problems);
  } catch (const YAML::Exception& e) {
    return Status::InvalidInput(path + ": " + e.what());
  }
  return ReadCsvManifest(path, text, rows, problems);
}

Status LoadScanSetup(const std::string& path, ScanSetup* setup) {
  std::string text;
  if (Status s = ReadFileBytes(path, &text); !s.ok()) return s;
  YAML::Node root;
  if (Status s = yaml_fields::LoadText(text, path, &root); !s.ok()) return s;
  if (!root.IsMap()) return Status::InvalidInput(path + ": a scan setup is a map (units, cad_units, aligned, seed)");
  if (Status s = yaml_fields::CheckKeys(path, root, "", {"units", "cad_units", "aligned", "seed"}); !s.ok()) return s;
  ScanSetup out;
  try {
    for (const auto& [key, unit] : {std::pair{"units", &out.scan_units}, std::pair{"cad_units", &out.cad_units}}) {
      if (const YAML::Node n = root[key]) {
        if (!n.IsScalar() || !FromString(n.as<std::string>(), unit)) {
          return yaml_fields::Error(path, n, std::string(key) + " must be mm, cm, m or in");
        }
      }
    }
    if (const YAML::Node n = root["aligned"]) {
      if (Status s = yaml_fields::ReadBool(path, "aligned", n, &out.aligned); !s.ok()) return s;
    }
    if (const YAML::Node n = root["seed"]) {
      unsigned long long seed = 0;
      if (!n.IsScalar() || !YAML::convert<unsigned long long>::decode(n, seed)) {
        return yaml_fields::Error(path, n, "seed must be a whole number >= 0");
      }
      out.seed = seed;
    }
  } catch (const YAML::Exception& e) {
    return Status::InvalidInput(path + ": " + e.what());
  }
  *setup = out;
  return Status::Ok();
}

}  // namespace cadinspect
