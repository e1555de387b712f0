// SPDX-License-Identifier: GPL-3.0-or-later
// The configuration keys of a physics model, written once: each model
// (a solid model or EOS of hydro, a collision model of nbody) lists its
// parameters as Param entries (key, units, the member it sets, whether it
// is required), and the same list reads the model's table, documents it
// (`rubble hydro models`, `rubble nbody models`) and is checked against the
// docs. A parameter's default is the initialiser of its member in the
// model's struct, and nowhere else.
#pragma once

#include <span>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "rubble/core/config.hpp"

namespace rubble {

enum class Need {
  optional,  ///< left out: the model's default (its struct's initialiser)
  required,  ///< must be given (hydro: unless the material's library entry has a value)
  derived,   ///< left out (0): derived from the material, as the Param's `derived` text says
};

template <class M>
struct Param {
  const char* key;
  const char* unit;  ///< as scenes write it: "Pa", "m/s", "kg/m^3", "m^-3", "1", "rad"; "bool" for a flag
  double M::*number = nullptr;
  bool M::*flag = nullptr;
  Need need = Need::optional;
  const char* derived = nullptr;  ///< Need::derived: where the value comes from ("the EOS at rest")
};

/// One key of a registered model as `rubble hydro|nbody models` prints it:
/// `fallback` is "required", "required or library", a number in `unit`, a
/// flag ("true"/"false") or the words of a derived default.
struct KeyDoc {
  std::string key;
  std::string unit;
  std::string fallback;
};

namespace params_detail {
/// t's quantity `key` in `unit`'s dimension: required without a fallback.
double read_number(const config::Table& t, const char* key, const char* unit, const double* fallback);
bool read_flag(const config::Table& t, const char* key, bool fallback);
std::string number_text(double v);
}  // namespace params_detail

/// Reads the keys of `ps` from t: what the table gives replaces the start
/// value, which is the library's parameter set where the material's library
/// entry has one for this model (`library`), the model's defaults otherwise.
/// A required key that neither gives is an error naming it. Every value is
/// recorded in the resolved scene.
template <class M>
M read_params(const config::Table& t, std::span<const Param<M>> ps, const M* library) {
  M m = library ? *library : M{};
  for (const auto& p : ps) {
    if (p.flag) {
      m.*p.flag = params_detail::read_flag(t, p.key, m.*p.flag);
      continue;
    }
    const bool given_by_library = library && library->*p.number != 0.0;
    const double fallback = m.*p.number;
    m.*p.number = params_detail::read_number(t, p.key, p.unit,
                                             p.need == Need::required && !given_by_library ? nullptr : &fallback);
  }
  return m;
}

/// The documentation of `ps`, defaults from a default-constructed M.
template <class M>
std::vector<KeyDoc> describe(std::span<const Param<M>> ps) {
  static const M d{};  // the defaults
  std::vector<KeyDoc> out;
  for (const auto& p : ps) {
    std::string fallback;
    if (p.need == Need::required) fallback = "required";
    else if (p.need == Need::derived) fallback = p.derived;
    else if (p.number) fallback = params_detail::number_text(d.*p.number);
    else fallback = d.*p.flag ? "true" : "false";
    out.push_back({p.key, p.unit, fallback});
  }
  return out;
}

/// The names of a variant's models (what `model = "..."` accepts), in the
/// variant's order: each alternative has a static `name`.
template <class Variant>
std::vector<std::string> alternative_names() {
  return []<std::size_t... I>(std::index_sequence<I...>) {
    return std::vector<std::string>{std::variant_alternative_t<I, Variant>::name...};
  }
  (std::make_index_sequence<std::variant_size_v<Variant>>{});
}

}  // namespace rubble
