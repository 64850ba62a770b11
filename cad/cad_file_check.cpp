#include "cad/cad_file_check.h"

#include <algorithm>
#include <charconv>
#include <cstdint>

#include "common/text_parse.h"

namespace cadinspect {
namespace {

// ----- IGES ----------------------------------------------------------------------------------

constexpr size_t kIgesSectionColumn = 72;  // column 73, 0-based
constexpr char kIgesSections[] = "SGDPT";

// A right-justified integer (blank: 0); false when the text holds anything else.
bool IgesInteger(std::string_view text, int64_t* value) {
  text = Trim(text);
  if (text.empty()) {
    *value = 0;
    return true;
  }
  if (text[0] == '+') text.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return ec == std::errc() && ptr == text.data() + text.size();
}

// Field `field` (0-based) of the eight-column fields of a record.
bool IgesField(std::string_view record, size_t field, int64_t* value) {
  return IgesInteger(record.substr(std::min(record.size(), 8 * field), 8), value);
}

struct IgesRecord {
  std::string_view text;
  size_t line;  // 1-based
};

std::string LineText(size_t line) { return "line " + std::to_string(line); }

}  // namespace

Status CheckIgesStructure(const std::string& path, std::string_view text, std::vector<std::string>* warnings) {
  std::vector<IgesRecord> records[5];  // by section, in file order
  size_t pos = 0, line = 0;
  int section = 0;
  size_t terminate_line = 0;
  bool first = true;
  auto fail = [&](size_t at_line, const std::string& what) {
    return Status::InvalidInput(path + ": " + LineText(at_line) + ": " + what);
  };
  while (pos < text.size()) {
    const std::string_view record = NextLine(text, &pos);
    ++line;
    if (Trim(record).empty()) continue;
    const char letter = record.size() > kIgesSectionColumn ? record[kIgesSectionColumn] : ' ';
    const char* found = std::find(kIgesSections, kIgesSections + 5, letter);
    if (first) {
      // Only the fixed 80-column form is checked (compressed or binary IGES: OpenCASCADE decides).
      if (letter != 'S' && letter != 'G') return Status::Ok();
      first = false;
    }
    if (terminate_line > 0) {
      return fail(line, "data after the Terminate (T) record of " + LineText(terminate_line) +
                            " (two files joined, or a corrupt end)");
    }
    if (record.size() <= kIgesSectionColumn && pos >= text.size()) {
      return fail(line, "the file ends inside a record (" + std::to_string(record.size()) +
                            " of its 80 columns) without a Terminate (T) record: it is truncated");
    }
    if (found == kIgesSections + 5) {
      return fail(line, "column 73 holds " + DescribeTokenAt(record, kIgesSectionColumn < record.size() ? kIgesSectionColumn : record.size()) +
                            ", not an IGES section letter (S, G, D, P or T): a corrupt or non-80-column record");
    }
    const int s = static_cast<int>(found - kIgesSections);
    if (s < section) {
      return fail(line, std::string("a ") + letter + " record after the " + kIgesSections[section] +
                            " section (IGES sections come in the order S, G, D, P, T)");
    }
    section = s;
    if (letter == 'T') terminate_line = line;
    records[s].push_back({record, line});
  }
  if (first) return Status::Ok();
  if (terminate_line == 0) {
    return fail(line, std::string("the file ends inside the ") + kIgesSections[section] +
                          " section without a Terminate (T) record: it is truncated");
  }
  const std::vector<IgesRecord>& d = records[2];
  const int64_t p_count = static_cast<int64_t>(records[3].size());
  if (d.size() % 2 != 0) {
    return fail(d.back().line,
                "the directory-entry (D) section has " + std::to_string(d.size()) +
                    " records; every entity takes two (a record is missing)");
  }
  for (size_t k = 0; k + 1 < d.size(); k += 2) {
    int64_t type = 0, pointer = 0, lines = 0;
    const bool ok = IgesField(d[k].text, 0, &type) && IgesField(d[k].text, 1, &pointer) &&
                    IgesField(d[k + 1].text, 3, &lines);
    const size_t at = d[k].line;
    if (!ok) {
      return fail(at, "directory entry " + std::to_string(k + 1) +
                          ": its entity type, parameter pointer or parameter line count is not an integer");
    }
    if (pointer < 1 || lines < 1 || pointer > p_count || lines > p_count - pointer + 1) {
      return fail(at, "directory entry " + std::to_string(k + 1) + " (entity type " + std::to_string(type) +
                          ") has its parameters at P records " + std::to_string(pointer) + ".." +
                          std::to_string(pointer + lines - 1) + ", but the P section has " +
                          std::to_string(p_count) + " records (truncated or corrupt)");
    }
  }
  // The Terminate record counts the records of each section (S, G, D, P in columns 1-32).
  const std::string_view t = records[4].front().text;
  for (int s = 0; s < 4; ++s) {
    int64_t declared = 0;
    const std::string_view field = t.substr(std::min(t.size(), size_t{8} * static_cast<size_t>(s)), 8);
    if (field.empty() || field[0] != kIgesSections[s] || !IgesInteger(field.substr(1), &declared) ||
        declared != static_cast<int64_t>(records[s].size())) {
      warnings->push_back(LineText(terminate_line) + ": the Terminate record does not count the " +
                          std::to_string(records[s].size()) + " " + kIgesSections[s] +
                          " records present (a damaged or hand-edited file)");
      break;
    }
  }
  return Status::Ok();
}

// ----- STEP ----------------------------------------------------------------------------------

namespace {

constexpr std::string_view kStepStart = "ISO-10303-21;";
constexpr std::string_view kStepEnd = "END-ISO-10303-21;";

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

struct Reference {
  uint64_t id;
  size_t offset;
};

}  // namespace

Status CheckStepStructure(const std::string& path, std::string_view text, std::vector<std::string>* warnings) {
  auto fail = [&](size_t offset, const std::string& what) { return ErrorAtLine(path, text, offset, what); };
  size_t pos = 0;
  SkipWhitespace(text, &pos);
  if (text.substr(pos, kStepStart.size()) != kStepStart) {
    return fail(pos, "a STEP file starts with 'ISO-10303-21;', this one with " + DescribeTokenAt(text, pos));
  }
  std::vector<Reference> defined, used;
  size_t statement_start = pos + kStepStart.size();  // first byte of the current statement
  bool in_data = false, ended = false;
  bool statement_empty = true;  // nothing but blanks and comments since the last ';'
  size_t end_offset = 0;
  for (size_t i = statement_start; i < text.size(); ++i) {
    const char c = text[i];
    if (IsSpace(c)) continue;
    if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      const size_t close = text.find("*/", i + 2);
      if (close == std::string_view::npos) return fail(i, "a comment opened here is never closed: the file is truncated");
      i = close + 1;
      continue;
    }
    const bool first_token = statement_empty;
    if (first_token) statement_start = i;
    statement_empty = false;
    if (c == '\'') {  // a string; '' is a quote inside it
      const size_t open = i;
      for (++i; i < text.size(); ++i) {
        if (text[i] == '\'') {
          if (i + 1 < text.size() && text[i + 1] == '\'') ++i;
          else break;
        }
      }
      if (i >= text.size()) return fail(open, "a string opened here is never closed: the file is truncated");
    } else if (c == '#' && i + 1 < text.size() && IsDigit(text[i + 1])) {
      size_t j = i + 1;
      uint64_t id = 0;
      const auto [ptr, ec] = std::from_chars(text.data() + j, text.data() + text.size(), id);
      if (ec != std::errc()) return fail(i, "instance name " + DescribeTokenAt(text, i) + " is out of range");
      j = static_cast<size_t>(ptr - text.data());
      size_t k = j;
      SkipWhitespace(text, &k);
      const bool definition = in_data && first_token && k < text.size() && text[k] == '=';
      (definition ? defined : used).push_back({id, i});
      i = j - 1;
    } else if (c == ';') {
      const std::string_view statement = Trim(text.substr(statement_start, i + 1 - statement_start));
      if (statement == "DATA;" || StartsWith(statement, "DATA(") || StartsWith(statement, "DATA (")) in_data = true;
      else if (statement == "ENDSEC;") in_data = false;
      else if (statement == kStepEnd) {
        ended = true;
        end_offset = i + 1;
        break;
      }
      statement_empty = true;
    }
  }
  if (!ended) return fail(text.size(), "no 'END-ISO-10303-21;' at the end: the file is truncated");
  size_t after = end_offset;
  SkipWhitespace(text, &after);
  if (after < text.size()) {
    return fail(after, "data after 'END-ISO-10303-21;' (two files joined, or a corrupt end): " +
                           DescribeTokenAt(text, after));
  }
  auto by_id = [](const Reference& a, const Reference& b) { return a.id < b.id || (a.id == b.id && a.offset < b.offset); };
  std::sort(defined.begin(), defined.end(), by_id);
  for (size_t k = 1; k < defined.size(); ++k) {
    if (defined[k].id == defined[k - 1].id) {
      return fail(defined[k].offset, "instance #" + std::to_string(defined[k].id) + " is defined twice (first at line " +
                                         std::to_string(LineNumberAt(text, defined[k - 1].offset)) + ")");
    }
  }
  std::sort(used.begin(), used.end(), by_id);
  size_t missing = 0;
  std::string examples;
  for (size_t k = 0; k < used.size(); ++k) {
    if (k > 0 && used[k].id == used[k - 1].id) continue;
    const auto it = std::lower_bound(defined.begin(), defined.end(), Reference{used[k].id, 0}, by_id);
    if (it != defined.end() && it->id == used[k].id) continue;
    if (++missing <= 3) {
      examples += (examples.empty() ? "" : ", ") + std::string("#") + std::to_string(used[k].id) + " (line " +
                  std::to_string(LineNumberAt(text, used[k].offset)) + ")";
    }
  }
  if (missing > 0) {
    warnings->push_back(std::to_string(missing) + " referenced instance" + (missing > 1 ? "s are" : " is") +
                        " never defined, e.g. " + examples +
                        ": the entities that use them are dropped (a damaged file)");
  }
  return Status::Ok();
}

}  // namespace cadinspect
