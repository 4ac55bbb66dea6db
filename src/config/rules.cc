#include "lavender/config/rules.h"

#include <algorithm>
#include <sstream>

namespace lavender::config {
namespace {

std::string num(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

}  // namespace

Rule<double> positive() {
  return {"must be > 0", [](const double& x) { return x > 0; }};
}
Rule<double> non_negative() {
  return {"must be >= 0", [](const double& x) { return x >= 0; }};
}
Rule<double> in_range(double lo, double hi) {
  return {"must be in [" + num(lo) + ", " + num(hi) + "]",
          [lo, hi](const double& x) { return x >= lo && x <= hi; }};
}
Rule<double> in_open_range(double lo, double hi) {
  return {"must be in (" + num(lo) + ", " + num(hi) + ")",
          [lo, hi](const double& x) { return x > lo && x < hi; }};
}
Rule<double> at_least(double lo) {
  return {"must be >= " + num(lo), [lo](const double& x) { return x >= lo; }};
}
Rule<int> int_at_least(int lo) {
  return {"must be an integer >= " + std::to_string(lo), [lo](const int& x) { return x >= lo; }};
}
Rule<int> int_in_range(int lo, int hi) {
  return {"must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
          [lo, hi](const int& x) { return x >= lo && x <= hi; }};
}
Rule<std::string> one_of(std::initializer_list<const char*> choices) {
  std::vector<std::string> list(choices.begin(), choices.end());
  std::string text = "must be one of";
  for (std::size_t i = 0; i < list.size(); ++i) text += (i ? ", " : " ") + list[i];
  return {text, [list](const std::string& s) {
            return std::find(list.begin(), list.end(), s) != list.end();
          }};
}
Rule<int> int_one_of(std::initializer_list<int> choices) {
  std::vector<int> list(choices.begin(), choices.end());
  std::string text = "must be one of";
  for (std::size_t i = 0; i < list.size(); ++i) text += (i ? ", " : " ") + std::to_string(list[i]);
  return {text, [list](int x) { return std::find(list.begin(), list.end(), x) != list.end(); }};
}
Rule<std::vector<double>> size_is(std::size_t n) {
  return {"must be a list of " + std::to_string(n) + " numbers",
          [n](const std::vector<double>& v) { return v.size() == n; }};
}
Rule<std::vector<double>> size_in_range(std::size_t lo, std::size_t hi) {
  return {"must be a list of " + std::to_string(lo) + " to " + std::to_string(hi) + " numbers",
          [lo, hi](const std::vector<double>& v) { return v.size() >= lo && v.size() <= hi; }};
}

}  // namespace lavender::config
