#include "iad/io/csv_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using iad::io::parse_log;
using iad::io::ReadOptions;

TEST(CsvLog, ReadsColumnsByNameInAnyOrder) {
  const auto t = parse_log("x_force, time ,x_position\n1.5,0,0.25\n-2,0.002,0.5\n", "a.csv");
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_EQ(t->rows(), 2u);
  EXPECT_DOUBLE_EQ(t->column("time")[1], 0.002);
  EXPECT_DOUBLE_EQ(t->column("x_force")[1], -2.0);
  EXPECT_DOUBLE_EQ(t->column("x_position")[0], 0.25);
}

TEST(CsvLog, AcceptsNanAndInfAsData) {
  const auto t = parse_log("time,x_force\n0,nan\n0.002,-inf\n0.004,+1e3\r\n", "a.csv");
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_TRUE(std::isnan(t->column("x_force")[0]));
  EXPECT_EQ(t->column("x_force")[1], -INFINITY);
  EXPECT_EQ(t->column("x_force")[2], 1000.0);
}

TEST(CsvLog, MissingColumnNamesColumnAndFile) {
  ReadOptions o;
  o.required = {"time", "y_force"};
  const auto t = parse_log("time,x_force\n0,1\n", "log.csv", o);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("log.csv"), std::string::npos);
  EXPECT_NE(t.error().message.find("'y_force'"), std::string::npos);
}

TEST(CsvLog, NonNumericCellNamesLineAndColumn) {
  const auto t = parse_log("time,x_force\n0,1\n0.002,abc\n", "log.csv");
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("log.csv:3:2"), std::string::npos) << t.error().message;
  EXPECT_NE(t.error().message.find("x_force"), std::string::npos);
}

TEST(CsvLog, RejectsTimeNotIncreasing) {
  const auto t = parse_log("time,x_force\n0,1\n0.002,1\n0.002,1\n", "log.csv");
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("log.csv:4:1"), std::string::npos) << t.error().message;
  EXPECT_NE(t.error().message.find("not increasing"), std::string::npos);
}

TEST(CsvLog, RejectsWrongPeriod) {
  ReadOptions o;
  o.period = 0.002;
  EXPECT_TRUE(parse_log("time,a\n0,1\n0.002,1\n0.004,1\n", "p.csv", o));
  const auto t = parse_log("time,a\n0,1\n0.002,1\n0.005,1\n", "p.csv", o);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("p.csv:4:1"), std::string::npos) << t.error().message;
  EXPECT_NE(t.error().message.find("period"), std::string::npos);
}

TEST(CsvLog, RejectsRaggedRowsEmptyFilesAndDuplicateNames) {
  EXPECT_FALSE(parse_log("time,a\n0,1,2\n", "r.csv"));
  EXPECT_FALSE(parse_log("", "e.csv"));
  EXPECT_FALSE(parse_log("time,a\n", "h.csv"));
  EXPECT_FALSE(parse_log("time,a,a\n0,1,2\n", "d.csv"));
  EXPECT_FALSE(parse_log("time,,a\n0,1,2\n", "d.csv"));
}

TEST(CsvLog, WriterRoundTripsFullPrecision) {
  const auto path = std::filesystem::path(IAD_BINARY_DIR) / "csv_roundtrip_test.csv";
  {
    auto w = iad::io::LogWriter::open(path, {"time", "x_force"});
    ASSERT_TRUE(w);
    const double r1[] = {0.1, 1.0 / 3.0};
    const double r2[] = {0.2, -1e-300};
    w->row(r1);
    w->row(r2);
    ASSERT_TRUE(w->close());
  }
  const auto t = iad::io::read_log(path);
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_EQ(t->column("x_force")[0], 1.0 / 3.0);
  EXPECT_EQ(t->column("x_force")[1], -1e-300);
  EXPECT_EQ(t->column("time")[1], 0.2);
  std::filesystem::remove(path);
}

TEST(CsvLog, UnreadableFileIsIoError) {
  const auto t = iad::io::read_log("/nonexistent/dir/x.csv");
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().code, iad::ErrorCode::IoError);
}
