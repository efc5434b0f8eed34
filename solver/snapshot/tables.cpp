// sections.csv and probes.csv: their columns written once, for the writer and the reader.
#include "solver/snapshot/tables.hpp"

#include "common/csv.hpp"
#include "common/errors.hpp"
#include "common/file_io.hpp"
#include "common/text.hpp"

namespace upanel::snapshot {

const std::vector<std::string>& section_columns() {
  static const std::vector<std::string> columns{"step", "time", "body", "strip", "y", "chord", "Cl", "Cd", "Cm"};
  return columns;
}

void append_sections(RunDirectoryWriter& writer, const std::vector<SectionRow>& rows) {
  if (rows.empty()) return;
  std::vector<std::vector<std::string>> cells;
  cells.reserve(rows.size());
  for (const SectionRow& s : rows)
    cells.push_back({std::to_string(s.step), format_exact(s.time), s.body, std::to_string(s.strip), format_exact(s.y),
                     format_exact(s.chord), format_exact(s.cl), format_exact(s.cd), format_exact(s.cm)});
  writer.append_table(kSectionsFile, section_columns(), cells);
}

std::vector<SectionRow> read_sections(const std::string& path) {
  CsvTable csv;
  try {
    csv = read_csv(path);
  } catch (const CsvError& e) {
    throw IoError(e.what());
  }
  if (csv.header_line == 0) throw IoError(path + ": empty file, expected a header");
  const std::vector<std::string>& wanted = section_columns();
  std::vector<int> at;
  for (const std::string& w : wanted) {
    const int c = csv.column(w);
    if (c < 0) throw IoError(path + ":" + std::to_string(csv.header_line) + ": no column \"" + w + "\" in the header");
    at.push_back(c);
  }
  std::vector<SectionRow> rows;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const CsvRow& f = csv.rows[i];
    if (f.cells.size() != csv.header.size()) {
      // A row cut short by a kill is the last line (the table is appended, like loads.csv).
      if (i + 1 == csv.rows.size()) break;
      throw IoError(path + ":" + std::to_string(f.line) + ": " + std::to_string(f.cells.size()) + " values, expected " +
                    std::to_string(csv.header.size()) + " (as in the header)");
    }
    double v[9] = {};
    try {
      for (std::size_t k = 0; k < wanted.size(); ++k)
        if (k != 2) v[k] = csv.number(f, at[k]);
    } catch (const CsvError& e) {
      throw IoError(e.what());
    }
    SectionRow r;
    r.step = static_cast<int>(v[0]);
    r.time = v[1];
    r.body = f.cells[static_cast<std::size_t>(at[2])];
    r.strip = static_cast<int>(v[3]);
    r.y = v[4];
    r.chord = v[5];
    r.cl = v[6];
    r.cd = v[7];
    r.cm = v[8];
    rows.push_back(std::move(r));
  }
  return rows;
}

void append_probes(RunDirectoryWriter& writer, double time, const std::vector<std::string>& names,
                   const std::vector<double>& cp) {
  if (cp.empty()) return;
  std::vector<std::string> header{"time"}, row{format_exact(time)};
  for (std::size_t p = 0; p < cp.size(); ++p) {
    header.push_back(names[p] + ".Cp");
    row.push_back(format_exact(cp[p]));
  }
  writer.append_table(kProbesFile, header, {row});
}

LoadsTable read_probes(const std::string& path) { return read_loads_csv(path); }

}  // namespace upanel::snapshot
