#include "common/json_text.h"

#include <nlohmann/json.hpp>

#include "common/logging.h"

namespace cadinspect {
namespace {

// nlohmann's type_error 316: "invalid UTF-8 byte at index N".
constexpr int kInvalidUtf8 = 316;

template <class J>
std::string Dump(const J& j, int indent, bool* replaced) {
  try {
    return j.dump(indent);
  } catch (const nlohmann::json::type_error& e) {
    if (e.id != kInvalidUtf8) throw;
  }
  if (replaced) *replaced = true;
  else CI_LOG(kWarning) << "text that is not UTF-8 (from an input file or a file name) written with U+FFFD in place of its invalid bytes";
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace

std::string DumpJson(const nlohmann::json& j, int indent, bool* replaced) { return Dump(j, indent, replaced); }
std::string DumpJson(const nlohmann::ordered_json& j, int indent, bool* replaced) { return Dump(j, indent, replaced); }

}  // namespace cadinspect
