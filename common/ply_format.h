#pragma once
// The PLY file format (Turk 1994) shared by the scan and mesh readers: header parsing with
// size checks, element-by-element body reading (ascii, binary little/big endian; scalar and
// list properties), header writing.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "common/binary_scalars.h"
#include "common/status.h"

namespace cadinspect {

enum class PlyEncoding { kAscii, kBinaryLittleEndian, kBinaryBigEndian };
// "ascii", "binary_little_endian", "binary_big_endian" (the header's words).
const char* ToString(PlyEncoding encoding);
bool FromString(const std::string& text, PlyEncoding* encoding);
// The reader's format name: "ply-ascii", "ply-binary-le", "ply-binary-be".
const char* PlyFormatName(PlyEncoding encoding);

// "char", "uchar", ..., "double" (PLY 1.0 names; the int8..float64 aliases are also read).
const char* PlyTypeName(ScalarType type);
bool PlyTypeFromName(std::string_view name, ScalarType* type);

struct PlyProperty {
  std::string name;
  ScalarType type = ScalarType::kFloat32;  // a list's value type
  bool is_list = false;
  ScalarType count_type = ScalarType::kUint8;  // a list's length type
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
  size_t header_line = 0;  // 1-based line of the "element" line, for messages

  // Index of the property, or -1.
  int FindProperty(std::string_view property_name) const;
  // Bytes per item in binary encodings; 0 when the element has a list property.
  size_t FixedStride() const;
  // Byte offset of property p inside a fixed-stride item.
  size_t PropertyOffset(size_t p) const;
};

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian;
  std::vector<PlyElement> elements;
  std::vector<std::string> comments;  // text after "comment "
  std::vector<std::string> obj_info;  // text after "obj_info "
  size_t data_offset = 0;             // byte offset of the body (after "end_header\n")

  // Index of the element, or -1.
  int FindElement(std::string_view element_name) const;
  // Value of "obj_info <key> <value>" or "comment <key> <value>" as an integer, or -1.
  int64_t InfoInteger(std::string_view key) const;
};

// Parses and validates the header of an in-memory PLY file (magic, format, element, property,
// comment, obj_info, end_header; LF or CRLF). Every element count is checked against the bytes
// after the header (binary: count * stride, or count * the smallest item for elements with
// lists; ascii: at least one character per value), so a header declaring 10^12 vertices fails
// here, before anything is allocated; a binary body of fixed-size items must also end where
// the file ends. An element or a property of one element declared twice, or a second format
// line, is an error. Errors are kInvalidInput "path: line N: ...".
Status ParsePlyHeader(const std::string& path, std::string_view file, PlyHeader* header);

// The header text of header (format, comments, obj_info, elements), ending "end_header\n".
std::string FormatPlyHeader(const PlyHeader& header);

// Reads the elements of a PLY body in file order.
class PlyBodyReader {
 public:
  // Scalar property `property` of every item goes to out[item * out_stride] * scale.
  struct Column {
    int property = -1;
    double* out = nullptr;
    size_t out_stride = 1;
    double scale = 1.0;
  };
  // Receives one list (e.g. a face's vertex indices) of item `item`; returns false with
  // *error set to stop reading (the reader then reports the item and where it is).
  using ListSink =
      std::function<bool(uint64_t item, const double* values, size_t n, std::string* error)>;

  // file and header must outlive the reader (path is copied).
  PlyBodyReader(const std::string& path, std::string_view file, const PlyHeader& header);

  // Reads element `index`, which must be the next unread one (earlier ones are skipped):
  // scalar columns are decoded, list property `list_property` (or -1) goes to sink, every
  // other property is skipped. Truncated or malformed data: kInvalidInput naming the byte
  // offset (binary) or line (ascii), the element and the item.
  Status Read(size_t index, const std::vector<Column>& columns, int list_property = -1,
              const ListSink& sink = {});
  // Reads (skips) the elements not read yet and checks that the file ends with the last one
  // (ascii: whitespace may follow): data after it is kInvalidInput naming where it starts.
  Status Finish();

 private:
  Status ReadAscii(const PlyElement& element, const std::vector<Column>& columns,
                   int list_property, const ListSink& sink);
  // Fast path for an ascii element of scalars written one item per line: chunks of lines
  // parsed in parallel. False (nothing consumed) when the text is irregular; the sequential
  // token reader then reads it and reports any error with its line.
  bool ReadAsciiLinesParallel(const PlyElement& element, const std::vector<Column>& columns);
  Status ReadBinaryLists(const PlyElement& element, const std::vector<Column>& columns,
                         int list_property, const ListSink& sink);

  std::string path_;
  std::string_view file_;
  const PlyHeader& header_;
  size_t pos_ = 0;
  size_t next_element_ = 0;
};

}  // namespace cadinspect
