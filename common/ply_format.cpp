#include "common/ply_format.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>

#include "common/text_parse.h"

namespace cadinspect {
namespace {

struct TypeName {
  const char* name;
  ScalarType type;
};
constexpr TypeName kTypeNames[] = {
    {"char", ScalarType::kInt8},     {"uchar", ScalarType::kUint8},    {"short", ScalarType::kInt16},
    {"ushort", ScalarType::kUint16}, {"int", ScalarType::kInt32},      {"uint", ScalarType::kUint32},
    {"float", ScalarType::kFloat32}, {"double", ScalarType::kFloat64}, {"int8", ScalarType::kInt8},
    {"uint8", ScalarType::kUint8},   {"int16", ScalarType::kInt16},    {"uint16", ScalarType::kUint16},
    {"int32", ScalarType::kInt32},   {"uint32", ScalarType::kUint32},  {"float32", ScalarType::kFloat32},
    {"float64", ScalarType::kFloat64},
};

std::string Quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

// Data after the body the header describes: an edited count or inserted bytes, which would
// otherwise be read as garbage coordinates or ignored.
Status TrailingData(const std::string& path, std::string_view file, size_t end, const PlyHeader& header) {
  const std::string last = header.elements.empty() ? std::string("the header") : "element '" + header.elements.back().name + "'";
  const std::string what = std::to_string(file.size() - end) + " bytes of data follow " + last +
                           ", which the header's counts say is the end of the file (a wrong count, or bytes inserted)";
  return header.encoding == PlyEncoding::kAscii ? ErrorAtLine(path, file, end, what) : ErrorAtByte(path, end, what);
}

// A list length must be a non-negative integer.
bool ValidListLength(double n) { return n >= 0.0 && n == std::floor(n) && n < 4294967296.0; }

}  // namespace

const char* ToString(PlyEncoding encoding) {
  switch (encoding) {
    case PlyEncoding::kAscii: return "ascii";
    case PlyEncoding::kBinaryLittleEndian: return "binary_little_endian";
    case PlyEncoding::kBinaryBigEndian: return "binary_big_endian";
  }
  return "ascii";
}

bool FromString(const std::string& text, PlyEncoding* encoding) {
  for (PlyEncoding e : {PlyEncoding::kAscii, PlyEncoding::kBinaryLittleEndian, PlyEncoding::kBinaryBigEndian}) {
    if (text == ToString(e)) {
      *encoding = e;
      return true;
    }
  }
  return false;
}

const char* PlyFormatName(PlyEncoding encoding) {
  switch (encoding) {
    case PlyEncoding::kAscii: return "ply-ascii";
    case PlyEncoding::kBinaryLittleEndian: return "ply-binary-le";
    case PlyEncoding::kBinaryBigEndian: return "ply-binary-be";
  }
  return "ply-ascii";
}

const char* PlyTypeName(ScalarType type) {
  for (const TypeName& t : kTypeNames) {
    if (t.type == type) return t.name;
  }
  return "float";
}

bool PlyTypeFromName(std::string_view name, ScalarType* type) {
  for (const TypeName& t : kTypeNames) {
    if (name == t.name) {
      *type = t.type;
      return true;
    }
  }
  return false;
}

int PlyElement::FindProperty(std::string_view property_name) const {
  for (size_t i = 0; i < properties.size(); ++i) {
    if (properties[i].name == property_name) return static_cast<int>(i);
  }
  return -1;
}

size_t PlyElement::FixedStride() const {
  size_t stride = 0;
  for (const PlyProperty& p : properties) {
    if (p.is_list) return 0;
    stride += ScalarSize(p.type);
  }
  return stride;
}

size_t PlyElement::PropertyOffset(size_t p) const {
  size_t offset = 0;
  for (size_t i = 0; i < p; ++i) offset += ScalarSize(properties[i].type);
  return offset;
}

int PlyHeader::FindElement(std::string_view element_name) const {
  for (size_t i = 0; i < elements.size(); ++i) {
    if (elements[i].name == element_name) return static_cast<int>(i);
  }
  return -1;
}

int64_t PlyHeader::InfoInteger(std::string_view key) const {
  for (const auto* lines : {&obj_info, &comments}) {
    for (const std::string& line : *lines) {
      size_t pos = 0;
      if (NextToken(line, &pos) != key) continue;
      int64_t value = -1;
      if (ParseInt64Token(NextToken(line, &pos), &value)) return value;
    }
  }
  return -1;
}

Status ParsePlyHeader(const std::string& path, std::string_view file, PlyHeader* header) {
  *header = PlyHeader();
  size_t pos = 0;
  if (Trim(NextLine(file, &pos)) != "ply") {
    return ErrorAtByte(path, 0, "not a PLY file (it does not begin with the line 'ply')");
  }
  bool have_format = false;
  bool have_end = false;
  while (pos < file.size() && !have_end) {
    const size_t line_start = pos;
    const std::string_view line = NextLine(file, &pos);
    auto error = [&](const std::string& m) { return ErrorAtLine(path, file, line_start, m); };
    size_t p = 0;
    const std::string_view keyword = NextToken(line, &p);
    if (keyword == "format") {
      if (have_format) return error("a second 'format' line");
      PlyEncoding encoding;
      if (!FromString(std::string(NextToken(line, &p)), &encoding)) {
        return error("unknown PLY format " + Quoted(Trim(line)) +
                     " (expected ascii, binary_little_endian or binary_big_endian)");
      }
      header->encoding = encoding;
      have_format = true;
    } else if (keyword == "comment") {
      header->comments.emplace_back(Trim(line.substr(p)));
    } else if (keyword == "obj_info") {
      header->obj_info.emplace_back(Trim(line.substr(p)));
    } else if (keyword == "element") {
      PlyElement element;
      element.name = std::string(NextToken(line, &p));
      const std::string_view count = NextToken(line, &p);
      if (element.name.empty() || !ParseUint64Token(count, &element.count)) {
        return error("malformed element line " + Quoted(Trim(line)) + " (expected 'element NAME COUNT')");
      }
      element.header_line = LineNumberAt(file, line_start);
      if (const int first = header->FindElement(element.name); first >= 0) {
        return error("element '" + element.name + "' declared twice (first on line " +
                     std::to_string(header->elements[static_cast<size_t>(first)].header_line) + ")");
      }
      header->elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header->elements.empty()) return error("property before any element");
      PlyProperty property;
      std::string_view type = NextToken(line, &p);
      bool ok = true;
      if (type == "list") {
        property.is_list = true;
        ok = PlyTypeFromName(NextToken(line, &p), &property.count_type);
        type = NextToken(line, &p);
      }
      ok = ok && PlyTypeFromName(type, &property.type);
      property.name = std::string(NextToken(line, &p));
      if (!ok || property.name.empty() || (property.is_list && (property.count_type == ScalarType::kFloat32 ||
                                                                property.count_type == ScalarType::kFloat64))) {
        return error("malformed property line " + Quoted(Trim(line)));
      }
      if (header->elements.back().FindProperty(property.name) >= 0) {
        return error("property '" + property.name + "' of element '" + header->elements.back().name +
                     "' declared twice");
      }
      header->elements.back().properties.push_back(std::move(property));
    } else if (keyword == "end_header") {
      have_end = true;
    } else if (!keyword.empty()) {
      return error("unknown PLY header keyword " + Quoted(keyword));
    }
  }
  if (!have_end) return ErrorAtLine(path, file, file.size(), "PLY header has no 'end_header' line");
  if (!have_format) return ErrorAtLine(path, file, 0, "PLY header has no 'format' line");
  header->data_offset = pos;

  // The promised body must fit in what follows the header: checked before any allocation.
  const uint64_t available = file.size() - pos;
  uint64_t needed = 0;
  bool fixed = header->encoding != PlyEncoding::kAscii;  // needed is then the exact body size
  for (const PlyElement& e : header->elements) {
    fixed = fixed && e.FixedStride() > 0;
    uint64_t per_item = 0;
    for (const PlyProperty& p : e.properties) {
      per_item += header->encoding == PlyEncoding::kAscii ? 1 : ScalarSize(p.is_list ? p.count_type : p.type);
    }
    uint64_t bytes = 0;
    if (!CheckedMul(e.count, per_item, &bytes) || __builtin_add_overflow(needed, bytes, &needed) ||
        needed > available) {
      const std::string unit = header->encoding == PlyEncoding::kAscii ? " values" : " bytes";
      return Status::InvalidInput(
          path + ": line " + std::to_string(e.header_line) + ": element '" + e.name + "' declares " +
          std::to_string(e.count) + " items of at least " + std::to_string(per_item) + unit +
          " each, but only " + std::to_string(available) + " bytes follow the header (truncated or corrupt file)");
    }
  }
  if (fixed && needed != available) return TrailingData(path, file, pos + needed, *header);
  return Status::Ok();
}

std::string FormatPlyHeader(const PlyHeader& header) {
  std::string out = "ply\nformat ";
  out += ToString(header.encoding);
  out += " 1.0\n";
  for (const std::string& c : header.comments) out += "comment " + c + "\n";
  for (const std::string& c : header.obj_info) out += "obj_info " + c + "\n";
  for (const PlyElement& e : header.elements) {
    out += "element " + e.name + " " + std::to_string(e.count) + "\n";
    for (const PlyProperty& p : e.properties) {
      out += "property ";
      if (p.is_list) out += std::string("list ") + PlyTypeName(p.count_type) + " ";
      out += std::string(PlyTypeName(p.type)) + " " + p.name + "\n";
    }
  }
  out += "end_header\n";
  return out;
}

PlyBodyReader::PlyBodyReader(const std::string& path, std::string_view file, const PlyHeader& header)
    : path_(path), file_(file), header_(header), pos_(header.data_offset) {}

Status PlyBodyReader::Read(size_t index, const std::vector<Column>& columns, int list_property,
                           const ListSink& sink) {
  if (index >= header_.elements.size() || index < next_element_) {
    return Status::Internal(path_ + ": PLY element " + std::to_string(index) + " read out of order");
  }
  while (next_element_ < index) {
    Status s = Read(next_element_, {});
    if (!s.ok()) return s;
  }
  const PlyElement& element = header_.elements[index];
  ++next_element_;
  // An element without properties occupies no bytes whatever its count: nothing to read (and
  // no loop over a count the file's size cannot bound).
  if (element.properties.empty()) return Status::Ok();
  if (header_.encoding == PlyEncoding::kAscii) return ReadAscii(element, columns, list_property, sink);
  const size_t stride = element.FixedStride();
  if (stride == 0) return ReadBinaryLists(element, columns, list_property, sink);
  const uint64_t bytes = element.count * stride;  // no overflow: checked by ParsePlyHeader
  if (bytes > file_.size() - pos_) {
    return ErrorAtByte(path_, pos_, "truncated: element '" + element.name + "' needs " + std::to_string(bytes) +
                                        " bytes, only " + std::to_string(file_.size() - pos_) + " remain");
  }
  std::vector<BinaryColumn> binary;
  for (const Column& c : columns) {
    binary.push_back({element.PropertyOffset(static_cast<size_t>(c.property)),
                      element.properties[static_cast<size_t>(c.property)].type, c.out, c.out_stride, c.scale});
  }
  const bool swap = (header_.encoding == PlyEncoding::kBinaryBigEndian) == HostIsLittleEndian();
  DecodeBinaryColumns(file_.data() + pos_, element.count, stride, swap, binary);
  pos_ += bytes;
  return Status::Ok();
}

Status PlyBodyReader::Finish() {
  while (next_element_ < header_.elements.size()) {
    if (Status s = Read(next_element_, {}); !s.ok()) return s;
  }
  size_t end = pos_;
  if (header_.encoding == PlyEncoding::kAscii) SkipWhitespace(file_, &end);
  if (end < file_.size()) return TrailingData(path_, file_, end, header_);
  return Status::Ok();
}

bool PlyBodyReader::ReadAsciiLinesParallel(const PlyElement& element, const std::vector<Column>& columns) {
  const size_t begin = pos_;
  std::vector<size_t> bounds = SplitAtLineStarts(file_, begin, file_.size(), 64);
  const size_t chunks = bounds.size() - 1;
  std::vector<uint64_t> first_line(chunks + 1, 0);
  tbb::parallel_for(size_t{0}, chunks, [&](size_t k) {
    first_line[k + 1] = static_cast<uint64_t>(std::count(file_.begin() + bounds[k], file_.begin() + bounds[k + 1], '\n'));
  });
  for (size_t k = 0; k < chunks; ++k) first_line[k + 1] += first_line[k];
  // The element ends after line `count`; a last line without '\n' counts too.
  const bool open_last_line = file_.back() != '\n';
  if (first_line[chunks] + (open_last_line ? 1 : 0) < element.count) return false;
  size_t last = 0;
  while (first_line[last + 1] < element.count && last + 1 < chunks) ++last;
  size_t end = bounds[last];
  for (uint64_t l = first_line[last]; l < element.count && end < file_.size(); ++l) {
    const void* nl = std::memchr(file_.data() + end, '\n', file_.size() - end);
    end = nl ? static_cast<size_t>(static_cast<const char*>(nl) - file_.data()) + 1 : file_.size();
  }
  bounds.resize(last + 2);
  bounds[last + 1] = end;
  std::vector<const Column*> column_of(element.properties.size(), nullptr);
  for (const Column& c : columns) column_of[static_cast<size_t>(c.property)] = &c;
  std::atomic<bool> irregular{false};
  const size_t values = element.properties.size();
  tbb::parallel_for(size_t{0}, last + 1, [&](size_t k) {
    size_t pos = bounds[k];
    for (uint64_t item = first_line[k]; pos < bounds[k + 1] && !irregular.load(std::memory_order_relaxed); ++item) {
      for (size_t v = 0; v < values; ++v) {
        const size_t before = pos;
        SkipBlanks(file_, &pos);
        double value = 0.0;
        if ((v > 0 && pos == before) || !ParseDouble(file_, &pos, &value)) {
          irregular = true;
          return;
        }
        if (const Column* c = column_of[v]) c->out[item * c->out_stride] = value * c->scale;
      }
      SkipBlanks(file_, &pos);
      if (pos < file_.size() && file_[pos] == '\r') ++pos;
      if (pos < file_.size() && file_[pos] != '\n') {
        irregular = true;
        return;
      }
      ++pos;
    }
  });
  if (irregular) return false;
  pos_ = end;
  return true;
}

Status PlyBodyReader::ReadAscii(const PlyElement& element, const std::vector<Column>& columns,
                                int list_property, const ListSink& sink) {
  // Large scalar elements (point clouds): the parallel line parser when the text is regular.
  constexpr uint64_t kParallelItems = 1 << 16;
  if (element.count >= kParallelItems && element.FixedStride() > 0 && ReadAsciiLinesParallel(element, columns)) {
    return Status::Ok();
  }
  std::vector<const Column*> column_of(element.properties.size(), nullptr);
  for (const Column& c : columns) column_of[static_cast<size_t>(c.property)] = &c;
  std::vector<double> list;
  std::string sink_error;
  auto fail = [&](uint64_t item, size_t prop, const std::string& what) {
    return ErrorAtLine(path_, file_, pos_, "element '" + element.name + "' item " + std::to_string(item) +
                                               ", property '" + element.properties[prop].name + "': " + what);
  };
  for (uint64_t item = 0; item < element.count; ++item) {
    for (size_t prop = 0; prop < element.properties.size(); ++prop) {
      const PlyProperty& property = element.properties[prop];
      SkipWhitespace(file_, &pos_);
      double value = 0.0;
      if (!ParseDouble(file_, &pos_, &value)) return fail(item, prop, "expected a number, found " + DescribeTokenAt(file_, pos_));
      if (!property.is_list) {
        if (const Column* c = column_of[prop]) c->out[item * c->out_stride] = value * c->scale;
        continue;
      }
      if (!ValidListLength(value)) return fail(item, prop, "list length " + std::to_string(value) + " is not a count");
      const size_t n = static_cast<size_t>(value);
      // Each value takes two bytes at least (whitespace, a digit): a count beyond the text left
      // is refused before the list is sized for it.
      if (n > (file_.size() - pos_) / 2) {
        return fail(item, prop, "truncated list of " + std::to_string(n) + " values (" +
                                    std::to_string(file_.size() - pos_) + " bytes left)");
      }
      list.resize(n);
      for (size_t k = 0; k < n; ++k) {
        SkipWhitespace(file_, &pos_);
        if (!ParseDouble(file_, &pos_, &list[k])) {
          return fail(item, prop, "expected a list value, found " + DescribeTokenAt(file_, pos_));
        }
      }
      if (static_cast<int>(prop) == list_property && sink && !sink(item, list.data(), n, &sink_error)) {
        return fail(item, prop, sink_error);
      }
    }
  }
  return Status::Ok();
}

Status PlyBodyReader::ReadBinaryLists(const PlyElement& element, const std::vector<Column>& columns,
                                      int list_property, const ListSink& sink) {
  const bool swap = (header_.encoding == PlyEncoding::kBinaryBigEndian) == HostIsLittleEndian();
  std::vector<const Column*> column_of(element.properties.size(), nullptr);
  for (const Column& c : columns) column_of[static_cast<size_t>(c.property)] = &c;
  std::vector<double> list;
  std::string sink_error;
  const char* data = file_.data();
  auto fail = [&](uint64_t item, size_t prop, const std::string& what) {
    return ErrorAtByte(path_, pos_, "element '" + element.name + "' item " + std::to_string(item) +
                                        ", property '" + element.properties[prop].name + "': " + what);
  };
  for (uint64_t item = 0; item < element.count; ++item) {
    for (size_t prop = 0; prop < element.properties.size(); ++prop) {
      const PlyProperty& property = element.properties[prop];
      const size_t head = ScalarSize(property.is_list ? property.count_type : property.type);
      if (head > file_.size() - pos_) return fail(item, prop, "truncated (file ends)");
      const double value = LoadScalar(data + pos_, property.is_list ? property.count_type : property.type, swap);
      pos_ += head;
      if (!property.is_list) {
        if (const Column* c = column_of[prop]) c->out[item * c->out_stride] = value * c->scale;
        continue;
      }
      if (!ValidListLength(value)) return fail(item, prop, "list length is not a count");
      const size_t n = static_cast<size_t>(value);
      const size_t size = ScalarSize(property.type);
      if (n * size > file_.size() - pos_) return fail(item, prop, "truncated list of " + std::to_string(n) + " values");
      if (static_cast<int>(prop) == list_property && sink) {
        list.resize(n);
        for (size_t k = 0; k < n; ++k) list[k] = LoadScalar(data + pos_ + k * size, property.type, swap);
        if (!sink(item, list.data(), n, &sink_error)) return fail(item, prop, sink_error);
      }
      pos_ += n * size;
    }
  }
  return Status::Ok();
}

}  // namespace cadinspect
