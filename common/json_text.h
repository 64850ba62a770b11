#pragma once
// The JSON text of every file and output the program writes (result.json, pose.json,
// truth.json, `info --json`). Text taken from input files (CAD face names, tolerance names,
// scan column names, file names) may hold bytes that are not UTF-8, which JSON cannot carry:
// they are written as U+FFFD (the replacement character) and the caller is told, instead of
// the writer failing after the whole pipeline ran.

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace cadinspect {

// j.dump(indent) (indent < 0: one line). When a text in j is not valid UTF-8, its invalid bytes
// become U+FFFD and *replaced is set to true (it is left alone otherwise); with replaced ==
// nullptr a warning is logged instead.
std::string DumpJson(const nlohmann::json& j, int indent = -1, bool* replaced = nullptr);
std::string DumpJson(const nlohmann::ordered_json& j, int indent = -1, bool* replaced = nullptr);

}  // namespace cadinspect
