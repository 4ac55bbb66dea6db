// Validation rules for configuration values: a predicate and the sentence a
// user reads when it fails ("must be > 0").
#pragma once

#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

namespace lavender::config {

template <class T>
struct Rule {
  std::string text;                      // "must be > 0"
  std::function<bool(const T&)> holds;   // empty: anything goes
};

Rule<double> positive();                         // > 0
Rule<double> non_negative();                     // >= 0
Rule<double> in_range(double lo, double hi);     // lo <= x <= hi
Rule<double> in_open_range(double lo, double hi);// lo < x < hi
Rule<double> at_least(double lo);                // >= lo
Rule<int> int_at_least(int lo);                  // >= lo
Rule<int> int_in_range(int lo, int hi);          // lo <= x <= hi
Rule<std::string> one_of(std::initializer_list<const char*> choices);
Rule<int> int_one_of(std::initializer_list<int> choices);
Rule<std::vector<double>> size_is(std::size_t n);
Rule<std::vector<double>> size_in_range(std::size_t lo, std::size_t hi);  // lo to hi numbers

}  // namespace lavender::config
