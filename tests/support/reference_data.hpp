#pragma once
// Loads tests/reference/benchmark.json (published values; sources in each entry and in
// tests/reference/README.md).
#include <Eigen/Core>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace bikesim::test {

inline const nlohmann::json& benchmark_json() {
  static const nlohmann::json j = [] {
    const std::string path = std::string(BIKESIM_REFERENCE_DIR) + "/benchmark.json";
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    return nlohmann::json::parse(in);
  }();
  return j;
}

template <int R, int C>
Eigen::Matrix<double, R, C> json_matrix(const nlohmann::json& rows) {
  Eigen::Matrix<double, R, C> m;
  if (rows.size() != static_cast<std::size_t>(R))
    throw std::runtime_error("reference matrix has wrong row count");
  for (int i = 0; i < R; ++i)
    for (int k = 0; k < C; ++k)
      m(i, k) = rows.at(static_cast<std::size_t>(i)).at(static_cast<std::size_t>(k)).get<double>();
  return m;
}

// max |a - b| / max |b|: a norm-wise relative error that treats tiny and zero entries sensibly.
template <typename A, typename B>
double relative_error(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

}  // namespace bikesim::test
