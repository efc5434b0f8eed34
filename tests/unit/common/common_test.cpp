// The ground floor: numbers as text, the CSV reader, the error hierarchy's exit codes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "common/csv.hpp"
#include "common/errors.hpp"
#include "common/text.hpp"

namespace upanel {
namespace {

std::string message_of(const std::string& csv, int column) {
  try {
    const CsvTable t = parse_csv(csv, "ref.csv");
    (void)t.number(t.rows.back(), column);
  } catch (const CsvError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Text, ShortestRoundTripAndNoNegativeZeroForPeople) {
  EXPECT_EQ(format_exact(0.1), "0.1");
  EXPECT_EQ(format_exact(-0.0), "-0") << "data files keep the sign of zero (bit-exact round trip)";
  EXPECT_EQ(format_number(-0.0), "0") << "what people read never shows -0";
  EXPECT_EQ(format_number(1e-5), "1e-05");
  EXPECT_EQ(format_number(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(format_number(-std::numeric_limits<double>::infinity()), "-inf");
  for (const double v : {1.0 / 3.0, 2.0 / 3.0, 1e300, 5e-324, -123.456e-7}) {
    double back = 0.0;
    ASSERT_TRUE(parse_number(format_exact(v), back));
    EXPECT_EQ(back, v) << format_exact(v);
  }
}

TEST(Text, SignificantDigitsAsPrintf) {
  EXPECT_EQ(format_sig(1.0 / 3.0), "0.333333");
  EXPECT_EQ(format_sig(1.5e6), "1.5e+06");
  EXPECT_EQ(format_sig(-0.0), "0");
  EXPECT_EQ(format_sig(123456789.0, 15), "123456789");
  EXPECT_EQ(format_vector(Eigen::Vector3d(1, -0.0, 2.5)), "[1, 0, 2.5]");
  EXPECT_EQ(utc_now().size(), std::string("2026-12-21T17:32:44Z").size());
}

TEST(Text, FixedDecimalsAsPrintfWithoutNegativeZero) {
  EXPECT_EQ(format_fixed(12.5, 5), "12.50000");
  EXPECT_EQ(format_fixed(-2.25, 1), "-2.2");  // round half to even, as printf
  EXPECT_EQ(format_fixed(-0.0000001, 6), "0.000000");
  EXPECT_EQ(format_fixed(-0.0, 1), "0.0");
  EXPECT_EQ(format_fixed(3.7, 0), "4");
}

TEST(Csv, SplitsQuotedFieldsAndRecordsLinesAndColumns) {
  const CsvTable t = parse_csv("# provenance\nname,\"t [s], x\"\n\na,\"b, c\",\"d \"\"e\"\"\"\r\n 1 , 2\n", "f.csv");
  EXPECT_EQ(t.header, (std::vector<std::string>{"name", "t [s], x"}));
  EXPECT_EQ(t.header_line, 2);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].line, 4);
  EXPECT_EQ(t.rows[0].cells, (std::vector<std::string>{"a", "b, c", "d \"e\""}));
  EXPECT_EQ(t.rows[0].columns, (std::vector<int>{1, 3, 10}));
  EXPECT_EQ(t.rows[1].cells, (std::vector<std::string>{"1", "2"})) << "spaces around unquoted cells are trimmed";
  EXPECT_EQ(t.rows[1].columns, (std::vector<int>{2, 6}));
  EXPECT_EQ(t.column("t [s], x"), 1);
  EXPECT_EQ(t.column("nope"), -1);
}

TEST(Csv, BadCellsNameFileLineColumnAndHeader) {
  EXPECT_EQ(message_of("s,phi\n0,0.5\n0.1,abc\n", 1), "ref.csv:3:5: column 'phi': 'abc' is not a number");
  EXPECT_EQ(message_of("s,phi\n0\n", 1), "ref.csv:2: column 'phi': missing: the row has 1 cell(s), the header 2");
  try {
    (void)parse_csv("a,b\n1,\"2\n", "q.csv");
    FAIL() << "an unclosed quote is an error";
  } catch (const CsvError& e) {
    EXPECT_EQ(std::string(e.what()), "q.csv:2:3: the quote opened here is not closed");
    EXPECT_EQ(e.exit_code(), ExitCode::BadInput);
  }
}

TEST(Csv, NumbersAreWholeCells) {
  double v = 0.0;
  EXPECT_TRUE(parse_number(" +1.5e3 ", v));
  EXPECT_EQ(v, 1500.0);
  EXPECT_TRUE(parse_number("-inf", v));
  EXPECT_TRUE(std::isinf(v));
  EXPECT_TRUE(parse_number("nan", v));
  for (const char* bad : {"", "1,5", "3 m", "0x10", "1e999", "--1", "++1"}) EXPECT_FALSE(parse_number(bad, v)) << bad;
}

TEST(Csv, FieldsAreQuotedOnlyWhenNeeded) {
  EXPECT_EQ(csv_field("wing.CL"), "wing.CL");
  EXPECT_EQ(csv_field("t [s], x"), "\"t [s], x\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field(""), "");
}

TEST(Errors, EveryCategoryCarriesItsExitCode) {
  EXPECT_EQ(InputError("x").exit_code(), ExitCode::BadInput);
  EXPECT_EQ(IoError("x").exit_code(), ExitCode::IoError);
  EXPECT_EQ(RunError("x").exit_code(), ExitCode::RunFailed);
  EXPECT_EQ(InternalError("x").exit_code(), ExitCode::Internal);
  const InputError two(
      {InputProblem{"a.yaml", 3, 7, "time.dt", "got -1, expected > 0"}, InputProblem{"", 0, 0, "--set", "bad"}});
  EXPECT_EQ(std::string(two.what()), "a.yaml:3:7: time.dt: got -1, expected > 0\n--set: bad");
}

}  // namespace
}  // namespace upanel

TEST(Text, ClosestSuggestsNearMissesOnly) {
  const std::vector<std::string> keys{"radius", "far_field_ratio", "--set", "--out", "run", "render"};
  EXPECT_EQ(upanel::closest("raduis", keys), "radius");              // one transposition
  EXPECT_EQ(upanel::closest("RADIUS", keys), "radius");              // case-insensitive
  EXPECT_EQ(upanel::closest("far_field", keys), "far_field_ratio");  // clipped word
  EXPECT_EQ(upanel::closest("--sett", keys), "--set");               // extended option
  EXPECT_EQ(upanel::closest("runn", keys), "run");
  EXPECT_EQ(upanel::closest("rendr", keys), "render");
  EXPECT_EQ(upanel::closest("velocity", keys), "");  // nothing close: no guess
  EXPECT_EQ(upanel::closest("x", {}), "");
}
