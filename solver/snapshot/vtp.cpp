// Snapshot files in VTK's XML formats: PolyData (.vtp) for one step, Collection (.pvd) for a run.
//
// The writer emits exactly what VTK 9's vtkXMLPolyDataReader and ParaView read: inline
// base64 "binary" arrays, each one base64 stream of a UInt64 byte count followed by the
// little-endian values (VTK's own layout for uncompressed inline data). String arrays use
// VTK's vtkStringArray encoding, <Array type="String">: the strings' bytes, each followed by
// a NUL. The reader parses the XML with pugixml and understands this subset of VTK XML (ascii
// and inline binary, UInt32 or UInt64 headers, either byte order); appended or compressed
// data are rejected with a message saying so. Layout and units: docs/file-formats.md.
#include "solver/snapshot/vtp.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <pugixml.hpp>
#include <string_view>
#include <system_error>
#include <type_traits>

#include "common/base64.hpp"
#include "common/errors.hpp"
#include "common/file_io.hpp"
#include "common/text.hpp"
#include "solver/snapshot/run_dir.hpp"

namespace upanel::snapshot {

namespace {

// ---------------------------------------------------------------------------------------
// XML reading: pugixml parses, and the document becomes a small tree of our own that the
// readers below walk with messages naming the element's line.

struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::vector<XmlElement> children;
  std::string text;  ///< character data (and CDATA) directly inside the element, concatenated
  int line = 0;      ///< 1-based line of the start tag

  [[nodiscard]] const std::string* attribute(std::string_view key) const {
    for (const auto& [k, v] : attributes)
      if (k == key) return &v;
    return nullptr;
  }
  [[nodiscard]] std::vector<const XmlElement*> children_named(std::string_view child_name) const {
    std::vector<const XmlElement*> found;
    for (const XmlElement& c : children)
      if (c.name == child_name) found.push_back(&c);
    return found;
  }
};

/// VTK files nest about 6 deep; deeper input is junk, refused before it can exhaust the stack.
constexpr int kMaxXmlDepth = 64;

/// 1-based line of byte `offset` of `text`, from the offsets of its line breaks.
class LineIndex {
 public:
  explicit LineIndex(std::string_view text) {
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') breaks_.push_back(i);
  }
  [[nodiscard]] int line(std::ptrdiff_t offset) const {
    if (offset < 0) return 0;
    return 1 + static_cast<int>(std::lower_bound(breaks_.begin(), breaks_.end(), static_cast<std::size_t>(offset)) -
                                breaks_.begin());
  }

 private:
  std::vector<std::size_t> breaks_;
};

XmlElement to_element(const pugi::xml_node& node, const LineIndex& lines, const std::string& path, int depth) {
  if (depth > kMaxXmlDepth)
    throw IoError(path + ": line " + std::to_string(lines.line(node.offset_debug())) +
                  ": invalid XML: elements nested deeper than " + std::to_string(kMaxXmlDepth));
  XmlElement e;
  e.name = node.name();
  e.line = lines.line(node.offset_debug());
  for (const pugi::xml_attribute& a : node.attributes()) e.attributes.emplace_back(a.name(), a.value());
  for (const pugi::xml_node& child : node.children()) {
    switch (child.type()) {
      case pugi::node_element: e.children.push_back(to_element(child, lines, path, depth + 1)); break;
      case pugi::node_pcdata:
      case pugi::node_cdata: e.text += child.value(); break;
      default: break;  // comments, processing instructions
    }
  }
  return e;
}

XmlElement parse_xml_file(const std::string& path, std::string& storage) {
  storage = read_file(path);
  // Raw appended data may hold any byte, '<' and NUL among them, which no XML parser accepts:
  // its bytes are left out so the rest parses and read_vtp can say that the format is not
  // supported.
  if (const std::size_t open = storage.find("<AppendedData"); open != std::string::npos) {
    const std::size_t body = storage.find('>', open);
    const std::size_t close = storage.rfind("</AppendedData>");
    if (body != std::string::npos && close != std::string::npos && close > body)
      storage.erase(body + 1, close - body - 1);
  }
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed =
      doc.load_buffer(storage.data(), storage.size(), pugi::parse_default, pugi::encoding_utf8);
  const LineIndex lines(storage);
  if (!parsed)
    throw IoError(path + ": line " + std::to_string(lines.line(parsed.offset)) +
                  ": invalid XML: " + parsed.description());
  const pugi::xml_node root = doc.document_element();
  if (!root) throw IoError(path + ": line 1: invalid XML: expected the root element");
  for (pugi::xml_node n = root.next_sibling(); n; n = n.next_sibling())
    if (n.type() == pugi::node_element || n.type() == pugi::node_pcdata)
      throw IoError(path + ": line " + std::to_string(lines.line(n.offset_debug())) +
                    ": invalid XML: unexpected content after the root element </" + root.name() + ">");
  return to_element(root, lines, path, 0);
}

void append_xml_escaped(std::string& out, std::string_view text) {
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
}

// ---------------------------------------------------------------------------------------
// Writing VTK data arrays

/// Collects the raw little-endian bytes of one array behind a UInt64 byte-count header.
class BinaryArray {
 public:
  BinaryArray() { bytes_.resize(sizeof(std::uint64_t)); }

  template <class T>
  void put(T value) {
    static_assert(std::is_arithmetic_v<T>);
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(raw, raw + sizeof(T));
    bytes_.insert(bytes_.end(), raw, raw + sizeof(T));
  }
  void put_bytes(std::string_view s) { bytes_.insert(bytes_.end(), s.begin(), s.end()); }
  void reserve(std::size_t n) { bytes_.reserve(sizeof(std::uint64_t) + n); }

  /// Fills in the header and returns the base64 text of header + data (one stream, as VTK).
  void append_encoded(std::string& out) {
    const std::uint64_t count = bytes_.size() - sizeof(std::uint64_t);
    unsigned char raw[sizeof(std::uint64_t)];
    std::memcpy(raw, &count, sizeof(count));
    if constexpr (std::endian::native == std::endian::big) std::reverse(raw, raw + sizeof(raw));
    std::copy(raw, raw + sizeof(raw), bytes_.begin());
    append_base64(out, bytes_.data(), bytes_.size());
  }

 private:
  std::vector<unsigned char> bytes_;
};

/// FieldData array of Snapshot::body_system (docs/file-formats.md).
constexpr const char* kBodySystemArray = "body_system";

struct ArrayTag {
  const char* element = "DataArray";  ///< "Array" for string arrays (vtkAbstractArray)
  const char* type = "Float64";
  std::string name;
  int components = 1;
  long long tuples = -1;  ///< written as NumberOfTuples when >= 0 (FieldData arrays)
};

void append_array(std::string& out, const char* indent, const ArrayTag& tag, BinaryArray& data) {
  out += indent;
  out += '<';
  out += tag.element;
  out += " type=\"";
  out += tag.type;
  out += "\" Name=\"";
  append_xml_escaped(out, tag.name);
  out += '"';
  if (tag.components != 1) out += " NumberOfComponents=\"" + std::to_string(tag.components) + '"';
  if (tag.tuples >= 0) out += " NumberOfTuples=\"" + std::to_string(tag.tuples) + '"';
  out += " format=\"binary\">\n";
  out += indent;
  out += "  ";
  data.append_encoded(out);
  out += '\n';
  out += indent;
  out += "</";
  out += tag.element;
  out += ">\n";
}

[[noreturn]] void fail_write(const std::string& path, const std::string& message) {
  throw IoError("cannot write " + path + ": " + message);
}

void check_rows(const std::string& path, const char* name, Eigen::Index rows, Eigen::Index expected) {
  if (rows != expected)
    fail_write(path, std::string("snapshot array ") + name + " has " + std::to_string(rows) + " rows, expected " +
                         std::to_string(expected) + " (one per face)");
}

void validate_for_write(const std::string& path, const Snapshot& s) {
  const Eigen::Index f = s.faces.rows();
  const Eigen::Index v = s.vertices.rows();
  check_rows(path, "kind", s.kind.size(), f);
  check_rows(path, "body_id", s.body_id.size(), f);
  check_rows(path, "component_id", s.component_id.size(), f);
  check_rows(path, "mu", s.mu.size(), f);
  check_rows(path, "sigma", s.sigma.size(), f);
  check_rows(path, "cp", s.cp.size(), f);
  check_rows(path, "velocity", s.velocity.rows(), f);
  for (Eigen::Index i = 0; i < f; ++i) {
    for (int j = 0; j < 4; ++j) {
      const int index = s.faces(i, j);
      const bool ok = (index >= 0 && index < v) || (j == 3 && index == -1);
      if (!ok)
        fail_write(path, "face " + std::to_string(i) + " refers to vertex " + std::to_string(index) +
                             " but there are " + std::to_string(v) + " vertices" +
                             (j == 3 ? " (use -1 in column 3 for a triangle)" : ""));
    }
    if (s.kind(i) != static_cast<int>(PanelKind::Body) && s.kind(i) != static_cast<int>(PanelKind::Wake))
      fail_write(path, "face " + std::to_string(i) + " has kind " + std::to_string(s.kind(i)) +
                           ", expected 0 (body) or 1 (wake)");
  }
  for (const auto* names : {&s.body_names, &s.component_names})
    for (const std::string& name : *names)
      if (name.find('\0') != std::string::npos)
        fail_write(path, "a body or component name contains a NUL character, which VTK string arrays cannot hold");
}

BinaryArray string_array(const std::vector<std::string>& strings) {
  BinaryArray a;
  for (const std::string& s : strings) {
    a.put_bytes(s);
    a.put_bytes(std::string_view("\0", 1));
  }
  return a;
}

// ---------------------------------------------------------------------------------------
// Reading VTK data arrays

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

struct ScalarInfo {
  std::string_view name;
  Scalar scalar;
  int size;
  bool is_float;
};

constexpr ScalarInfo kScalars[] = {
    {"Int8", Scalar::Int8, 1, false},
    {"UInt8", Scalar::UInt8, 1, false},
    {"Int16", Scalar::Int16, 2, false},
    {"UInt16", Scalar::UInt16, 2, false},
    {"Int32", Scalar::Int32, 4, false},
    {"UInt32", Scalar::UInt32, 4, false},
    {"Int64", Scalar::Int64, 8, false},
    {"UInt64", Scalar::UInt64, 8, false},
    {"Float32", Scalar::Float32, 4, true},
    {"Float64", Scalar::Float64, 8, true},
    // Legacy spellings some writers still use.
    {"Char", Scalar::Int8, 1, false},
    {"UnsignedChar", Scalar::UInt8, 1, false},
    {"Int", Scalar::Int32, 4, false},
    {"Float", Scalar::Float32, 4, true},
    {"Double", Scalar::Float64, 8, true},
};

/// Everything needed to read arrays of one file and to say where a problem is.
struct Reader {
  const std::string& path;
  bool big_endian = false;
  bool header64 = true;

  [[noreturn]] void fail(const XmlElement& e, const std::string& message) const {
    throw IoError(path + ": line " + std::to_string(e.line) + ": " + message);
  }

  [[nodiscard]] std::string label(const XmlElement& e) const {
    const std::string* name = e.attribute("Name");
    return "<" + e.name + (name ? " Name=\"" + *name + "\"" : std::string()) + ">";
  }

  [[nodiscard]] long long int_attribute(const XmlElement& e, std::string_view key, long long fallback) const {
    const std::string* text = e.attribute(key);
    if (!text) return fallback;
    long long value = 0;
    const auto [ptr, ec] = std::from_chars(text->data(), text->data() + text->size(), value);
    if (ec != std::errc() || ptr != text->data() + text->size() || value < 0)
      fail(e, label(e) + ": " + std::string(key) + "=\"" + *text + "\" is not a non-negative integer");
    return value;
  }

  /// The array's bytes after the header: base64-decoded, checked against the header.
  std::vector<unsigned char> binary_payload(const XmlElement& e) const {
    std::vector<unsigned char> bytes;
    if (!decode_base64(e.text, bytes)) fail(e, label(e) + ": malformed base64 data");
    const std::size_t header_size = header64 ? 8 : 4;
    if (bytes.size() < header_size) fail(e, label(e) + ": binary data shorter than its byte-count header");
    std::uint64_t count = 0;
    unsigned char raw[8] = {};
    std::copy(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(header_size), raw);
    if (big_endian) std::reverse(raw, raw + header_size);
    if (header64) {
      std::memcpy(&count, raw, 8);
    } else {
      std::uint32_t c32 = 0;
      std::memcpy(&c32, raw, 4);
      count = c32;
    }
    if (count != bytes.size() - header_size)
      fail(e, label(e) + ": header says " + std::to_string(count) + " bytes but " +
                  std::to_string(bytes.size() - header_size) + " follow (truncated or not this file's header_type?)");
    bytes.erase(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(header_size));
    return bytes;
  }

  [[nodiscard]] const ScalarInfo& scalar_type(const XmlElement& e) const {
    const std::string* type = e.attribute("type");
    if (!type) fail(e, label(e) + ": no type attribute");
    for (const ScalarInfo& info : kScalars)
      if (info.name == *type) return info;
    fail(e, label(e) + ": unsupported type \"" + *type + "\"");
  }

  [[nodiscard]] std::string format(const XmlElement& e) const {
    const std::string* fmt = e.attribute("format");
    const std::string f = fmt ? *fmt : "ascii";
    if (f != "ascii" && f != "binary")
      fail(e, label(e) + ": format=\"" + f + "\" is not supported (write ascii or inline binary data)");
    return f;
  }

  template <class T>
  T decode_one(const unsigned char* p) const {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, p, sizeof(T));
    if (big_endian) std::reverse(raw, raw + sizeof(T));
    T value;
    std::memcpy(&value, raw, sizeof(T));
    return value;
  }

  /// Reads a numeric array as Out (double or long long), expecting `count` values in total.
  template <class Out>
  std::vector<Out> numbers(const XmlElement& e, long long count) const {
    const ScalarInfo& info = scalar_type(e);
    if (std::is_integral_v<Out> && info.is_float)
      fail(e, label(e) + ": type " + std::string(info.name) + " where an integer type is expected");
    std::vector<Out> values;
    // A count from the file is not trusted for the allocation: no array has more values than text.
    values.reserve(std::min(static_cast<std::size_t>(std::max(0LL, count)), e.text.size()));
    if (format(e) == "binary") {
      const std::vector<unsigned char> bytes = binary_payload(e);
      if (bytes.size() % static_cast<std::size_t>(info.size) != 0)
        fail(e, label(e) + ": " + std::to_string(bytes.size()) + " bytes is not a whole number of " +
                    std::string(info.name) + " values");
      for (std::size_t i = 0; i < bytes.size(); i += static_cast<std::size_t>(info.size))
        values.push_back(convert<Out>(e, info, bytes.data() + i));
    } else {
      const std::string& t = e.text;
      std::size_t i = 0;
      while (i < t.size()) {
        while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
        if (i >= t.size()) break;
        std::size_t j = i;
        while (j < t.size() && !std::isspace(static_cast<unsigned char>(t[j]))) ++j;
        values.push_back(parse_token<Out>(e, info, std::string_view(t).substr(i, j - i)));
        i = j;
      }
    }
    if (static_cast<long long>(values.size()) != count)
      fail(e, label(e) + ": " + std::to_string(values.size()) + " values, expected " + std::to_string(count));
    return values;
  }

  template <class Out>
  Out convert(const XmlElement& e, const ScalarInfo& info, const unsigned char* p) const {
    switch (info.scalar) {
      case Scalar::Int8: return static_cast<Out>(decode_one<std::int8_t>(p));
      case Scalar::UInt8: return static_cast<Out>(decode_one<std::uint8_t>(p));
      case Scalar::Int16: return static_cast<Out>(decode_one<std::int16_t>(p));
      case Scalar::UInt16: return static_cast<Out>(decode_one<std::uint16_t>(p));
      case Scalar::Int32: return static_cast<Out>(decode_one<std::int32_t>(p));
      case Scalar::UInt32: return static_cast<Out>(decode_one<std::uint32_t>(p));
      case Scalar::Int64: return static_cast<Out>(decode_one<std::int64_t>(p));
      case Scalar::UInt64: {
        const std::uint64_t v = decode_one<std::uint64_t>(p);
        if (std::is_integral_v<Out> && v > static_cast<std::uint64_t>(std::numeric_limits<long long>::max()))
          fail(e, label(e) + ": value " + std::to_string(v) + " out of range");
        return static_cast<Out>(v);
      }
      case Scalar::Float32: return static_cast<Out>(decode_one<float>(p));
      case Scalar::Float64: return static_cast<Out>(decode_one<double>(p));
    }
    fail(e, label(e) + ": unsupported type");
  }

  template <class Out>
  Out parse_token(const XmlElement& e, const ScalarInfo& info, std::string_view token) const {
    const char* first = token.data();
    const char* last = token.data() + token.size();
    if (info.is_float) {
      double v = 0;
      const auto [ptr, ec] = std::from_chars(first, last, v);
      if (ec != std::errc() || ptr != last) fail(e, label(e) + ": '" + std::string(token) + "' is not a number");
      return static_cast<Out>(v);
    }
    long long v = 0;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec != std::errc() || ptr != last) fail(e, label(e) + ": '" + std::string(token) + "' is not an integer");
    return static_cast<Out>(v);
  }

  /// A vtkStringArray (<Array type="String">): NUL-terminated strings, `count` of them.
  [[nodiscard]] std::vector<std::string> strings(const XmlElement& e) const {
    const std::string* type = e.attribute("type");
    if (!type || *type != "String") fail(e, label(e) + ": expected type=\"String\"");
    const long long count = int_attribute(e, "NumberOfTuples", -1);
    if (count < 0) fail(e, label(e) + ": no NumberOfTuples attribute");
    std::string bytes;
    if (format(e) == "binary") {
      const std::vector<unsigned char> raw = binary_payload(e);
      bytes.assign(raw.begin(), raw.end());
    } else {
      // ascii: one integer per byte (VTK writes them as signed char), 0 after each string.
      std::size_t i = 0;
      const std::string& t = e.text;
      while (i < t.size()) {
        while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
        if (i >= t.size()) break;
        std::size_t j = i;
        while (j < t.size() && !std::isspace(static_cast<unsigned char>(t[j]))) ++j;
        int code = 0;
        const auto [ptr, ec] = std::from_chars(t.data() + i, t.data() + j, code);
        if (ec != std::errc() || ptr != t.data() + j || code < -128 || code > 255)
          fail(e, label(e) + ": '" + t.substr(i, j - i) + "' is not a character code");
        bytes += static_cast<char>(code);
        i = j;
      }
    }
    std::vector<std::string> out;
    std::size_t start = 0;
    while (start < bytes.size()) {
      const std::size_t nul = bytes.find('\0', start);
      if (nul == std::string::npos) fail(e, label(e) + ": last string is not NUL-terminated");
      out.push_back(bytes.substr(start, nul - start));
      start = nul + 1;
    }
    if (static_cast<long long>(out.size()) != count)
      fail(e, label(e) + ": " + std::to_string(out.size()) + " strings, NumberOfTuples says " + std::to_string(count));
    return out;
  }
};

const XmlElement& only_child(const Reader& r, const XmlElement& parent, std::string_view name) {
  const std::vector<const XmlElement*> found = parent.children_named(name);
  if (found.size() != 1)
    r.fail(parent, "<" + parent.name + "> has " + std::to_string(found.size()) + " <" + std::string(name) +
                       "> elements, expected exactly one");
  return *found.front();
}

const XmlElement& named_array(const Reader& r, const XmlElement& parent, std::string_view name,
                              std::string_view element = "DataArray") {
  const XmlElement* found = nullptr;
  for (const XmlElement& c : parent.children) {
    const std::string* n = c.attribute("Name");
    if ((c.name == "DataArray" || c.name == "Array") && n && *n == name) {
      if (found) r.fail(c, "<" + parent.name + "> has two arrays named \"" + std::string(name) + "\"");
      found = &c;
    }
  }
  if (!found) r.fail(parent, "<" + parent.name + "> has no array named \"" + std::string(name) + "\"");
  if (found->name != element)
    r.fail(*found,
           "array \"" + std::string(name) + "\" is a <" + found->name + ">, expected <" + std::string(element) + ">");
  return *found;
}

void check_components(const Reader& r, const XmlElement& e, long long expected) {
  const long long n = r.int_attribute(e, "NumberOfComponents", 1);
  if (n != expected)
    r.fail(e, r.label(e) + ": " + std::to_string(n) + " components, expected " + std::to_string(expected));
}

template <class Vector>
Vector int_column(const Reader& r, const XmlElement& e, long long count) {
  check_components(r, e, 1);
  const std::vector<long long> values = r.numbers<long long>(e, count);
  Vector out(static_cast<Eigen::Index>(count));
  for (long long i = 0; i < count; ++i) {
    if (values[static_cast<std::size_t>(i)] < std::numeric_limits<int>::min() ||
        values[static_cast<std::size_t>(i)] > std::numeric_limits<int>::max())
      r.fail(e, r.label(e) + ": value " + std::to_string(values[static_cast<std::size_t>(i)]) + " out of Int32 range");
    out(static_cast<Eigen::Index>(i)) = static_cast<int>(values[static_cast<std::size_t>(i)]);
  }
  return out;
}

Eigen::VectorXd double_column(const Reader& r, const XmlElement& e, long long count) {
  check_components(r, e, 1);
  const std::vector<double> values = r.numbers<double>(e, count);
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(count));
}

Eigen::MatrixX3d xyz_rows(const Reader& r, const XmlElement& e, long long rows) {
  check_components(r, e, 3);
  const std::vector<double> values = r.numbers<double>(e, 3 * rows);
  Eigen::MatrixX3d out(static_cast<Eigen::Index>(rows), 3);
  for (long long i = 0; i < rows; ++i)
    for (int j = 0; j < 3; ++j) out(static_cast<Eigen::Index>(i), j) = values[static_cast<std::size_t>(3 * i + j)];
  return out;
}

std::string format_timestep(double t) { return format_sig(t, 17); }

}  // namespace

// -----------------------------------------------------------------------------------------

void write_vtp(const std::string& path, const Snapshot& s) {
  validate_for_write(path, s);
  const Eigen::Index f = s.faces.rows();
  const Eigen::Index v = s.vertices.rows();

  std::string out;
  out.reserve(static_cast<std::size_t>(1024 + 4 * (v * 24 + f * 128) / 3));
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  out += "  <PolyData>\n";

  out += "    <FieldData>\n";
  {
    BinaryArray step;
    step.put<std::int32_t>(s.step);
    append_array(out, "      ", {"DataArray", "Int32", "step", 1, 1}, step);
    BinaryArray time;
    time.put<double>(s.time);
    append_array(out, "      ", {"DataArray", "Float64", "time", 1, 1}, time);
    BinaryArray bodies = string_array(s.body_names);
    append_array(out, "      ", {"Array", "String", "body_names", 1, static_cast<long long>(s.body_names.size())},
                 bodies);
    BinaryArray components = string_array(s.component_names);
    append_array(out, "      ",
                 {"Array", "String", "component_names", 1, static_cast<long long>(s.component_names.size())},
                 components);
    if (s.body_system.recorded()) {
      const BodySystemSteps& b = s.body_system;
      BinaryArray reuse;
      for (const int value : {b.body_influence, b.system, b.preconditioner_body_influence, b.preconditioner_system,
                              b.lu_current, b.factorisations})
        reuse.put<std::int32_t>(value);
      append_array(out, "      ", {"DataArray", "Int32", kBodySystemArray, 1, 6}, reuse);
    }
  }
  out += "    </FieldData>\n";

  out += "    <Piece NumberOfPoints=\"" + std::to_string(v) +
         "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" + std::to_string(f) +
         "\">\n";

  out += "      <CellData Scalars=\"cp\">\n";
  const auto int_array = [&](const char* name, const Eigen::VectorXi& values) {
    BinaryArray a;
    a.reserve(static_cast<std::size_t>(f) * 4);
    for (Eigen::Index i = 0; i < f; ++i) a.put<std::int32_t>(values(i));
    append_array(out, "        ", {"DataArray", "Int32", name, 1, -1}, a);
  };
  const auto double_array = [&](const char* name, const Eigen::VectorXd& values) {
    BinaryArray a;
    a.reserve(static_cast<std::size_t>(f) * 8);
    for (Eigen::Index i = 0; i < f; ++i) a.put<double>(values(i));
    append_array(out, "        ", {"DataArray", "Float64", name, 1, -1}, a);
  };
  int_array("kind", s.kind);
  int_array("body_id", s.body_id);
  int_array("component_id", s.component_id);
  double_array("mu", s.mu);
  double_array("sigma", s.sigma);
  double_array("cp", s.cp);
  {
    BinaryArray a;
    a.reserve(static_cast<std::size_t>(f) * 24);
    for (Eigen::Index i = 0; i < f; ++i)
      for (int j = 0; j < 3; ++j) a.put<double>(s.velocity(i, j));
    append_array(out, "        ", {"DataArray", "Float64", "velocity", 3, -1}, a);
  }
  out += "      </CellData>\n";

  out += "      <Points>\n";
  {
    BinaryArray a;
    a.reserve(static_cast<std::size_t>(v) * 24);
    for (Eigen::Index i = 0; i < v; ++i)
      for (int j = 0; j < 3; ++j) a.put<double>(s.vertices(i, j));
    append_array(out, "        ", {"DataArray", "Float64", "Points", 3, -1}, a);
  }
  out += "      </Points>\n";

  out += "      <Polys>\n";
  {
    BinaryArray connectivity;
    BinaryArray offsets;
    connectivity.reserve(static_cast<std::size_t>(f) * 32);
    offsets.reserve(static_cast<std::size_t>(f) * 8);
    std::int64_t end = 0;
    for (Eigen::Index i = 0; i < f; ++i) {
      const int corners = s.faces(i, 3) < 0 ? 3 : 4;
      for (int j = 0; j < corners; ++j) connectivity.put<std::int64_t>(s.faces(i, j));
      end += corners;
      offsets.put<std::int64_t>(end);
    }
    append_array(out, "        ", {"DataArray", "Int64", "connectivity", 1, -1}, connectivity);
    append_array(out, "        ", {"DataArray", "Int64", "offsets", 1, -1}, offsets);
  }
  out += "      </Polys>\n";
  out += "    </Piece>\n";
  out += "  </PolyData>\n";
  out += "</VTKFile>\n";
  write_file_atomic(path, out);
}

Snapshot read_vtp(const std::string& path) {
  std::string storage;
  const XmlElement root = parse_xml_file(path, storage);
  Reader r{path};
  if (root.name != "VTKFile") r.fail(root, "root element is <" + root.name + ">, expected <VTKFile>");
  const std::string* type = root.attribute("type");
  if (!type || *type != "PolyData")
    r.fail(root, "VTKFile type is \"" + (type ? *type : std::string()) + "\", expected \"PolyData\"");
  if (const std::string* order = root.attribute("byte_order")) {
    if (*order == "BigEndian") {
      r.big_endian = true;
    } else if (*order != "LittleEndian") {
      r.fail(root, "unknown byte_order \"" + *order + "\"");
    }
  }
  if (const std::string* header = root.attribute("header_type")) {
    if (*header == "UInt32") {
      r.header64 = false;
    } else if (*header != "UInt64") {
      r.fail(root, "unknown header_type \"" + *header + "\"");
    }
  } else {
    r.header64 = false;  // VTK's default before header_type existed
  }
  if (const std::string* compressor = root.attribute("compressor"); compressor && !compressor->empty())
    r.fail(root, "compressed data (" + *compressor + ") is not supported; write uncompressed binary or ascii");

  const XmlElement& poly = only_child(r, root, "PolyData");
  const XmlElement& piece = only_child(r, poly, "Piece");
  const long long num_points = r.int_attribute(piece, "NumberOfPoints", -1);
  const long long num_polys = r.int_attribute(piece, "NumberOfPolys", 0);
  if (num_points < 0) r.fail(piece, "<Piece> has no NumberOfPoints attribute");
  if (num_points > std::numeric_limits<int>::max() || num_polys > std::numeric_limits<int>::max())
    r.fail(piece, "<Piece> has more than 2^31-1 points or polygons");
  for (const char* other : {"NumberOfVerts", "NumberOfLines", "NumberOfStrips"})
    if (r.int_attribute(piece, other, 0) != 0)
      r.fail(piece, std::string("<Piece> has ") + other + " > 0; snapshots hold polygons only");

  Snapshot s;
  s.vertices = xyz_rows(r, only_child(r, only_child(r, piece, "Points"), "DataArray"), num_points);

  if (num_polys > 0 || !piece.children_named("Polys").empty()) {
    const XmlElement& polys = only_child(r, piece, "Polys");
    const XmlElement& offsets_element = named_array(r, polys, "offsets");
    check_components(r, offsets_element, 1);
    const std::vector<long long> offsets = r.numbers<long long>(offsets_element, num_polys);
    const long long total = offsets.empty() ? 0 : offsets.back();
    const XmlElement& connectivity_element = named_array(r, polys, "connectivity");
    check_components(r, connectivity_element, 1);
    const std::vector<long long> connectivity = r.numbers<long long>(connectivity_element, total);
    s.faces.resize(static_cast<Eigen::Index>(num_polys), 4);
    long long begin = 0;
    for (long long i = 0; i < num_polys; ++i) {
      const long long end = offsets[static_cast<std::size_t>(i)];
      const long long corners = end - begin;
      if (corners != 3 && corners != 4)
        r.fail(offsets_element, "polygon " + std::to_string(i) + " has " + std::to_string(corners) +
                                    " vertices; snapshots hold triangles and quadrilaterals only");
      for (long long j = 0; j < 4; ++j) {
        if (j == corners) {
          s.faces(static_cast<Eigen::Index>(i), 3) = -1;
          break;
        }
        const long long index = connectivity[static_cast<std::size_t>(begin + j)];
        if (index < 0 || index >= num_points)
          r.fail(connectivity_element, "polygon " + std::to_string(i) + " refers to point " + std::to_string(index) +
                                           " of " + std::to_string(num_points));
        s.faces(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = static_cast<int>(index);
      }
      begin = end;
    }
  } else {
    s.faces.resize(0, 4);
  }

  const XmlElement& cells = only_child(r, piece, "CellData");
  s.kind = int_column<Eigen::VectorXi>(r, named_array(r, cells, "kind"), num_polys);
  for (Eigen::Index i = 0; i < s.kind.size(); ++i)
    if (s.kind(i) != static_cast<int>(PanelKind::Body) && s.kind(i) != static_cast<int>(PanelKind::Wake))
      r.fail(named_array(r, cells, "kind"), "cell " + std::to_string(i) + " has kind " + std::to_string(s.kind(i)) +
                                                ", expected 0 (body) or 1 (wake)");
  s.body_id = int_column<Eigen::VectorXi>(r, named_array(r, cells, "body_id"), num_polys);
  s.component_id = int_column<Eigen::VectorXi>(r, named_array(r, cells, "component_id"), num_polys);
  s.mu = double_column(r, named_array(r, cells, "mu"), num_polys);
  s.sigma = double_column(r, named_array(r, cells, "sigma"), num_polys);
  s.cp = double_column(r, named_array(r, cells, "cp"), num_polys);
  s.velocity = xyz_rows(r, named_array(r, cells, "velocity"), num_polys);

  const XmlElement& fields = only_child(r, poly, "FieldData");
  const XmlElement& step = named_array(r, fields, "step");
  if (r.int_attribute(step, "NumberOfTuples", 1) != 1) r.fail(step, "FieldData step must hold one value");
  s.step = int_column<Eigen::VectorXi>(r, step, 1)(0);
  const XmlElement& time = named_array(r, fields, "time");
  if (r.int_attribute(time, "NumberOfTuples", 1) != 1) r.fail(time, "FieldData time must hold one value");
  check_components(r, time, 1);
  s.time = r.numbers<double>(time, 1)[0];
  s.body_names = r.strings(named_array(r, fields, "body_names", "Array"));
  s.component_names = r.strings(named_array(r, fields, "component_names", "Array"));
  // Optional: files of other writers, and of versions before it, lack it.
  for (const XmlElement& c : fields.children) {
    const std::string* n = c.attribute("Name");
    if (c.name != "DataArray" || !n || *n != kBodySystemArray) continue;
    const Eigen::VectorXi v = int_column<Eigen::VectorXi>(r, c, 6);
    s.body_system = BodySystemSteps{v(0), v(1), v(2), v(3), v(4), v(5)};
  }
  return s;
}

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries) {
  std::string out;
  out.reserve(256 + entries.size() * 96);
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  out += "  <Collection>\n";
  for (const auto& [time, file] : entries) {
    if (!std::isfinite(time))
      throw IoError("cannot write " + path + ": time " + format_timestep(time) + " of " + file + " is not finite");
    out += "    <DataSet timestep=\"" + format_timestep(time) + "\" group=\"\" part=\"0\" file=\"";
    append_xml_escaped(out, file);
    out += "\"/>\n";
  }
  out += "  </Collection>\n";
  out += "</VTKFile>\n";
  write_file_atomic(path, out);
}

std::vector<std::pair<double, std::string>> read_pvd(const std::string& path) {
  std::string storage;
  const XmlElement root = parse_xml_file(path, storage);
  Reader r{path};
  if (root.name != "VTKFile") r.fail(root, "root element is <" + root.name + ">, expected <VTKFile>");
  const std::string* type = root.attribute("type");
  if (!type || *type != "Collection")
    r.fail(root, "VTKFile type is \"" + (type ? *type : std::string()) + "\", expected \"Collection\"");
  const XmlElement& collection = only_child(r, root, "Collection");
  std::vector<std::pair<double, std::string>> entries;
  for (const XmlElement* dataset : collection.children_named("DataSet")) {
    const std::string* file = dataset->attribute("file");
    if (!file || file->empty()) r.fail(*dataset, "<DataSet> without a file attribute");
    double time = 0.0;  // ParaView's default for a DataSet without timestep
    if (const std::string* text = dataset->attribute("timestep")) {
      const auto [ptr, ec] = std::from_chars(text->data(), text->data() + text->size(), time);
      if (ec != std::errc() || ptr != text->data() + text->size())
        r.fail(*dataset, "timestep=\"" + *text + "\" is not a number");
    }
    entries.emplace_back(time, *file);
  }
  return entries;
}

}  // namespace upanel::snapshot
