// SPDX-License-Identifier: GPL-3.0-or-later
// The collision models' registry and the [collisions] reader; the contact
// prediction of the event-driven drift. The models are in collisions/.
#include "rubble/nbody/collisions.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace rubble::nbody {

const std::vector<CollisionModelInfo>& collision_model_registry() {
  static const std::vector<CollisionModelInfo> registry = []<std::size_t... I>(std::index_sequence<I...>) {
    return std::vector<CollisionModelInfo>{
        {std::variant_alternative_t<I, Collisions>::name, std::variant_alternative_t<I, Collisions>::keys()}...};
  }
  (std::make_index_sequence<std::variant_size_v<Collisions>>{});
  return registry;
}

Collisions read_collisions(const config::Table& section) {
  const std::string name = section.choice_or("model", alternative_names<Collisions>(), Merge::name);
  // A key of another model: say whose it is (the reader would only call it unknown).
  const auto& registry = collision_model_registry();
  const auto own = std::find_if(registry.begin(), registry.end(), [&](const auto& m) { return name == m.name; });
  for (const auto& other : registry)
    for (const auto& k : other.keys)
      if (section.has(k.key) &&
          std::none_of(own->keys.begin(), own->keys.end(), [&](const KeyDoc& mine) { return mine.key == k.key; }))
        section.fail(k.key, "is a key of collision model '" + std::string(other.name) + "', not of '" + name +
                                "'; set collisions.model = \"" + other.name + "\" or remove the key");
  Collisions c;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (void)((name == std::variant_alternative_t<I, Collisions>::name &&
            (c = std::variant_alternative_t<I, Collisions>::read(section), true)) ||
           ...);
  }
  (std::make_index_sequence<std::variant_size_v<Collisions>>{});
  return c;
}

double contact_time(const double d[3], const double u[3], double R, double horizon, bool overlap_counts) {
  const double c = d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - R * R;
  const double b = d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
  if (c <= 0) return (overlap_counts || b < 0) ? 0.0 : -1.0;
  if (b >= 0) return -1.0;
  const double a = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  const double disc = b * b - a * c;
  if (disc < 0) return -1.0;
  const double t = c / (-b + std::sqrt(disc));  // the smaller root, without cancellation
  return t <= horizon ? t : -1.0;
}

}  // namespace rubble::nbody
