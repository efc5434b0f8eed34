// Structural checks of OFF and PLY files before CGAL 5.5 reads them (see the header). Each check
// follows the reader it protects step by step (CGAL/IO/OFF/File_header_OFF_impl.h,
// File_scanner_OFF.h, CGAL/IO/OFF.h; CGAL/IO/PLY/PLY_reader.h, CGAL/IO/PLY.h): where CGAL would
// fail cleanly on its own the check stops and lets it, where CGAL would trust a value it
// cannot, the check names the value.
#include "solver/surface/mesh_file_check.hpp"
#include "common/text.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <string_view>
#include <vector>

namespace upanel::mesh_file {

namespace {

// A file's bytes as they may appear in a message: control and non-ASCII bytes as '?', at most
// 40 characters.
std::string shown(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, 40)) out += (c >= 32 && c < 127) ? c : '?';
  if (s.size() > 40) out += "...";
  return out;
}

std::string number(double v) { return format_sig(v, 15); }

bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }
bool is_alnum(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; }

// A read position in the file's text with the stream operations CGAL's readers use.
struct Cursor {
  std::string_view s;
  std::size_t pos = 0;

  bool at_end() const { return pos >= s.size(); }
  std::size_t remaining() const { return s.size() - std::min(pos, s.size()); }
  // 1-based line of the current position, counted on from the last call (the walks go forward;
  // a step back recounts from the start).
  std::size_t counted = 0;
  long lines_before = 0;
  long line() {
    const std::size_t to = std::min(pos, s.size());
    if (to < counted) counted = 0, lines_before = 0;
    lines_before +=
        static_cast<long>(std::count(s.begin() + static_cast<long>(counted), s.begin() + static_cast<long>(to), '\n'));
    counted = to;
    return 1 + lines_before;
  }
  long line_at(std::size_t p) {
    const std::size_t here = pos;
    pos = p;
    const long l = line();
    pos = here;
    return l;
  }
  bool get(char& c) {
    if (at_end()) return false;
    c = s[pos++];
    return true;
  }
  void skip_line() {
    char c;
    while (get(c) && c != '\n') {
    }
  }
  // `in >> c` (skips white space) repeated while c is '#', skipping the comment's line:
  // CGAL's skip_comment_OFF, then one character.
  bool next_char(char& c) {
    for (;;) {
      while (!at_end() && is_space(s[pos])) ++pos;
      if (!get(c)) return false;
      if (c != '#') return true;
      skip_line();
    }
  }
  // `in >> long long`; false when no integer starts here. Out of range saturates.
  bool integer(long long& v) {
    while (!at_end() && is_space(s[pos])) ++pos;
    std::size_t p = pos;
    bool negative = false;
    if (p < s.size() && (s[p] == '+' || s[p] == '-')) negative = s[p++] == '-';
    const std::size_t digits = p;
    long double value = 0.0L;
    while (p < s.size() && std::isdigit(static_cast<unsigned char>(s[p]))) value = value * 10 + (s[p++] - '0');
    if (p == digits) return false;
    pos = p;
    const long double limit = static_cast<long double>(std::numeric_limits<long long>::max());
    if (value > limit) value = limit;
    v = static_cast<long long>(negative ? -value : value);
    return true;
  }
  std::string_view getline() {
    const std::size_t end = std::min(s.find('\n', pos), s.size());
    const std::string_view l = s.substr(pos, end - pos);
    pos = end + 1;
    return l;
  }
  // A word of the text as `in >> std::string` reads it; false at the end.
  bool word(std::string& w) {
    while (!at_end() && is_space(s[pos])) ++pos;
    if (at_end()) return false;
    const std::size_t start = pos;
    while (!at_end() && !is_space(s[pos])) ++pos;
    w = std::string(s.substr(start, pos - start));
    return true;
  }
  bool bytes(std::size_t n) {
    if (remaining() < n) return false;
    pos += n;
    return true;
  }
};

// The numbers of a line as CGAL's OFF scanner reads them: the text before any '#', then
// `issline >> double` until it fails.
// (One stream for every line: constructing a stream per line was most of the walk's time.)
struct LineNumbers {
  std::istringstream in;
  std::string text;
  std::vector<double> v;
  const std::vector<double>& of(std::string_view line) {
    text.assign(line.substr(0, line.find('#')));
    in.clear();
    in.str(text);
    v.clear();
    for (double d; in >> d;) v.push_back(d);
    return v;
  }
};

// CGAL doubles the declared edge count in an int.
constexpr long long kMaxEdgeCount = 1LL << 30;

}  // namespace

// ---------------------------------------------------------------------------------------------
// OFF

std::string off_problem(std::string_view text) {
  const double size = static_cast<double>(text.size());
  const std::string in_a_file = " in a file of " + number(size) + " bytes";
  Cursor in{text};

  char c;
  if (!in.next_char(c)) return "";  // empty or only comments: CGAL reports it
  std::string keyword(1, c);
  while (keyword.size() < 41 && in.get(c) && is_alnum(c)) keyword += c;
  std::size_t j = 0;
  const bool textures = keyword.compare(0, 2, "ST") == 0;
  if (textures) j = 2;
  const bool colours = j < keyword.size() && keyword[j] == 'C';
  if (colours) ++j;
  const bool normals = j < keyword.size() && keyword[j] == 'N';
  if (normals) ++j;
  const bool homogeneous = j < keyword.size() && keyword[j] == '4';
  if (homogeneous) ++j;
  if (j < keyword.size() && keyword[j] == 'n')
    return "keyword '" + shown(keyword) +
           "' (n-dimensional OFF): expected a 3-D surface (OFF, COFF, NOFF, CNOFF or 4OFF)";
  if (keyword.compare(j, std::string::npos, "OFF") != 0)
    return "first word '" + shown(keyword) + "': expected the keyword OFF (or COFF, NOFF, CNOFF, 4OFF)";
  // CGAL 5.5 reads STOFF texture coordinates at an index it never sets without colours.
  if (textures)
    return "keyword '" + shown(keyword) +
           "' (texture coordinates) is not supported: expected OFF, COFF, NOFF, CNOFF or 4OFF";

  if (!in.next_char(c)) return "";  // no counts: CGAL reports it
  long long vertices = 0, faces = 0, edges = 0;
  if (!std::isdigit(static_cast<unsigned char>(c))) {
    std::string word(1, c);
    while (word.size() < 41 && in.get(c) && is_alnum(c)) word += c;
    if (word != "BINARY")
      return "line " + std::to_string(in.line()) + ": '" + shown(word) +
             "' after the keyword: expected the vertex, face and edge counts (or BINARY)";
    // CGAL 5.5's polygon-soup reader (CGAL/IO/OFF.h) skips the colour count that ends every
    // binary face (Geomview's format, and what CGAL writes): it reads that count as the next
    // face's corner count, so a standard binary OFF file comes back garbled.
    return "binary OFF is not supported (CGAL 5.5's reader misreads its faces): expected a text OFF file, or STL "
           "(ASCII or binary), OBJ or PLY (ASCII or binary)";
  }

  // Text: the counts as CGAL reads them (`in >> int`), then one line per vertex and per face.
  in.pos -= 1;
  const long count_line = in.line();
  if (!in.integer(vertices) || !in.integer(faces) || !in.integer(edges)) return "";  // CGAL reports it
  const std::string header = "line " + std::to_string(count_line) + ": ";
  if (!(vertices >= 0 && static_cast<double>(vertices) <= size / 2.0))
    return header + std::to_string(vertices) + " vertices declared: expected 0 to " + number(std::floor(size / 2.0)) +
           in_a_file;
  if (!(faces >= 0 && static_cast<double>(faces) <= size / 2.0))
    return header + std::to_string(faces) + " faces declared: expected 0 to " + number(std::floor(size / 2.0)) +
           in_a_file;
  if (std::llabs(edges) > kMaxEdgeCount)
    return header + std::to_string(edges) + " edges declared: expected at most " + std::to_string(kMaxEdgeCount);

  // CGAL indexes a line's numbers for the normal and colour without checking there are enough,
  // and once one vertex (face) has a colour it reads one for every later vertex (face), even
  // past the end of the file: every line must be complete and all colours alike.
  const std::size_t point = homogeneous ? 4 : 3;
  const std::size_t before_colour = point + (normals ? point : 0);
  const std::string layout = std::string(homogeneous ? "x y z w" : "x y z") +
                             (normals ? (homogeneous ? " nx ny nz nw" : " nx ny nz") : "") +
                             (colours ? " [r g b [a]]" : "");
  // What is wrong with a line's n colour numbers, "" when nothing.
  auto colour_problem = [&](std::size_t n, std::ptrdiff_t& first) -> std::string {
    if (!colours) return "";
    if (n != 0 && n != 3 && n != 4) return ": " + std::to_string(n) + " colour numbers: expected none, 3 or 4 (COFF)";
    if (first < 0) first = static_cast<std::ptrdiff_t>(n);
    if (static_cast<std::ptrdiff_t>(n) != first)
      return ": " + std::to_string(n) + " colour numbers where the first has " + std::to_string(first) +
             ": expected the same on every line (COFF)";
    return "";
  };
  LineNumbers numbers;
  std::ptrdiff_t vertex_colour = -1, face_colour = -1;
  // The next vertex or face line as CGAL reads it (skip_comment_OFF, then getline): false at
  // the end of the file; `start` is where it begins, for a message.
  auto next_line = [&](std::size_t& start, std::string_view& line) {
    if (!in.next_char(c)) return false;
    start = --in.pos;
    line = in.getline();
    return true;
  };
  auto ends_after = [&](long long read, long long declared, const char* what) {
    return "the file ends after " + std::to_string(read) + " of the " + std::to_string(declared) + " " + what +
           " declared on line " + std::to_string(count_line) + " (truncated file?)";
  };
  std::size_t start = 0;
  std::string_view line;
  for (long long v = 0; v < vertices; ++v) {
    if (!next_line(start, line)) return ends_after(v, vertices, "vertices");
    const auto where = [&] {
      return "line " + std::to_string(in.line_at(start)) + " (vertex " + std::to_string(v) + ")";
    };
    const std::vector<double>& x = numbers.of(line);
    if (x.size() < before_colour) return where() + ": " + std::to_string(x.size()) + " numbers: expected " + layout;
    for (std::size_t k = 0; k < point; ++k)
      if (!std::isfinite(x[k])) return where() + ": coordinate " + number(x[k]) + ": expected a finite number";
    if (homogeneous && x[3] == 0.0) return where() + ": homogeneous coordinate w = 0: expected w != 0";
    if (std::string why = colour_problem(x.size() - before_colour, vertex_colour); !why.empty()) return where() + why;
  }
  for (long long f = 0; f < faces; ++f) {
    if (!next_line(start, line)) return ends_after(f, faces, "faces");
    const auto where = [&] {
      return "line " + std::to_string(in.line_at(start)) + " (face " + std::to_string(f) + ")";
    };
    const std::vector<double>& e = numbers.of(line);
    if (e.empty()) return where() + ": no numbers: expected the corner count and the vertex indices";
    if (!(e[0] >= 0.0 && e[0] <= size / 2.0))
      return where() + ": " + number(e[0]) + " corners: expected 0 to " + number(std::floor(size / 2.0)) + in_a_file;
    const auto corners = static_cast<std::size_t>(e[0]);
    if (e.size() < corners + 1)
      return where() + ": " + std::to_string(e.size() - 1) + " vertex indices: expected the " +
             std::to_string(corners) + " its corner count says";
    for (std::size_t k = 1; k <= corners; ++k)
      if (!(e[k] >= 0.0 && e[k] < static_cast<double>(vertices)))
        return where() + " corner " + std::to_string(k - 1) + ": vertex index " + number(e[k]) + ": expected 0 to " +
               std::to_string(vertices - 1);
    if (std::string why = colour_problem(e.size() - 1 - corners, face_colour); !why.empty()) return where() + why;
  }
  return "";
}

// ---------------------------------------------------------------------------------------------
// PLY

namespace {

// Bytes of a PLY scalar type in a binary file, 0 for an unknown type.
std::size_t ply_type_size(const std::string& t) {
  if (t == "char" || t == "int8" || t == "uchar" || t == "uint8") return 1;
  if (t == "short" || t == "int16" || t == "ushort" || t == "uint16") return 2;
  if (t == "int" || t == "int32" || t == "uint" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

bool ply_float_type(const std::string& t) { return t == "float" || t == "float32" || t == "double" || t == "float64"; }

bool ply_signed_type(const std::string& t) {
  return t == "char" || t == "int8" || t == "short" || t == "int16" || t == "int" || t == "int32";
}

// Largest value of a PLY integer type.
double ply_type_max(const std::string& t) {
  const std::size_t bytes = ply_type_size(t);
  return std::ldexp(1.0, static_cast<int>(8 * bytes) - (ply_signed_type(t) ? 1 : 0)) - 1.0;
}

// A word of an ASCII PLY body that `>>` reads whole as a value of the type: an optional sign and
// digits for an integer type, what strtod reads to its end for float and double.
bool ascii_value(const std::string& w, const std::string& type) {
  if (ply_float_type(type)) {
    char* end = nullptr;
    (void)std::strtod(w.c_str(), &end);
    return end != w.c_str() && *end == '\0';
  }
  std::size_t k = (!w.empty() && (w[0] == '+' || w[0] == '-')) ? 1 : 0;
  if (k == w.size()) return false;
  for (; k < w.size(); ++k)
    if (!std::isdigit(static_cast<unsigned char>(w[k]))) return false;
  return true;
}

struct PlyProperty {
  std::string name;
  std::string type;       // scalar type, or the item type of a list
  std::string list_size;  // the count's type of a list, "" for a scalar
};

struct PlyElement {
  std::string name;
  double count = 0.0;
  std::vector<PlyProperty> properties;
};

const char* const kPlyTypes = "char, uchar, short, ushort, int, uint, float, double (or int8 ... float64)";

}  // namespace

std::string ply_problem(std::string_view text) {
  const double size = static_cast<double>(text.size());
  const std::string in_a_file = " in a file of " + number(size) + " bytes";
  Cursor in{text};

  // Header, line by line as CGAL reads it (getline, then words).
  enum class Format { ascii, little_endian, big_endian } format = Format::ascii;
  std::vector<PlyElement> elements;
  bool end_header = false;
  for (long line = 1; !in.at_end(); ++line) {
    std::istringstream words{std::string(in.getline())};
    const std::string at = "line " + std::to_string(line) + ": ";
    std::string keyword;
    if (line == 1) {
      if (!(words >> keyword) || keyword != "ply") return "";  // CGAL reports the missing signature
      continue;
    }
    if (line == 2) {
      std::string tag, name;
      if (!(words >> tag >> name)) return "";
      if (name == "ascii")
        format = Format::ascii;
      else if (name == "binary_little_endian")
        format = Format::little_endian;
      else if (name == "binary_big_endian")
        format = Format::big_endian;
      else
        return "";  // CGAL reports the unknown format
      continue;
    }
    if (!(words >> keyword)) return "";  // CGAL rejects an empty header line
    if (keyword == "end_header") {
      end_header = true;
      break;
    }
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "element") {
      PlyElement e;
      std::string count;
      if (!(words >> e.name >> count)) return "";
      // Every item needs at least one byte of the file (CGAL loops over the declared count
      // even past the end of the data).
      char* end = nullptr;
      e.count = std::strtod(count.c_str(), &end);
      if (!(end != count.c_str() && e.count >= 0.0 && e.count <= size))
        return at + "element '" + shown(e.name) + "' count '" + shown(count) + "': expected 0 to " + number(size) +
               in_a_file;
      elements.push_back(e);
      continue;
    }
    if (keyword == "property") {
      PlyProperty p;
      if (!(words >> p.type)) return "";
      if (p.type == "list") {
        if (!(words >> p.list_size >> p.type >> p.name)) return "";
        if (ply_type_size(p.list_size) == 0 || ply_float_type(p.list_size))
          return at + "list count type '" + shown(p.list_size) + "': expected char, uchar, short, ushort, int or uint";
      } else if (!(words >> p.name)) {
        return "";
      }
      if (ply_type_size(p.type) == 0) return at + "property type '" + shown(p.type) + "': expected one of " + kPlyTypes;
      if (elements.empty())
        return at + "property '" + shown(p.name) + "' before any element: expected 'element <name> <count>' first";
      const std::string& owner = elements.back().name;
      // CGAL reads vertex coordinates through a cast to float or double, halfedge ends
      // through a cast to unsigned int; any other type is a null pointer dereferenced.
      if ((owner == "vertex" || owner == "vertices") && (p.name == "x" || p.name == "y" || p.name == "z") &&
          (!p.list_size.empty() || !ply_float_type(p.type)))
        return at + "vertex coordinate '" + p.name + "' of type '" + (p.list_size.empty() ? "" : "list ") + p.type +
               "': expected float or double";
      if (owner == "halfedge" && (p.name == "source" || p.name == "target") &&
          (!p.list_size.empty() || (p.type != "uint" && p.type != "uint32")))
        return at + "halfedge '" + p.name + "' of type '" + (p.list_size.empty() ? "" : "list ") + p.type +
               "': expected uint";
      elements.back().properties.push_back(p);
      continue;
    }
    const bool data = std::isdigit(static_cast<unsigned char>(keyword[0])) || keyword[0] == '-' || keyword[0] == '.';
    return at + "'" + shown(keyword) + "': expected element, property, comment, obj_info or end_header" +
           (data ? " (is the end_header line missing?)" : "");
  }
  // Without it CGAL reads the elements from the end of the file, into uninitialised counts.
  if (!end_header) return "the header has no 'end_header' line (truncated or garbled file?)";

  // Data: CGAL reads every element in order, and a list's items after resizing to its count.
  for (const PlyElement& e : elements) {
    for (double item = 0; item < e.count; ++item) {
      const auto where = [&] { return "element '" + shown(e.name) + "' item " + number(item); };
      for (const PlyProperty& p : e.properties) {
        if (format == Format::ascii) {
          std::string w;
          if (!in.word(w)) return "";  // CGAL reports the missing value
          // CGAL reads a value with `>>`, which stops inside a word like "3.5" read as an int
          // and reads the rest as the next value: the walk would lose step with it.
          const std::string& value_type = p.list_size.empty() ? p.type : p.list_size;
          if (!ascii_value(w, value_type))
            return "line " + std::to_string(in.line()) + " (" + where() + "): value '" + shown(w) + "' of property '" +
                   shown(p.name) + "' (" + value_type + "): expected " +
                   (ply_float_type(value_type) ? "a number" : "an integer");
          if (p.list_size.empty()) continue;
          const double count = std::strtod(w.c_str(), nullptr);
          if (!(count >= 0.0 && count <= ply_type_max(p.list_size) &&
                count <= static_cast<double>(in.remaining()) / 2.0))
            return "line " + std::to_string(in.line()) + " (" + where() + "): list '" + p.name + "' of " + shown(w) +
                   " values: expected 0 to " +
                   number(std::min(ply_type_max(p.list_size), std::floor(static_cast<double>(in.remaining()) / 2.0))) +
                   " (" + p.list_size + " count, " + number(static_cast<double>(in.remaining())) + " bytes left)";
          for (double k = 0; k < count; ++k) {
            if (!in.word(w)) return "";
            if (!ascii_value(w, p.type))
              return "line " + std::to_string(in.line()) + " (" + where() + "): value '" + shown(w) + "' in list '" +
                     shown(p.name) + "' (" + p.type + "): expected " +
                     (ply_float_type(p.type) ? "a number" : "an integer");
          }
          continue;
        }
        const std::size_t item_bytes = ply_type_size(p.type);
        if (p.list_size.empty()) {
          if (!in.bytes(item_bytes)) return where() + ": the file ends inside it (truncated file?)";
          continue;
        }
        const std::size_t count_bytes = ply_type_size(p.list_size);
        if (in.remaining() < count_bytes) return where() + ": the file ends inside it (truncated file?)";
        std::uint64_t u = 0;
        for (std::size_t k = 0; k < count_bytes; ++k) {
          const std::size_t byte = format == Format::big_endian ? k : count_bytes - 1 - k;
          u = (u << 8) | static_cast<unsigned char>(text[in.pos + byte]);
        }
        in.pos += count_bytes;
        double count = static_cast<double>(u);
        if (ply_signed_type(p.list_size) && u >= (std::uint64_t{1} << (8 * count_bytes - 1)))
          count -= std::ldexp(1.0, static_cast<int>(8 * count_bytes));
        const double left = static_cast<double>(in.remaining()) / static_cast<double>(item_bytes);
        if (!(count >= 0.0 && count <= left))
          return where() + ": list '" + p.name + "' of " + number(count) + " values: expected 0 to " +
                 number(std::floor(left)) + " (the " + number(static_cast<double>(in.remaining())) + " bytes left)";
        in.pos += static_cast<std::size_t>(count) * item_bytes;
      }
    }
  }
  return "";
}

}  // namespace upanel::mesh_file
