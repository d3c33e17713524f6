// CsvRecordWriter: header from the X-macro (docs/design.md §10 column order), full-precision rows, write
// errors.
#include <doctest/doctest.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include "bikesim/ipc/csv_record_writer.hpp"
#include "ring_test_support.hpp"

using namespace bikesim;
using namespace bikesim::ipc;

TEST_CASE("CSV header starts with the docs/design.md §10 schema and lists every field") {
  const std::string h = CsvRecordWriter::header();
  CHECK(
      h.rfind(
          "t_s,cycle,v_mps,psi_rad,phi_rad,delta_rad,phidot_radps,deltadot_radps,x_m,y_m,pitch_rad,T_phi_Nm,"
          "T_delta_Nm,T_sensor_Nm,delta_meas_rad,deltadot_cmd_radps,state,wake_latency_us,compute_us",
          0) == 0);
  std::size_t commas = 0;
  for (char c : h) commas += c == ',';
  CHECK(commas + 1 == core::kCycleRecordWords);
}

TEST_CASE("CSV rows keep full double precision and integers exact") {
  const std::string path = ipc::test::unique_shm_path("csv") + ".csv";
  core::CycleRecord r;
  r.t_s = 0.1 + 0.2;  // 0.30000000000000004
  r.cycle = 18446744073709551615ull;
  r.phi_rad = -1.0 / 3.0;
  r.y_m = 1e-300;
  {
    CsvRecordWriter w;
    REQUIRE(w.open(path).ok());
    CHECK(w.write(r));
    r.cycle = 2;
    CHECK(w.write(r));
    CHECK(w.rows() == 2);
    REQUIRE(w.close().ok());
  }
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  CHECK(header == CsvRecordWriter::header());
  std::vector<std::string> cells;
  std::stringstream ss(row);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  REQUIRE(cells.size() == core::kCycleRecordWords);
  CHECK(std::stod(cells[0]) == 0.1 + 0.2);
  CHECK(cells[1] == "18446744073709551615");
  CHECK(std::stod(cells[4]) == -1.0 / 3.0);
  CHECK(std::stod(cells[9]) == 1e-300);
  std::getline(in, row);
  CHECK(row.rfind("0.30000000000000004,2,", 0) == 0);
  unlink(path.c_str());
}

TEST_CASE("CSV errors: unopenable path, a full disk") {
  CsvRecordWriter bad;
  auto r = bad.open("/nonexistent-dir/x.csv");
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("/nonexistent-dir/x.csv") != std::string::npos);

  CsvRecordWriter full;
  REQUIRE(full.open("/dev/full").ok());
  core::CycleRecord rec;
  for (int i = 0; i < 10000 && full.write(rec); ++i) {
  }
  auto closed = full.close();
  REQUIRE_FALSE(closed.ok());
  CHECK(closed.error().message.find("/dev/full") != std::string::npos);
}

TEST_CASE("CSV: an existing file is never overwritten without overwrite, devices are fine") {
  const std::string path = ipc::test::unique_shm_path("csv-keep") + ".csv";
  { std::ofstream(path) << "keep\n"; }
  CsvRecordWriter w;
  auto r = w.open(path);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == ErrorCode::kExists);
  CHECK(r.error().message.find(path + " exists") != std::string::npos);
  CHECK(r.error().message.find("--force") != std::string::npos);
  {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    CHECK(line == "keep");
  }
  REQUIRE(w.open(path, CsvOpenOptions{true}).ok());
  REQUIRE(w.close().ok());
  {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    CHECK(line == CsvRecordWriter::header());
  }
  CsvRecordWriter null_writer;
  REQUIRE(null_writer.open("/dev/null").ok());
  CHECK(null_writer.write(core::CycleRecord{}));
  CHECK(null_writer.close().ok());
  unlink(path.c_str());
}

TEST_CASE("CSV: t_s from the cycle is written as the exact decimal (shortest round-trip form)") {
  core::CycleRecord r;
  const auto t_cell = [&](std::uint64_t cycle, double dt) {
    r.t_s = core::cycle_time_s(cycle, dt);
    const std::string row = CsvRecordWriter::row(r);
    return row.substr(0, row.find(','));
  };
  CHECK(t_cell(1, 0.001) == "0.001");
  CHECK(t_cell(3, 0.001) == "0.003");
  CHECK(t_cell(1001, 0.001) == "1.001");  // 1001 * 0.001 would be 1.0010000000000001
  CHECK(t_cell(123456789, 0.001) == "123456.789");
  CHECK(t_cell(7, 0.0005) == "0.0035");
  CHECK(t_cell(0, 0.001) == "0");
  // Every cycle of an hour at 1 kHz: the text is the decimal cycle / 1000.
  for (std::uint64_t c = 0; c < 3600000; c += 997) {
    const std::string expected =
        std::to_string(c / 1000) + (c % 1000 ? "." + std::to_string(1000 + c % 1000).substr(1) : "");
    std::string trimmed = expected;
    if (trimmed.find('.') != std::string::npos)
      while (trimmed.back() == '0') trimmed.pop_back();
    REQUIRE(t_cell(c, 0.001) == trimmed);
  }
}

TEST_CASE("CSV: the per-column cache writes the same bytes as format_row, row after row") {
  // Values that repeat, change, and differ only in bits that compare equal (0.0 and -0.0) or never compare
  // equal (NaN): each row must be exactly CsvRecordWriter::row() of its record.
  const std::string path = ipc::test::unique_shm_path("csv-cache") + ".csv";
  const std::vector<double> values = {
      0.0,       0.0,        -0.0,       -0.0,   1.5,      1.5,       std::nan(""),  std::nan(""),
      0.1 + 0.2, -1.0 / 3.0, -1.0 / 3.0, 1e-300, HUGE_VAL, -HUGE_VAL, 123456789.125, 0.0};
  std::vector<std::string> expected;
  {
    CsvRecordWriter w;
    REQUIRE(w.open(path).ok());
    for (std::size_t i = 0; i < values.size(); ++i) {
      core::CycleRecord r;
      r.t_s = static_cast<double>(i) * 0.001;
      r.cycle = i;
      r.phi_rad = values[i];
      r.v_mps = 5.0;                                 // constant: from the cache after row 0
      r.T_delta_Nm = values[values.size() - 1 - i];  // another column, another order
      r.pitch_rad = i % 3 == 0 ? 0.3 : -0.0;
      expected.push_back(CsvRecordWriter::row(r));
      REQUIRE(w.write(r));
    }
    REQUIRE(w.close().ok());
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line);
  REQUIRE(rows.size() == expected.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    CAPTURE(i);
    CHECK(rows[i] == expected[i]);
  }
  CHECK(rows[2].find(",-0,") != std::string::npos);  // -0.0 keeps its sign after a cached 0
  unlink(path.c_str());
}

// The CSV formats doubles with its own layout of Dragonbox's digits (ipc/src/shortest_double.cpp): every
// column must be the bytes of std::to_chars(value), for every kind of double (random bits: all exponents,
// subnormals, NaN, inf; the model's magnitudes; decimals like the time column; powers of ten and their
// neighbours, where fixed and scientific forms tie).
TEST_CASE("CSV: every double is written exactly as std::to_chars writes it") {
  std::mt19937_64 rng(20261215);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> values;
  for (int i = 0; i < 150000; ++i) {
    const std::uint64_t bits = rng();
    double v = 0.0;
    std::memcpy(&v, &bits, sizeof v);
    values.push_back(v);
    values.push_back(normal(rng) * std::pow(10.0, static_cast<int>(rng() % 12) - 6));
    values.push_back(static_cast<double>(rng() % 10000000) / 1000.0);
  }
  for (int e = -325; e <= 309; ++e) {
    for (const double m : {1.0, 1.5, 2.0, 9.0, 12.0, 99.0, 123.0}) {
      const double v = m * std::pow(10.0, e);
      values.insert(values.end(), {v, -v, std::nextafter(v, 0.0), std::nextafter(v, HUGE_VAL)});
    }
  }
  values.insert(values.end(), {0.0, -0.0, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308, 1e-5, 1e-4,
                               0.001, 1.5e-4, 0.00012, 12345678901234567.0, 9007199254740993.0});
  std::size_t mismatches = 0;
  core::CycleRecord r;
  for (const double v : values) {
    r.phi_rad = v;
    const std::string row = CsvRecordWriter::row(r);
    const std::size_t begin = row.find(',', row.find(',', row.find(',', row.find(',') + 1) + 1) + 1) + 1;
    const std::string cell = row.substr(begin, row.find(',', begin) - begin);  // phi_rad is the 5th column
    char expected[64];
    const std::string want(expected, std::to_chars(expected, expected + sizeof expected, v).ptr);
    if (cell != want && ++mismatches <= 5) MESSAGE(cell << " != " << want);
  }
  CHECK(mismatches == 0);
  CHECK(values.size() > 450000);
}
