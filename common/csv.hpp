// The one CSV reader: RFC 4180 fields, line and column of every cell, strict numbers.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "common/errors.hpp"

namespace upanel {

/// Malformed CSV (an unclosed quote, text after a closing quote, a cell that is not a number),
/// with the file, line and column in its problem.
class CsvError : public InputError {
 public:
  using InputError::InputError;
};

/// One data row: its cells as text and where each begins.
struct CsvRow {
  int line = 0;                    ///< 1-based line in the file
  std::vector<std::string> cells;  ///< unquoted, "" inside quotes read as "
  std::vector<int> columns;        ///< 1-based character column where each cell begins
  bool terminated = true;          ///< false for a last line without '\n' (an append cut short)
};

struct CsvOptions {
  bool header = true;       ///< the first row read is the header
  bool comments = true;     ///< skip lines whose first character is '#'
  bool trim_spaces = true;  ///< strip spaces and tabs around unquoted cells
  bool skip_blank = true;   ///< skip blank lines (else they are rows of one empty cell)
};

/// A CSV file read whole (RFC 4180 quoting; a field holds no line break).
struct CsvTable {
  std::string source;               ///< file name for messages
  int header_line = 0;              ///< 0 when there is no header
  std::vector<std::string> header;  ///< column names
  std::vector<int> header_columns;  ///< 1-based character column where each name begins
  std::vector<CsvRow> rows;

  /// Index of the header column `name`, or -1.
  [[nodiscard]] int column(std::string_view name) const;
  /// The number in cell `column` of `row`, read by parse_number. Throws CsvError naming the
  /// file, line, column and the header name (or `what`) when it is missing or not a number.
  [[nodiscard]] double number(const CsvRow& row, int column, std::string_view what = {}) const;
  /// "FILE:LINE:COLUMN" of a cell (for messages of the caller's own checks).
  [[nodiscard]] InputProblem problem_at(const CsvRow& row, int column, std::string message) const;
};

/// Parses CSV text; `source` names it in messages. Throws CsvError for malformed quoting.
[[nodiscard]] CsvTable parse_csv(std::string_view text, std::string source, const CsvOptions& options = {});

/// Reads and parses a CSV file (read_file's IoError when it cannot be read).
[[nodiscard]] CsvTable read_csv(const std::string& path, const CsvOptions& options = {});

/// A whole cell as a double: decimal or scientific notation with an optional sign, "nan",
/// "inf", "-inf", surrounded by optional spaces; false for anything else ("1,5", "3 m", "").
[[nodiscard]] bool parse_number(std::string_view text, double& value);

/// `text` as one CSV field: quoted (with "" for ") when it holds a comma, a quote, a line
/// break or leading/trailing spaces (an empty field stays empty).
[[nodiscard]] std::string csv_field(std::string_view text);

}  // namespace upanel
