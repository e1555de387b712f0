// SPDX-License-Identifier: GPL-3.0-or-later
// Shapes, the contact binary's geometry, boulder placement and the reading of
// a [bodies.NAME] shape (docs/scenes.md "[bodies.NAME]").
#include <algorithm>
#include <cmath>

#include "rubble/core/ellipsoid.hpp"
#include "rubble/core/random.hpp"
#include "scene_detail.hpp"

namespace rubble::hydro {

bool Shape::contains(const Vec3& x) const {
  Vec3 d{x[0] - center[0], x[1] - center[1], x[2] - center[2]};
  switch (kind) {
    case ShapeKind::sphere:
      return d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < radius * radius;
    case ShapeKind::half_sphere:
      return d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < radius * radius &&
             d[0] * normal[0] + d[1] * normal[1] + d[2] * normal[2] <= 0.0;
    case ShapeKind::box:
      return std::fabs(d[0]) < 0.5 * size[0] && std::fabs(d[1]) < 0.5 * size[1] && std::fabs(d[2]) < 0.5 * size[2];
    case ShapeKind::ellipsoid: {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += d[k] * d[k] / (semi_axes[k] * semi_axes[k]);
      return s < 1.0;
    }
    case ShapeKind::cylinder: {
      const int a = axis, b = (axis + 1) % 3, c = (axis + 2) % 3;
      const double r2 = d[b] * d[b] + d[c] * d[c];
      return std::fabs(d[a]) < 0.5 * height && r2 < radius * radius && r2 >= inner_radius * inner_radius;
    }
    case ShapeKind::union_of:
      for (const auto& p : parts)
        if (p.contains(d)) return true;  // parts are placed relative to the union's centre
      return false;
    case ShapeKind::contact_binary:
      return binary.layer(d) != ContactBinary::outside;
  }
  return false;
}

// ------------------------------------------------------------------ contact binary

Vec3 ContactBinary::core_frame(int k, const Vec3& d) const {
  // Core k's axes: major u = (s c, 0, n), y, third w = (-s n, 0, c), with s = -1
  // for the core at -x and +1 for the one at +x, c = cos(cant), n = sin(cant).
  const double sg = k == 0 ? -1.0 : 1.0, c = std::cos(cant), n = std::sin(cant);
  const Vec3 r{d[0] - sg * 0.5 * separation, d[1], d[2]};
  return {sg * c * r[0] + n * r[2], r[1], -sg * n * r[0] + c * r[2]};
}

Vec3 ContactBinary::core_top(int k) const {
  // The highest point of {q : sum (q_i / a_i)^2 <= 1}: z = sqrt(sum a_i^2 e_iz^2),
  // at sum_i a_i^2 e_iz e_i / z, with e_iz the frame axes' z components (n, 0, c).
  const double sg = k == 0 ? -1.0 : 1.0, c = std::cos(cant), n = std::sin(cant);
  const double a1 = semi_axes[0] * semi_axes[0] * n, a3 = semi_axes[2] * semi_axes[2] * c;
  const double z = std::sqrt(a1 * n + a3 * c);
  return {sg * 0.5 * separation + (a1 * sg * c - a3 * sg * n) / z, 0.0, z};
}

double ContactBinary::potential(const Vec3& d) const {
  const Vec3 inner{inner_scale * semi_axes[0], inner_scale * semi_axes[1], inner_scale * semi_axes[2]};
  double phi = 0.0;
  for (int k = 0; k < 2; ++k) {
    const Vec3 q = core_frame(k, d);
    phi += ellipsoid_potential(q, semi_axes, core_density);
    if (inner_density != core_density) phi += ellipsoid_potential(q, inner, inner_density - core_density);
  }
  return phi;
}

ContactBinary::Layer ContactBinary::core_layer(const Vec3& d) const {
  Layer l = regolith;
  for (int k = 0; k < 2; ++k) {
    const Vec3 q = core_frame(k, d);
    double r = 0.0;
    for (int i = 0; i < 3; ++i) r += q[i] * q[i] / (semi_axes[i] * semi_axes[i]);
    if (r < inner_scale * inner_scale) return inner_core;
    if (r < 1.0) l = core;
  }
  return l;
}

ContactBinary::Layer ContactBinary::layer(const Vec3& d) const {
  const Layer l = core_layer(d);
  if (l != regolith) return l;
  return potential(d) < level ? regolith : outside;
}

bool ContactBinary::resolve() {
  Vec3 top = core_top(1);
  top[2] += regolith_depth;
  level = potential(top);
  // The cores' box, then one that the regolith surface does not cross: no
  // sample on its faces is below the level (the potential rises outwards).
  const double c = std::cos(cant), n = std::sin(cant);
  const double ax = std::sqrt(semi_axes[0] * semi_axes[0] * c * c + semi_axes[2] * semi_axes[2] * n * n);
  const double az = std::sqrt(semi_axes[0] * semi_axes[0] * n * n + semi_axes[2] * semi_axes[2] * c * c);
  const Vec3 chi{0.5 * separation + ax, semi_axes[1], az};
  auto face_outside = [&](int axis, double at) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    constexpr int m = 32;
    for (int i = 0; i <= m; ++i)
      for (int j = 0; j <= m; ++j) {
        Vec3 q;
        q[axis] = at;
        q[u] = lo[u] + (hi[u] - lo[u]) * i / m;
        q[v] = lo[v] + (hi[v] - lo[v]) * j / m;
        if (potential(q) < level) return false;
      }
    return true;
  };
  auto all_faces_outside = [&] {
    for (int k = 0; k < 3; ++k)
      if (!face_outside(k, lo[k]) || !face_outside(k, hi[k])) return false;
    return true;
  };
  const double size = std::max({chi[0], chi[1], chi[2]});
  for (double pad = std::max(regolith_depth, 0.1 * size);; pad *= 2) {
    if (pad > 100 * size) return false;  // no closed surface at that level
    for (int k = 0; k < 3; ++k) lo[k] = -chi[k] - pad, hi[k] = chi[k] + pad;
    if (all_faces_outside()) break;
  }
  for (int k = 0; k < 3; ++k)  // the faces pulled in to the surface (bisection to 1e-4 of the size)
    for (int side = 0; side < 2; ++side) {
      double& face = side ? hi[k] : lo[k];
      double in = side ? chi[k] : -chi[k], out = face;
      while (std::fabs(out - in) > 1e-4 * size) {
        face = 0.5 * (in + out);
        (face_outside(k, face) ? out : in) = face;
      }
      face = out + (side ? 0.01 : -0.01) * size;
    }
  return true;
}

void Shape::bounds(Vec3& lo, Vec3& hi) const {
  switch (kind) {
    case ShapeKind::sphere:
    case ShapeKind::half_sphere:
      for (int k = 0; k < 3; ++k) lo[k] = center[k] - radius, hi[k] = center[k] + radius;
      return;
    case ShapeKind::box:
      for (int k = 0; k < 3; ++k) lo[k] = center[k] - 0.5 * size[k], hi[k] = center[k] + 0.5 * size[k];
      return;
    case ShapeKind::ellipsoid:
      for (int k = 0; k < 3; ++k) lo[k] = center[k] - semi_axes[k], hi[k] = center[k] + semi_axes[k];
      return;
    case ShapeKind::cylinder:
      for (int k = 0; k < 3; ++k) {
        const double e = k == axis ? 0.5 * height : radius;
        lo[k] = center[k] - e, hi[k] = center[k] + e;
      }
      return;
    case ShapeKind::union_of: {
      double inf = std::numeric_limits<double>::infinity();
      lo = {inf, inf, inf};
      hi = {-inf, -inf, -inf};
      for (const auto& p : parts) {
        Vec3 a, b;
        p.bounds(a, b);
        for (int k = 0; k < 3; ++k)
          lo[k] = std::min(lo[k], center[k] + a[k]), hi[k] = std::max(hi[k], center[k] + b[k]);
      }
      return;
    }
    case ShapeKind::contact_binary:
      for (int k = 0; k < 3; ++k) lo[k] = center[k] + binary.lo[k], hi[k] = center[k] + binary.hi[k];
      return;
  }
}

double Shape::top() const {
  switch (kind) {
    case ShapeKind::sphere:
      return radius;
    case ShapeKind::half_sphere:
      return normal[2] > 0.5 ? 0.0 : radius;
    case ShapeKind::box:
      return 0.5 * size[2];
    case ShapeKind::ellipsoid:
      return semi_axes[2];
    case ShapeKind::cylinder:
      return axis == 2 ? 0.5 * height : radius;
    case ShapeKind::union_of: {
      Vec3 lo, hi;
      bounds(lo, hi);
      return hi[2] - center[2];
    }
    case ShapeKind::contact_binary: {
      // The surface on the vertical through the centre (the top of the box
      // when no material is there).
      const int steps = 1000;
      double out = binary.hi[2];
      for (int i = 1; i <= steps; ++i) {
        double in = binary.hi[2] + (binary.lo[2] - binary.hi[2]) * i / steps;
        if (binary.layer({0.0, 0.0, in}) == ContactBinary::outside) {
          out = in;
          continue;
        }
        for (int it = 0; it < 50; ++it) {
          const double mid = 0.5 * (in + out);
          (binary.layer({0.0, 0.0, mid}) == ContactBinary::outside ? out : in) = mid;
        }
        return in;
      }
      return binary.hi[2];
    }
  }
  return 0.0;
}

namespace scene_detail {

// Boulders for a macro-porous body: random sequential addition of spheres
// with radii uniform in [low, high], centres uniform in the shape, each
// sphere inside the shape (its centre and the 14 points of its surface along
// the axes and diagonals) and overlapping none placed before, until they hold `filling` of the
// shape's volume (estimated from 2e5 uniform samples of its bounding box).
std::vector<std::pair<Vec3, double>> place_boulders(const Shape& shape, const config::Table& t, std::uint64_t seed,
                                                    const std::string& body) {
  std::vector<double> r = t.quantity_array("radius", units::length);
  if (r.size() != 2 || !(r[0] > 0) || !(r[1] >= r[0])) t.fail("radius", "expected [low, high] with 0 < low <= high");
  const double filling = t.get<double>("filling");
  if (!(filling > 0 && filling < 0.6))
    t.fail("filling", "expected 0 < filling < 0.6 (the volume fraction in boulders)");
  Vec3 lo, hi;
  shape.bounds(lo, hi);
  RandomStream rng = RandomStreams(seed).stream("boulders/" + body);
  auto uniform_point = [&] {
    Vec3 q;
    for (int d = 0; d < 3; ++d) q[d] = rng.uniform(lo[d], hi[d]);
    return q;
  };
  const double box = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
  int in = 0;
  const int samples = 200000;
  for (int k = 0; k < samples; ++k) in += shape.contains(uniform_point());
  const double target = filling * box * in / samples;
  SphereGrid grid;
  grid.cell = 2 * r[1];
  std::vector<std::pair<Vec3, double>> out;
  const double s3 = 1 / std::sqrt(3.0);
  double volume = 0;
  const std::int64_t max_attempts = 2000000;
  for (std::int64_t attempt = 0; attempt < max_attempts && volume < target; ++attempt) {
    const double rad = rng.uniform(r[0], r[1]);
    const Vec3 c = uniform_point();
    bool ok = shape.contains(c);
    for (int d = 0; d < 3 && ok; ++d)
      for (double sgn : {-1.0, 1.0}) {
        Vec3 q = c;
        q[d] += sgn * rad;
        ok = ok && shape.contains(q);
      }
    for (int m = 0; m < 8 && ok; ++m) {
      Vec3 q = c;
      for (int d = 0; d < 3; ++d) q[d] += ((m >> d) & 1 ? 1.0 : -1.0) * rad * s3;
      ok = shape.contains(q);
    }
    if (!ok || grid.any_near(c, [&](std::size_t j) {
          return distance2(c, out[j].first) < (rad + out[j].second) * (rad + out[j].second);
        }))
      continue;
    grid.add(c, out.size());
    out.push_back({c, rad});
    volume += 4.0 / 3.0 * M_PI * rad * rad * rad;
  }
  if (volume < target)
    t.fail("filling", "the boulders reached only " + std::to_string(volume / target * filling) +
                          " of the volume after " + std::to_string(max_attempts) +
                          " attempts; lower 'filling' or widen the 'radius' range");
  return out;
}

Shape read_shape(const config::Table& t, bool in_union) {
  Shape s;
  std::string kind =
      t.choice("shape", {"sphere", "half_sphere", "box", "ellipsoid", "cylinder", "union", "contact_binary"});
  s.center = vec3(t, "center", units::length, {0, 0, 0});
  if (kind == "sphere" || kind == "half_sphere") {
    s.kind = kind == "sphere" ? ShapeKind::sphere : ShapeKind::half_sphere;
    s.radius = positive(t, "radius", units::length);
    if (s.kind == ShapeKind::half_sphere) {
      s.normal = vec3(t, "normal", units::dimensionless, {0, 0, 1});
      double n = std::sqrt(s.normal[0] * s.normal[0] + s.normal[1] * s.normal[1] + s.normal[2] * s.normal[2]);
      if (!(n > 0)) t.fail("normal", "must not be the zero vector");
      for (auto& c : s.normal) c /= n;
    }
  } else if (kind == "box") {
    s.kind = ShapeKind::box;
    s.size = vec3(t, "size", units::length, {0, 0, 0}, true);
    for (double c : s.size)
      if (!(c > 0)) t.fail("size", "every edge must be positive");
  } else if (kind == "ellipsoid") {
    s.kind = ShapeKind::ellipsoid;
    s.semi_axes = vec3(t, "semi_axes", units::length, {0, 0, 0}, true);
    for (double c : s.semi_axes)
      if (!(c > 0)) t.fail("semi_axes", "every semi-axis must be positive");
  } else if (kind == "cylinder") {
    s.kind = ShapeKind::cylinder;
    s.radius = positive(t, "radius", units::length);
    s.height = positive(t, "height", units::length);
    const std::string axis = t.choice_or("axis", {"x", "y", "z"}, "z");
    s.axis = axis == "x" ? 0 : axis == "y" ? 1 : 2;
    s.inner_radius = t.quantity_or("inner_radius", units::length, s.inner_radius);
    if (!(s.inner_radius >= 0 && s.inner_radius < s.radius))
      t.fail("inner_radius", "expected 0 <= inner_radius < radius (0: a solid cylinder)");
  } else if (kind == "contact_binary") {
    if (in_union) t.fail("shape", "a union cannot contain a contact binary");
    s.kind = ShapeKind::contact_binary;
    ContactBinary& cb = s.binary;
    cb.semi_axes = vec3(t, "semi_axes", units::length, {0, 0, 0}, true);
    for (double c : cb.semi_axes)
      if (!(c > 0)) t.fail("semi_axes", "every semi-axis of the cores must be positive");
    cb.cant = t.quantity("cant", units::dimensionless);
    if (!(cb.cant >= 0 && cb.cant <= 0.5 * constants::pi)) t.fail("cant", "expected 0 <= cant <= 90 deg");
    cb.separation = t.quantity("separation", units::length);
    if (!(cb.separation >= 0)) t.fail("separation", "must be >= 0 (the distance between the core centres)");
    cb.inner_scale = t.get_or<double>("inner_scale", std::cbrt(0.5));
    if (!(cb.inner_scale > 0 && cb.inner_scale <= 1)) t.fail("inner_scale", "expected 0 < inner_scale <= 1");
    cb.regolith_depth = positive(t, "regolith_depth", units::length);
  } else {
    if (in_union) t.fail("shape", "a union cannot contain another union");
    s.kind = ShapeKind::union_of;
    auto parts = t.table("parts");
    for (const auto& name : parts.table_names()) s.parts.push_back(read_shape(parts.table(name), true));
    if (s.parts.empty()) t.fail("parts", "a union needs at least one part");
  }
  return s;
}

}  // namespace scene_detail
}  // namespace rubble::hydro
