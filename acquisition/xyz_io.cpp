// XYZ / ASC / CSV / TXT point files: one point per line, columns separated by blanks, commas
// or semicolons, optional header line, '#' and '//' comments (rules in scan_io.h).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>

#include "acquisition/scan_io_internal.h"
#include "common/atomic_file.h"
#include "common/file_read.h"
#include "common/text_parse.h"

namespace cadinspect::scan_io_internal {
namespace {

bool IsComment(std::string_view line) { return line[0] == '#' || line.substr(0, 2) == "//"; }

std::string_view StripComment(std::string_view line) {
  return Trim(line.substr(line[0] == '#' ? 1 : 2));
}

// Splits a line on the delimiter (' ' means runs of blanks), trimming each token.
std::vector<std::string_view> SplitColumns(std::string_view line, char delimiter) {
  std::vector<std::string_view> tokens;
  if (delimiter == ' ') {
    size_t p = 0;
    for (std::string_view t = NextToken(line, &p); !t.empty(); t = NextToken(line, &p)) tokens.push_back(t);
    return tokens;
  }
  size_t begin = 0;
  while (true) {
    const size_t end = line.find(delimiter, begin);
    tokens.push_back(Trim(line.substr(begin, end == std::string_view::npos ? std::string_view::npos : end - begin)));
    if (end == std::string_view::npos) break;
    begin = end + 1;
  }
  return tokens;
}

bool AllNames(const std::vector<std::string_view>& tokens) {
  return std::all_of(tokens.begin(), tokens.end(), [](std::string_view t) {
    double v;
    return !t.empty() && !ParseDoubleToken(t, &v);
  });
}

// Column names of a header-less file (scan_io.h).
std::vector<std::string> DefaultNames(size_t columns) {
  std::vector<std::string> names = {"x", "y", "z"};
  if (columns == 4) names.push_back("intensity");
  if (columns >= 6) names.insert(names.end(), {"nx", "ny", "nz"});
  if (columns == 7) names.push_back("intensity");
  while (names.size() < columns) names.push_back("column_" + std::to_string(names.size() + 1));
  return names;
}

inline bool AtEol(std::string_view file, size_t pos) {
  return pos >= file.size() || file[pos] == '\n' || file[pos] == '\r';
}

// Start of the line after the one containing pos (lines end at '\n'), or end.
inline size_t NextLineStart(std::string_view file, size_t pos, size_t end) {
  const void* nl = std::memchr(file.data() + pos, '\n', end - pos);
  return nl ? static_cast<size_t>(static_cast<const char*>(nl) - file.data()) + 1 : end;
}

// Position of the first character of a data line starting at pos, or npos for a blank or
// comment line.
inline size_t DataStart(std::string_view file, size_t pos) {
  SkipBlanks(file, &pos);
  if (AtEol(file, pos) || file[pos] == '#' || (file[pos] == '/' && pos + 1 < file.size() && file[pos + 1] == '/')) {
    return std::string_view::npos;
  }
  return pos;
}

size_t CountDataLines(std::string_view file, size_t begin, size_t end) {
  size_t n = 0;
  for (size_t pos = begin; pos < end; pos = NextLineStart(file, pos, end)) {
    if (DataStart(file, pos) != std::string_view::npos) ++n;
  }
  return n;
}

struct XyzLayout {
  size_t columns;
  char delimiter;  // ' ' for runs of blanks
  const std::vector<std::string>& names;
};

struct ChunkError {
  size_t offset = 0;
  std::string message;  // empty: no error
};

// Parses the data lines of [begin, end) into points first_index, first_index + 1, ...
void ParseChunk(std::string_view file, size_t begin, size_t end, size_t first_index, const XyzLayout& layout,
                const std::vector<ScanBuilder::Target>& targets, ChunkError* error) {
  auto fail = [&](size_t at, std::string message) {
    error->offset = at;
    error->message = std::move(message);
  };
  size_t n = first_index;
  const size_t columns = layout.columns;
  for (size_t line = begin; line < end; line = NextLineStart(file, line, end)) {
    size_t pos = DataStart(file, line);
    if (pos == std::string_view::npos) continue;
    for (size_t c = 0; c < columns; ++c) {
      if (c > 0) {
        const size_t before = pos;
        SkipBlanks(file, &pos);
        if (AtEol(file, pos)) {
          return fail(pos, "expected " + std::to_string(columns) + " values, found " + std::to_string(c));
        }
        if (layout.delimiter != ' ') {
          if (file[pos] != layout.delimiter) {
            return fail(pos, std::string("expected '") + layout.delimiter + "' before column " + std::to_string(c + 1) +
                                 ", found " + DescribeTokenAt(file, pos));
          }
          ++pos;
          SkipBlanks(file, &pos);
        } else if (pos == before) {  // a number ran into something that is not a blank
          return fail(pos, "column " + std::to_string(c) + ": malformed number ending in " + DescribeTokenAt(file, pos));
        }
      }
      double value = 0.0;
      if (!ParseDouble(file, &pos, &value)) {
        return fail(pos, "column " + std::to_string(c + 1) + " (" + layout.names[c] + "): expected a number, found " +
                             DescribeTokenAt(file, pos));
      }
      const ScanBuilder::Target& t = targets[c];
      if (t.out) t.out[n * t.stride] = value * t.scale;
    }
    SkipBlanks(file, &pos);
    if (pos < file.size() && file[pos] == '\r') ++pos;
    if (pos < file.size() && file[pos] != '\n') {
      return fail(pos, file[pos - 1] == '\r' ? std::string("a carriage return inside a line (mixed line endings)")
                                              : "expected " + std::to_string(columns) + " values, found more: " +
                                                    DescribeTokenAt(file, pos));
    }
    ++n;
  }
}

}  // namespace

Status ReadXyz(const std::string& path, std::string_view file, const ScanReadOptions& options,
               Scan* scan, ScanReadInfo* info) {
  // A binary file under a text extension (an STL renamed .xyz) fails here, not on line 1000.
  if (const size_t at = FindBinaryByte(file); at != std::string_view::npos) {
    return ErrorAtByte(path, at, "binary data in a text point file (XYZ/ASC/CSV expected)");
  }
  // Lines end at '\n' (a '\r' before it is ignored); a file of lone-CR lines is converted.
  std::string lf_copy;
  if (std::memchr(file.data(), '\n', file.size()) == nullptr && std::memchr(file.data(), '\r', file.size())) {
    lf_copy.assign(file);
    std::replace(lf_copy.begin(), lf_copy.end(), '\r', '\n');
    file = lf_copy;
  }
  size_t pos = 0;
  std::string_view comment;  // last comment line before the data: a possible header
  std::string_view first;
  size_t first_start = 0;
  while (pos < file.size()) {
    first_start = pos;
    first = Trim(NextLine(file, &pos));
    if (first.empty()) continue;
    if (!IsComment(first)) break;
    comment = StripComment(first);
    first = {};
  }
  if (first.empty()) return ErrorAtLine(path, file, file.size(), "no points (only blank or comment lines)");
  const char delimiter = first.find(';') != std::string_view::npos ? ';'
                         : first.find(',') != std::string_view::npos ? ','
                                                                     : ' ';
  std::vector<std::string_view> header;
  size_t header_start = first_start;
  size_t data_start = first_start;
  if (AllNames(SplitColumns(first, delimiter))) {
    header = SplitColumns(first, delimiter);
    data_start = pos;
    first = {};
    while (pos < file.size() && first.empty()) {  // the first data line after the header
      data_start = pos;
      first = Trim(NextLine(file, &pos));
      if (!first.empty() && IsComment(first)) first = {};
    }
    if (first.empty()) return ErrorAtLine(path, file, file.size(), "no points after the header line");
  } else if (!comment.empty() && AllNames(SplitColumns(comment, delimiter)) &&
             SplitColumns(comment, delimiter).size() == SplitColumns(first, delimiter).size()) {
    header = SplitColumns(comment, delimiter);
  }
  const size_t columns = SplitColumns(first, delimiter).size();
  if (columns < 3) {
    return ErrorAtLine(path, file, data_start, "expected at least 3 columns (x y z), found " + std::to_string(columns));
  }
  if (!header.empty() && header.size() != columns) {
    return ErrorAtLine(path, file, header_start, "header names " + std::to_string(header.size()) +
                                                     " columns but the first data line has " + std::to_string(columns));
  }
  std::vector<std::string> names = DefaultNames(columns);
  if (!header.empty()) names.assign(header.begin(), header.end());
  if (const int repeated = RepeatedField(names); repeated >= 0) {
    return ErrorAtLine(path, file, header_start, "header: " + RepeatedFieldMessage(names, repeated));
  }

  const XyzLayout layout{columns, delimiter, names};
  // Two passes over chunks of lines in parallel: count the data lines of each chunk, then parse
  // each chunk into its slice of the arrays.
  const std::vector<size_t> bounds = SplitAtLineStarts(file, data_start, file.size(), 64);
  const size_t chunks = bounds.size() - 1;
  std::vector<size_t> first_index(chunks + 1, 0);
  tbb::parallel_for(size_t{0}, chunks, [&](size_t k) {
    first_index[k + 1] = CountDataLines(file, bounds[k], bounds[k + 1]);
  });
  for (size_t k = 0; k < chunks; ++k) first_index[k + 1] += first_index[k];
  ScanBuilder builder(scan, first_index[chunks], MillimetresPer(options.units), options.keep_extra_properties);
  std::vector<ScanBuilder::Target> targets;
  for (const std::string& name : names) targets.push_back(builder.Add(name));
  if (!builder.HasXyz()) return ErrorAtLine(path, file, header_start, "the header names no x, y, z columns");
  std::vector<ChunkError> errors(chunks);
  tbb::parallel_for(size_t{0}, chunks, [&](size_t k) {
    ParseChunk(file, bounds[k], bounds[k + 1], first_index[k], layout, targets, &errors[k]);
  });
  for (const ChunkError& e : errors) {  // the first error in file order
    if (!e.message.empty()) return ErrorAtLine(path, file, e.offset, e.message);
  }
  info->format = "xyz";
  builder.Finish(path, 0, 0, info);
  return Status::Ok();
}

Status WriteXyz(const std::string& path, const Scan& scan) {
  const auto columns = ScanWriteColumns(scan, false);
  const bool csv = LowerExtension(path) == "csv";
  const char sep = csv ? ',' : ' ';
  AtomicFile out(path);
  if (!out.is_open()) return Status::InvalidInput(path + ": cannot create file");
  if (csv || columns.size() > 3) {
    std::string header;
    for (const WriteColumn& c : columns) header += (header.empty() ? "" : std::string(1, sep)) + c.name;
    out.stream() << header << "\n";
  }
  WriteTextRecords(out.stream(), columns, scan.size(), sep);
  return out.Commit();
}

}  // namespace cadinspect::scan_io_internal
