// Reference curves that ship inside the repository (cases/*/), read strictly for the tests.
#pragma once

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace upanel::testing {

/// The exact Wagner function phi(s) (Garrick, NACA Report 629), the table cases/03_wagner ships.
inline std::filesystem::path wagner_csv() {
  return std::filesystem::path(UPANEL_SOURCE_DIR) / "cases" / "03_wagner" / "wagner.csv";
}

/// y(x) from two columns of a CSV file, linear between rows and constant beyond the ends.
class ReferenceTable {
 public:
  /// Reads columns `x_column` and `y_column` (by header name) of `path`; `#` lines are comments.
  /// Throws std::runtime_error naming file, line and column when the file is missing or a cell
  /// is not a number, so a broken reference fails the test with a message instead of crashing it.
  ReferenceTable(const std::filesystem::path& path, std::string_view x_column, std::string_view y_column) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path.string() + ": cannot open the reference table");
    std::string line;
    int line_no = 0, xi = -1, yi = -1;
    while (std::getline(in, line)) {
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty() || line[0] == '#') continue;
      const std::vector<std::string_view> cells = split(line);
      if (xi < 0) {
        for (std::size_t i = 0; i < cells.size(); ++i) {
          if (cells[i] == x_column) xi = static_cast<int>(i);
          if (cells[i] == y_column) yi = static_cast<int>(i);
        }
        if (xi < 0 || yi < 0)
          throw std::runtime_error(path.string() + ":" + std::to_string(line_no) + ": header '" + line +
                                   "' lacks column '" + std::string(xi < 0 ? x_column : y_column) + "'");
        continue;
      }
      x_.push_back(number(cells, xi, path, line_no));
      y_.push_back(number(cells, yi, path, line_no));
      if (x_.size() > 1 && !(x_.back() > x_[x_.size() - 2]))
        throw std::runtime_error(path.string() + ":" + std::to_string(line_no) + ": column '" + std::string(x_column) +
                                 "' must increase");
    }
    if (x_.size() < 2) throw std::runtime_error(path.string() + ": fewer than two data rows");
  }

  [[nodiscard]] double operator()(double x) const {
    const auto it = std::upper_bound(x_.begin(), x_.end(), x);
    const std::size_t i = std::clamp<std::size_t>(static_cast<std::size_t>(it - x_.begin()), 1, x_.size() - 1);
    const double u = std::clamp((x - x_[i - 1]) / (x_[i] - x_[i - 1]), 0.0, 1.0);
    return y_[i - 1] + u * (y_[i] - y_[i - 1]);
  }
  [[nodiscard]] std::size_t size() const { return x_.size(); }

 private:
  static std::vector<std::string_view> split(std::string_view line) {
    std::vector<std::string_view> cells;
    for (std::size_t start = 0;;) {
      const std::size_t comma = line.find(',', start);
      cells.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
      if (comma == std::string_view::npos) return cells;
      start = comma + 1;
    }
  }
  static double number(const std::vector<std::string_view>& cells, int column, const std::filesystem::path& path,
                       int line_no) {
    const auto where = [&] { return path.string() + ":" + std::to_string(line_no) + ":" + std::to_string(column + 1); };
    if (static_cast<std::size_t>(column) >= cells.size()) throw std::runtime_error(where() + ": missing cell");
    const std::string_view cell = cells[static_cast<std::size_t>(column)];
    double v = 0.0;
    const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
    if (ec != std::errc() || end != cell.data() + cell.size())
      throw std::runtime_error(where() + ": '" + std::string(cell) + "' is not a number");
    return v;
  }

  std::vector<double> x_, y_;
};

}  // namespace upanel::testing
