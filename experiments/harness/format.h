#pragma once

#include <iomanip>
#include <optional>
#include <sstream>
#include <string>

namespace nbv::harness {

// `value` with `digits` digits after the point (CSV cells, terminal lines).
inline std::string Fixed(double value, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

// A fraction as a percentage with one decimal ("95.9 %"), or "n/a" when there is no value.
inline std::string Percent(const std::optional<double>& fraction) {
  return fraction ? Fixed(100.0 * *fraction, 1) + " %" : "n/a";
}

// Millimetres with two decimals ("1.74 mm"), or "n/a" when there is no value.
inline std::string Millimetres(const std::optional<double>& mm) {
  return mm ? Fixed(*mm, 2) + " mm" : "n/a";
}

// A p-value: three decimals, or scientific with one below 0.001 ("0.038", "5.4e-06").
inline std::string PValueText(double p) {
  std::ostringstream out;
  if (p < 0.001) {
    out << std::scientific << std::setprecision(1) << p;
  } else {
    out << std::fixed << std::setprecision(3) << p;
  }
  return out.str();
}

// A planner's name as the paper writes it ("nbvsc" -> "NBV-SC"); other names unchanged.
inline std::string PlannerName(const std::string& planner) {
  if (planner == "nbvsc") return "NBV-SC";
  if (planner == "rvp") return "RVP";
  if (planner == "rvp_vpd") return "RVP+VPD";
  return planner;
}

// "scenario2" -> "Scenario 2"; other names unchanged.
inline std::string ScenarioName(const std::string& scenario) {
  const std::string prefix = "scenario";
  if (scenario.rfind(prefix, 0) == 0 && scenario.size() > prefix.size()) {
    return "Scenario " + scenario.substr(prefix.size());
  }
  return scenario;
}

}  // namespace nbv::harness
