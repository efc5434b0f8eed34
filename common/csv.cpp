// The one CSV reader of the project.
#include "common/csv.hpp"

#include <charconv>
#include <cmath>

#include "common/file_io.hpp"

namespace upanel {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t'; }

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Splits one line into `row` (cells and their columns); throws CsvError on bad quoting.
void split_line(std::string_view line, const std::string& source, const CsvOptions& options, CsvRow& row) {
  std::size_t i = 0;
  for (;;) {
    std::size_t start = i;
    if (options.trim_spaces)
      while (start < line.size() && is_space(line[start])) ++start;
    std::string cell;
    if (start < line.size() && line[start] == '"') {
      const int quote_column = static_cast<int>(start) + 1;
      i = start + 1;
      for (;;) {
        if (i >= line.size())
          throw CsvError(InputProblem{source, row.line, quote_column, "", "the quote opened here is not closed"});
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            cell += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        cell += line[i++];
      }
      std::size_t after = i;
      if (options.trim_spaces)
        while (after < line.size() && is_space(line[after])) ++after;
      if (after < line.size() && line[after] != ',')
        throw CsvError(InputProblem{source, row.line, static_cast<int>(after) + 1, "",
                                    "text after a closing quote; expected ',' or the end of the line"});
      i = after;
      row.columns.push_back(quote_column);
    } else {
      const std::size_t comma = line.find(',', i);
      const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
      const std::string_view raw = line.substr(i, end - i);
      cell.assign(options.trim_spaces ? trimmed(raw) : raw);
      row.columns.push_back(static_cast<int>(options.trim_spaces ? start : i) + 1);
      i = end;
    }
    row.cells.push_back(std::move(cell));
    if (i >= line.size()) return;
    ++i;  // the comma
  }
}

}  // namespace

int CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

InputProblem CsvTable::problem_at(const CsvRow& row, int column, std::string message) const {
  const bool has = column >= 0 && static_cast<std::size_t>(column) < row.columns.size();
  const std::string name = column >= 0 && static_cast<std::size_t>(column) < header.size()
                               ? "column '" + header[static_cast<std::size_t>(column)] + "'"
                               : "column " + std::to_string(column + 1);
  return InputProblem{source, row.line, has ? row.columns[static_cast<std::size_t>(column)] : 0, name,
                      std::move(message)};
}

double CsvTable::number(const CsvRow& row, int column, std::string_view what) const {
  auto fail = [&](const std::string& message) {
    InputProblem p = problem_at(row, column, message);
    if (!what.empty()) p.field = std::string(what);
    throw CsvError(std::move(p));
  };
  if (column < 0 || static_cast<std::size_t>(column) >= row.cells.size())
    fail("missing: the row has " + std::to_string(row.cells.size()) + " cell(s)" +
         (header.empty() ? std::string() : ", the header " + std::to_string(header.size())));
  double v = 0.0;
  const std::string& cell = row.cells[static_cast<std::size_t>(column)];
  if (!parse_number(cell, v)) fail("'" + cell + "' is not a number");
  return v;
}

CsvTable parse_csv(std::string_view text, std::string source, const CsvOptions& options) {
  CsvTable table;
  table.source = std::move(source);
  std::size_t start = 0;
  int line_no = 0;
  bool want_header = options.header;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    const bool terminated = end != std::string_view::npos;
    if (!terminated) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (options.skip_blank && trimmed(line).empty()) continue;
    if (options.comments && !line.empty() && line.front() == '#') continue;
    CsvRow row;
    row.line = line_no;
    row.terminated = terminated;
    split_line(line, table.source, options, row);
    if (want_header) {
      table.header = std::move(row.cells);
      table.header_columns = std::move(row.columns);
      table.header_line = line_no;
      want_header = false;
      continue;
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

CsvTable read_csv(const std::string& path, const CsvOptions& options) {
  return parse_csv(read_file(path), path, options);
}

bool parse_number(std::string_view text, double& value) {
  text = trimmed(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.front() == '+') return false;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  // from_chars reports out-of-range (e.g. 1e999) as an error; those are not our numbers.
  return ec == std::errc() && ptr == text.data() + text.size();
}

std::string csv_field(std::string_view text) {
  const bool quote = !text.empty() && (text.find_first_of(",\"\r\n") != std::string_view::npos || text.front() == ' ' ||
                                       text.back() == ' ');
  if (!quote) return std::string(text);
  std::string q = "\"";
  for (const char ch : text) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

}  // namespace upanel
