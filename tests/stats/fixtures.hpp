#pragma once
// The scipy reference values of fixtures/reference_values.json (made by
// fixtures/make_fixtures.py).

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

inline const nlohmann::json& reference_values() {
  static const nlohmann::json values = [] {
    const std::string path = std::string(CELLSTRESS_STATS_FIXTURES) + "/reference_values.json";
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    return nlohmann::json::parse(in);
  }();
  return values;
}

// |actual - expected| <= tolerance * |expected|
#define EXPECT_REL_NEAR(actual, expected, tolerance) \
  EXPECT_NEAR((actual), (expected), (tolerance) * std::abs(static_cast<double>(expected)))
