// SPDX-License-Identifier: GPL-3.0-or-later
// Scene building: bodies get the mass and volume of their shape (within the
// lattice's surface error), particle counts are met, the impact helper places
// and aims the impactor as documented, and rotation gives v = w x r.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <random>

#include "rubble/core/constants.hpp"
#include "rubble/core/ellipsoid.hpp"
#include "rubble/hydro/scene.hpp"
#include "rubble/hydro/simulation.hpp"

using namespace rubble;
using namespace rubble::hydro;

namespace {
struct Built {
  Scene scene;
  Particles p;
};
Built build(const std::string& text) {
  auto doc = config::Document::from_string(text, "scene.toml");
  Built b{read_scene(doc, "scene.toml"), {}};
  b.p = build_particles(b.scene);
  return b;
}
double body_mass(const Particles& p, int body) {
  double m = 0;
  for (std::size_t i = 0; i < p.n; ++i)
    if (p.body[i] == body) m += p.mass[i];
  return m;
}
}  // namespace

TEST(Scene, BodiesHaveTheMassOfTheirShape) {
  const double pi = constants::pi;
  for (const char* lattice : {"cubic", "hcp"}) {
    auto b = build(std::string(R"(
[run]
end_time = 1
[bodies.ball]
shape = "sphere"
radius = 10
material = "basalt"
spacing = 0.5
lattice = ")") + lattice +
                   R"("
[bodies.dome]
shape = "half_sphere"
radius = 10
center = [50, 0, 0]
material = "basalt"
spacing = 0.5
lattice = ")" + lattice +
                   R"("
[bodies.egg]
shape = "ellipsoid"
semi_axes = [6, 4, 3]
center = [0, 50, 0]
material = "ice"
spacing = 0.4
lattice = ")" + lattice +
                   R"("
)");
    const double rho_b = 2860, rho_i = 917;
    // Bodies are numbered in the (alphabetical) order of their names: ball, dome, egg.
    // The lattice error is a surface term: about 1 % at R/dx = 20 for the
    // curved surface; the flat face of the half sphere can cut an hcp layer
    // anywhere, adding up to half a layer (dz/2 = 0.2 m): pi R^2 dz/2 over
    // (2/3) pi R^3 = 3.1 %, so 4.5 % in all.
    EXPECT_NEAR(body_mass(b.p, 0), rho_b * 4.0 / 3.0 * pi * 1000, 0.02 * rho_b * 4.0 / 3.0 * pi * 1000) << lattice;
    EXPECT_NEAR(body_mass(b.p, 1), rho_b * 2.0 / 3.0 * pi * 1000, 0.045 * rho_b * 2.0 / 3.0 * pi * 1000) << lattice;
    EXPECT_NEAR(body_mass(b.p, 2), rho_i * 4.0 / 3.0 * pi * 72, 0.03 * rho_i * 4.0 / 3.0 * pi * 72) << lattice;
    // The half sphere keeps the half below its flat face (normal +z).
    for (std::size_t i = 0; i < b.p.n; ++i)
      if (b.p.body[i] == 1) {
        ASSERT_LE(b.p.var(Z)[i], 0.0);
      }
  }
}

TEST(Scene, ParticleCountUnionAndRotation) {
  auto b = build(R"(
[run]
end_time = 1
[bodies.binary]
shape = "union"
material = "granite"
particles = 4000
angular_velocity = [0, 0, 0.01]
[bodies.binary.parts.a]
shape = "sphere"
radius = 5
center = [-4, 0, 0]
[bodies.binary.parts.b]
shape = "sphere"
radius = 5
center = [4, 0, 0]
)");
  EXPECT_NEAR(static_cast<double>(b.p.n), 4000.0, 0.02 * 4000.0);
  // Volume of two overlapping spheres (r = 5, centres 8 apart): 2 V - lens, lens = pi (4r + d)(2r - d)^2 / 12.
  const double pi = constants::pi, r = 5, d = 8;
  double volume = 2 * 4.0 / 3.0 * pi * r * r * r - pi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12.0;
  EXPECT_NEAR(body_mass(b.p, 0), 2680 * volume, 0.04 * 2680 * volume);
  for (std::size_t i = 0; i < b.p.n; ++i) {
    EXPECT_NEAR(b.p.var(VX)[i], -0.01 * b.p.var(Y)[i], 1e-12);
    EXPECT_NEAR(b.p.var(VY)[i], 0.01 * b.p.var(X)[i], 1e-12);
  }
}

TEST(Scene, ImpactHelperPlacesAndAimsTheImpactor) {
  auto b = build(R"(
[run]
end_time = 1
[bodies.target]
shape = "half_sphere"
radius = 10
material = "basalt"
spacing = 1
[bodies.impactor]
shape = "sphere"
radius = 1
material = "aluminium"
spacing = 0.5
[bodies.impactor.impact]
target = "target"
angle = "45 deg"
speed = "5 km/s"
gap = 0.1
)");
  ASSERT_EQ(b.scene.bodies[0].name, "impactor");  // bodies in alphabetical order of their names
  const auto& imp = b.scene.bodies[0];
  const double s = std::sqrt(0.5);
  EXPECT_NEAR(imp.velocity[0], 5000 * s, 1e-9);
  EXPECT_NEAR(imp.velocity[2], -5000 * s, 1e-9);
  // Lowest point of the impactor 0.1 m above the target's flat top (z = 0), on the incoming line.
  EXPECT_NEAR(imp.shape.center[2] - 1.0, 0.1, 1e-12);
  EXPECT_NEAR(imp.shape.center[0], -imp.shape.center[2], 1e-12);
  double zmin = 1e9;
  for (std::size_t i = 0; i < b.p.n; ++i)
    if (b.p.body[i] == 0) zmin = std::min(zmin, b.p.var(Z)[i]);
  EXPECT_GT(zmin, 0.1);
}

TEST(Scene, PeriodicBoxKeepsParticlesInsideWithBothIntegrators) {
  for (const char* integrator : {"leapfrog", "arkode"}) {
    std::string text = std::string(R"(
[run]
end_time = 0.3
[numerics]
integrator = ")") + integrator +
                       R"("
[boundaries]
periodic_x = true
periodic_y = true
periodic_z = true
box_min = [0, 0, 0]
box_max = [1, 1, 1]
[materials.gas]
eos = "ideal_gas"
gamma = 1.4
[bodies.gas]
shape = "box"
size = [1, 1, 1]
center = [0.5, 0.5, 0.5]
material = "gas"
spacing = 0.1
jitter = 0.2
density = 1
energy = 2.5
velocity = [3, -2, 1]
)";
    auto doc = config::Document::from_string(text, "periodic.toml");
    Scene sc = read_scene(doc, "periodic.toml");
    ASSERT_TRUE(sc.sph.box.periodic[0] && sc.sph.box.periodic[2]);
    Sph sph = make_sph(sc);
    Particles p = initial_particles(sc, sph);
    auto in = make_integrator(sc, sph, p);
    in->start(0.0);
    double t = 0;
    while (t < sc.end_time) t += in->step(sc.end_time - t, Criterion::end_time).dt;
    // The gas crossed the box several times; every particle is inside and
    // the total momentum is the initial one.
    Totals tot = totals(p, p.state.data());
    for (int d = 0; d < 3; ++d)
      for (std::size_t i = 0; i < p.n; ++i) {
        ASSERT_GE(p.var(X + d)[i], 0.0) << integrator;
        ASSERT_LT(p.var(X + d)[i], 1.0) << integrator;
      }
    EXPECT_NEAR(tot.momentum[0] / tot.mass, 3.0, 1e-9) << integrator;
    EXPECT_NEAR(tot.momentum[1] / tot.mass, -2.0, 1e-9) << integrator;
  }
  // A body outside the box is an error that says what to change.
  auto doc = config::Document::from_string(R"(
[run]
end_time = 1
[boundaries]
periodic_x = true
box_min = [0, 0, 0]
box_max = [1, 1, 1]
[bodies.ball]
shape = "sphere"
radius = 2
material = "basalt"
spacing = 0.5
)",
                                           "outside.toml");
  Scene sc = read_scene(doc, "outside.toml");
  EXPECT_THROW(build_particles(sc), InputError);
}

// Random sections (the inhomogeneous target of ADRC n.d.: yield 7-203 MPa): every
// particle carries the material of its nearest section seed, each section's
// cohesion and shear modulus lie within the requested ranges, the draw is
// the scene seed's (the same seed gives the same sections, another seed
// others), and a section of the given count is a copy of the body's
// material otherwise.
TEST(Scene, RandomSectionsCarryTheirOwnStrength) {
  auto text = [](int seed) {
    return std::string(R"(
[run]
end_time = "1 ms"
seed = )") +
           std::to_string(seed) + R"(
[materials.rock]
base = "basalt"
[materials.rock.strength]
model = "collins"
cohesion = "10 MPa"
[bodies.target]
shape = "box"
size = ["4 m", "4 m", "4 m"]
material = "rock"
spacing = "0.25 m"
[bodies.target.sections]
count = 8
cohesion = ["7 MPa", "203 MPa"]
shear_modulus = ["10 GPa", "30 GPa"]
)";
  };
  Built a = build(text(5)), again = build(text(5)), other = build(text(6));
  const SceneBody& b = a.scene.bodies[0];
  ASSERT_EQ(b.section_seeds.size(), 8u);
  ASSERT_EQ(a.scene.materials.size(), 9u);  // the body's material and its eight sections
  std::vector<int> members(a.scene.materials.size(), 0);
  for (std::size_t k = 0; k < 8; ++k) {
    const SolidModel& s = a.scene.materials[b.section_materials[k]].solid;
    EXPECT_GE(s.cohesion(), 7e6);
    EXPECT_LE(s.cohesion(), 203e6);
    EXPECT_GE(s.shear_modulus, 1e10);
    EXPECT_LE(s.shear_modulus, 3e10);
    EXPECT_STREQ(s.strength_name(), a.scene.materials[b.material].solid.strength_name());
    EXPECT_EQ(s.cohesion(), again.scene.materials[again.scene.bodies[0].section_materials[k]].solid.cohesion());
    EXPECT_TRUE(b.shape.contains(b.section_seeds[k]));
  }
  EXPECT_NE(a.scene.materials[b.section_materials[0]].solid.cohesion(),
            other.scene.materials[other.scene.bodies[0].section_materials[0]].solid.cohesion());
  for (std::size_t i = 0; i < a.p.n; ++i) {
    std::size_t best = 0;
    double d_best = 1e300;
    for (std::size_t k = 0; k < 8; ++k) {
      double d = 0;
      for (int c = 0; c < 3; ++c) d += std::pow(a.p.var(X + c)[i] - b.section_seeds[k][c], 2);
      if (d < d_best) d_best = d, best = k;
    }
    ASSERT_EQ(static_cast<std::size_t>(a.p.material[i]), b.section_materials[best]) << "particle " << i;
    ++members[static_cast<std::size_t>(a.p.material[i])];
  }
  EXPECT_EQ(members[b.material], 0) << "the unsectioned material holds particles";
}

// A macro-porous body (the macro-porous structure of Jutzi & Michel 2014 (Michel 2011): rock components
// with voids between them): boulders placed by random sequential addition
// hold the requested 30 % of a 20 m box, overlap nowhere, lie inside it, and
// the lattice keeps only their particles: the particle count is 30 % of the
// solid box's within 3 % (the boulders' surfaces cut lattice cells).
TEST(Scene, BouldersMakeAMacroPorousBody) {
  auto text = [](const char* extra) {
    return std::string(R"(
[run]
end_time = "1 ms"
seed = 11
[materials.rock]
base = "basalt"
[bodies.pile]
shape = "box"
size = ["20 m", "20 m", "20 m"]
material = "rock"
spacing = "0.5 m"
)") + extra;
  };
  const char* boulders = "[bodies.pile.boulders]\nradius = [\"1.5 m\", \"3 m\"]\nfilling = 0.3\n";
  Built solid = build(text("")), pile = build(text(boulders));
  const auto& bs = pile.scene.bodies[0].boulders;
  ASSERT_GT(bs.size(), 10u);
  double volume = 0;
  for (std::size_t a = 0; a < bs.size(); ++a) {
    const auto& [c, r] = bs[a];
    volume += 4.0 / 3.0 * M_PI * r * r * r;
    for (int d = 0; d < 3; ++d) {
      EXPECT_GE(c[d] - r, -10.0 - 1e-9);
      EXPECT_LE(c[d] + r, 10.0 + 1e-9);
    }
    for (std::size_t b = a + 1; b < bs.size(); ++b) {
      const auto& [cb, rb] = bs[b];
      const double d = std::sqrt(std::pow(c[0] - cb[0], 2) + std::pow(c[1] - cb[1], 2) + std::pow(c[2] - cb[2], 2));
      ASSERT_GE(d, r + rb) << "boulders " << a << " and " << b << " overlap";
    }
  }
  EXPECT_GE(volume, 0.3 * 8000 * 0.99);  // the box's volume from its samples: within 1 %
  const double fraction = static_cast<double>(pile.p.n) / static_cast<double>(solid.p.n);
  std::printf("%zu boulders hold %.3f of the box; %zu of %zu lattice particles kept (%.3f)\n", bs.size(), volume / 8000,
              pile.p.n, solid.p.n, fraction);
  EXPECT_NEAR(fraction, volume / 8000, 0.03);
  Built again = build(text(boulders));
  EXPECT_EQ(again.scene.bodies[0].boulders.size(), bs.size());
  EXPECT_EQ(again.scene.bodies[0].boulders[0].first[0], bs[0].first[0]);
}

namespace {
// The shipped scenes' contact-binary geometry (workflows/scenes/contact_binary).
const std::string kContactBinary = R"(
shape = "contact_binary"
semi_axes = ["25 m", "15 m", "15 m"]
cant = "45 deg"
separation = "30 m"
regolith_depth = "2 m"
)";
}  // namespace

// The contact-binary target of ADRC n.d. (docs/scenes.md "Contact binary") against
// its geometry, computed here independently of the scene code (rotations
// from Eigen, the potential from core/ellipsoid.hpp, which test_ellipsoid
// checks against exact results): the cores' and inner cores' volumes (Monte
// Carlo, 2e6 samples) and masses, the regolith depth above each core's
// highest point, and the regolith surface: the top and bottom particle of
// every lattice column lie within one spacing inside the surface of constant
// potential, so the layer's depth follows that surface everywhere.
TEST(Scene, ContactBinaryHasItsCoresRegolithAndEquipotentialSurface) {
  const double dx = 1.0, cant = 45.0 * constants::pi / 180.0, sep = 30.0, depth = 2.0, scale = std::cbrt(0.5);
  const double rho_o = 1910.0, rho_i = 2630.0, rho_r = 1578.0;
  auto b = build(R"(
[run]
end_time = 1
[bodies.target])" +
                 kContactBinary + R"(material = "basalt"
density = 1578
core_material = "granite_core"
core_density = 1910
inner_core_material = "granite"
inner_core_density = 2630
spacing = "1 m"
)");
  const SceneBody& body = b.scene.bodies[0];
  const Eigen::Vector3d a(25, 15, 15);
  // Core k: centre (-/+ sep/2, 0, 0), major axis (-/+ cos, 0, sin): the x axis
  // turned about y by pi + cant (k = 0) or -cant (k = 1).
  const std::array<Eigen::Matrix3d, 2> R{Eigen::AngleAxisd(constants::pi + cant, Eigen::Vector3d::UnitY()).matrix(),
                                         Eigen::AngleAxisd(-cant, Eigen::Vector3d::UnitY()).matrix()};
  const std::array<Eigen::Vector3d, 2> c{Eigen::Vector3d(-sep / 2, 0, 0), Eigen::Vector3d(sep / 2, 0, 0)};
  auto frame = [&](int k, const Eigen::Vector3d& x) -> Eigen::Vector3d { return R[k].transpose() * (x - c[k]); };
  auto in_core = [&](const Eigen::Vector3d& x, double s) {
    for (int k = 0; k < 2; ++k)
      if ((frame(k, x).array() / (s * a.array())).square().sum() < 1) return true;
    return false;
  };
  auto phi = [&](const Eigen::Vector3d& x) {
    double sum = 0;
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector3d q = frame(k, x);
      sum += ellipsoid_potential({q[0], q[1], q[2]}, {a[0], a[1], a[2]}, rho_o) +
             ellipsoid_potential({q[0], q[1], q[2]}, {scale * a[0], scale * a[1], scale * a[2]}, rho_i - rho_o);
    }
    return sum;
  };
  // Highest point of core 1: x = c + A z / sqrt(z.A z), A = R diag(a^2) R^T.
  const Eigen::Matrix3d A = R[1] * a.array().square().matrix().asDiagonal() * R[1].transpose();
  const Eigen::Vector3d top = c[1] + A.col(2) / std::sqrt(A(2, 2));
  const double level = phi(top + Eigen::Vector3d(0, 0, depth));
  auto inside = [&](const Eigen::Vector3d& x) { return in_core(x, 1.0) || phi(x) < level; };

  // Volumes and masses of the layers.
  std::mt19937_64 rng(2002);
  std::uniform_real_distribution<double> ux(-sep / 2 - 25, sep / 2 + 25), uyz(-25, 25);
  const int samples = 2000000;
  int cores = 0, inners = 0;
  for (int s = 0; s < samples; ++s) {
    const Eigen::Vector3d x(ux(rng), uyz(rng), uyz(rng));
    cores += in_core(x, 1.0);
    inners += in_core(x, scale);
  }
  const double box = (sep + 50) * 50 * 50;
  const double v_core = box * cores / samples, v_inner = box * inners / samples;
  double m_core = 0, m_inner = 0, m_regolith = 0;
  for (std::size_t i = 0; i < b.p.n; ++i) {
    const auto mat = static_cast<std::size_t>(b.p.material[i]);
    (mat == body.inner_core_material ? m_inner : mat == body.core_material ? m_core : m_regolith) += b.p.mass[i];
    EXPECT_EQ(b.p.var(RHO)[i], mat == body.inner_core_material ? rho_i : mat == body.core_material ? rho_o : rho_r);
  }
  const double p_core = m_core / rho_o + m_inner / rho_i, p_inner = m_inner / rho_i;
  std::printf("core volume: particles %.0f m^3, Monte Carlo %.0f; inner cores %.0f, %.0f; regolith %.0f m^3\n", p_core,
              v_core, p_inner, v_inner, m_regolith / rho_r);
  // The lattice's surface error (measured below 0.3 %) and the Monte Carlo's
  // (0.2 % at 2e6 samples, 1 sigma) within 1 %: a wrong semi-axis, cant or
  // inner scale moves these by far more.
  EXPECT_NEAR(p_core / v_core, 1.0, 0.01);
  EXPECT_NEAR(p_inner / v_inner, 1.0, 0.01);
  EXPECT_NEAR(m_core + m_inner, rho_o * (v_core - v_inner) + rho_i * v_inner, 0.01 * (m_core + m_inner));

  // Every particle lies in its layer; every column reaches the surface.
  struct Column {
    double x, y, top = -1e9, bottom = 1e9, core_top = -1e9, core_bottom = 1e9;
  };
  std::map<std::pair<long long, long long>, Column> columns;
  for (std::size_t i = 0; i < b.p.n; ++i) {
    const Eigen::Vector3d x(b.p.var(X)[i], b.p.var(Y)[i], b.p.var(Z)[i]);
    const auto mat = static_cast<std::size_t>(b.p.material[i]);
    ASSERT_TRUE(mat == body.inner_core_material ? in_core(x, scale)
                : mat == body.core_material     ? in_core(x, 1.0) && !in_core(x, scale)
                                                : !in_core(x, 1.0) && phi(x) < level)
        << "particle at " << x.transpose() << " is not in its layer";
    Column& col = columns[{std::llround(x[0] * 1e3), std::llround(x[1] * 1e3)}];
    col.x = x[0], col.y = x[1];
    col.top = std::max(col.top, x[2]), col.bottom = std::min(col.bottom, x[2]);
    if (mat != body.material)
      col.core_top = std::max(col.core_top, x[2]), col.core_bottom = std::min(col.core_bottom, x[2]);
  }
  // The surface on a vertical line: scanned inwards in steps of dx/2 from 5 dx
  // beyond the column's last particle (which must be outside), then bisected.
  auto surface = [&](double x, double y, double from, double to) {
    const double step = (to > from ? 0.5 : -0.5) * dx;
    EXPECT_FALSE(inside({x, y, from})) << "material 5 spacings beyond column (" << x << ", " << y << ")";
    for (double z = from + step; (to - z) * step > 0; z += step)
      if (inside({x, y, z})) {
        double out = z - step, in = z;
        for (int it = 0; it < 30; ++it) (inside({x, y, 0.5 * (in + out)}) ? in : out) = 0.5 * (in + out);
        return in;
      }
    return std::nan("");
  };
  double deepest = 0, deepest_particles = 0, deepest_above = 0;
  const Column* at_top = nullptr;
  for (const auto& [key, col] : columns) {
    const double zt = surface(col.x, col.y, col.top + 5 * dx, col.bottom),
                 zb = surface(col.x, col.y, col.bottom - 5 * dx, col.top);
    ASSERT_GE(col.top, zt - dx - 1e-9) << "column (" << col.x << ", " << col.y << ") stops short of the surface";
    ASSERT_LE(col.bottom, zb + dx + 1e-9) << "column (" << col.x << ", " << col.y << ") stops short of the surface";
    if (col.core_top > -1e9) {
      // The cores' top on this line: the larger root of |diag(1/a) R^T (x + z e_z - c)|^2 = 1.
      double core_top = -1e9, core_bottom = 1e9;
      for (int k = 0; k < 2; ++k) {
        const Eigen::Vector3d q0 = (frame(k, {col.x, col.y, 0}).array() / a.array()).matrix();
        const Eigen::Vector3d r = ((R[k].transpose() * Eigen::Vector3d::UnitZ()).array() / a.array()).matrix();
        const double qa = r.squaredNorm(), qb = 2 * q0.dot(r), qc = q0.squaredNorm() - 1, disc = qb * qb - 4 * qa * qc;
        if (disc > 0) {
          core_top = std::max(core_top, (-qb + std::sqrt(disc)) / (2 * qa));
          core_bottom = std::min(core_bottom, (-qb - std::sqrt(disc)) / (2 * qa));
        }
      }
      if (core_top > -1e9) {
        deepest = std::max({deepest, zt - core_top, core_bottom - zb});
        deepest_above = std::max(deepest_above, zt - core_top);
        deepest_particles = std::max({deepest_particles, col.top - col.core_top, col.core_bottom - col.bottom});
      }
    }
    if (!at_top || std::hypot(col.x - top[0], col.y) < std::hypot(at_top->x - top[0], at_top->y)) at_top = &col;
  }
  ASSERT_NE(at_top, nullptr);
  const double depth_at_top = at_top->top - at_top->core_top;
  std::printf(
      "regolith depth above the core's highest point: %.2f m (requested %.1f); deepest: %.2f m from the "
      "particles, %.2f m from the surface (%.2f m above the cores)\n",
      depth_at_top, depth, deepest_particles, deepest, deepest_above);
  // Both ends are lattice points: within one spacing of the requested depth, the deepest within two.
  EXPECT_NEAR(depth_at_top, depth, dx + 1e-9);
  EXPECT_NEAR(deepest_particles, deepest, 2 * dx);
}

namespace {
double dist2(const Vec3& a, const Vec3& b) {
  return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
}
}  // namespace

// Random sections on the contact binary of ADRC n.d.: in the cores only (the
// regolith keeps its material), each core particle takes the copy of its own
// layer's material (outer or inner core) belonging to its nearest seed, every
// seed lies in a core, and the copies' yield strengths lie in the range.
TEST(Scene, ContactBinarySectionsAreInTheCores) {
  auto b = build(R"(
[run]
end_time = 1
seed = 7
[materials.outer]
base = "granite_core"
[materials.outer.strength]
model = "von_mises"
cohesion = "7 MPa"
shear_modulus = "8 GPa"
[materials.inner]
base = "granite_core"
[materials.inner.strength]
model = "von_mises"
cohesion = "200 MPa"
shear_modulus = "22 GPa"
[bodies.target])" +
                 kContactBinary + R"(material = "basalt"
core_material = "outer"
inner_core_material = "inner"
spacing = "2 m"
[bodies.target.sections]
count = 6
cohesion = ["7 MPa", "203 MPa"]
)");
  const SceneBody& body = b.scene.bodies[0];
  ASSERT_EQ(body.section_seeds.size(), 6u);
  ASSERT_EQ(body.section_core_materials.size(), 6u);
  EXPECT_TRUE(body.section_materials.empty());
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_GE(body.shape.binary.layer(body.section_seeds[k]), ContactBinary::core) << "seed " << k;
    const auto& [outer, inner] = body.section_core_materials[k];
    EXPECT_EQ(b.scene.materials[outer].name, "outer/section" + std::to_string(k));
    EXPECT_EQ(b.scene.materials[inner].name, "inner/section" + std::to_string(k));
    for (std::size_t m : {outer, inner}) {
      EXPECT_GE(b.scene.materials[m].solid.cohesion(), 7e6);
      EXPECT_LE(b.scene.materials[m].solid.cohesion(), 203e6);
    }
  }
  int in_cores = 0;
  for (std::size_t i = 0; i < b.p.n; ++i) {
    const Vec3 x{b.p.var(X)[i], b.p.var(Y)[i], b.p.var(Z)[i]};
    const auto mat = static_cast<std::size_t>(b.p.material[i]);
    const auto layer = body.shape.binary.layer(x);
    if (layer == ContactBinary::regolith) {
      ASSERT_EQ(mat, body.material) << "regolith particle " << i;
      continue;
    }
    std::size_t best = 0;
    for (std::size_t k = 1; k < 6; ++k)
      if (dist2(x, body.section_seeds[k]) < dist2(x, body.section_seeds[best])) best = k;
    ASSERT_EQ(mat, body.section_core_materials[best][layer == ContactBinary::inner_core ? 1 : 0]) << "particle " << i;
    ++in_cores;
  }
  EXPECT_GT(in_cores, 1000);
}

// A body given an initial `pressure` starts at it: each particle's u is the
// EOS's at its own density (here the kernel sum, which differs from particle
// to particle near the jump), so p = (gamma - 1) rho u is the body's pressure
// to round-off. Both keys at once, a porous material and an EOS whose pressure
// does not depend on u are refused with the key named.
TEST(Scene, BodyPressureSetsEachParticlesEnergyFromItsDensity) {
  const std::string head = R"(
[run]
end_time = 1
[numerics]
initial_density = "summation"
[materials.gas]
eos = "ideal_gas"
gamma = 1.4
[bodies.left]
shape = "box"
size = [1, 0.5, 0.5]
center = [-0.5, 0, 0]
material = "gas"
density = 1
spacing = 0.05
)";
  auto doc = config::Document::from_string(head + R"(pressure = 1
[bodies.right]
shape = "box"
size = [1, 0.5, 0.5]
center = [0.5, 0, 0]
material = "gas"
density = 0.125
spacing = 0.1
pressure = 0.1
)",
                                           "scene.toml");
  const Scene sc = read_scene(doc, "scene.toml");
  Sph sph = make_sph(sc);
  const Particles p = initial_particles(sc, sph);
  double spread = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < p.n; ++i) {
    const double want = p.body[i] == 0 ? 1.0 : 0.1;
    const double rho = p.var(RHO)[i];
    worst = std::max(worst, std::fabs(0.4 * rho * p.var(U)[i] / want - 1.0));
    spread = std::max(spread, std::fabs(rho / (p.body[i] == 0 ? 1.0 : 0.125) - 1.0));
  }
  // The bisection stops within 1e-15 of u; 1.5e-15 leaves the round-off of p = (gamma - 1) rho u.
  EXPECT_LT(worst, 1.5e-15) << "relative pressure error of the worst particle";
  EXPECT_GT(spread, 0.05) << "the summed densities should differ from the bodies' near the jump and the surface";
  auto refused = [&](const std::string& text, const std::string& what) {
    auto d = config::Document::from_string(text, "scene.toml");
    try {
      const Scene s = read_scene(d, "scene.toml");
      Sph sp = make_sph(s);
      initial_particles(s, sp);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("pressure"), std::string::npos) << e.what();
    }
  };
  refused(head + "pressure = 1\nenergy = 2.5\n", "energy and pressure");
  refused(R"(
[run]
end_time = 1
[materials.water]
eos = "murnaghan"
rho0 = 1000
K0 = 2.2e9
n = 7
[bodies.w]
shape = "box"
size = [1, 1, 1]
material = "water"
spacing = 0.25
pressure = 1e5
)",
          "Murnaghan");
  refused(R"(
[run]
end_time = 1
[materials.rock]
base = "basalt"
[materials.rock.porosity]
model = "p_alpha"
alpha0 = 1.5
[bodies.b]
shape = "box"
size = [1, 1, 1]
material = "rock"
spacing = 0.25
pressure = 1e5
)",
          "a porous material");
}

// The solid models' tables (read_solid_models, each model's Param list): a
// key the library entry has may be left out (basalt carries Rutz n.d.
// Table 1), a required key the library lacks is an error that names the
// table and the key, the defaults are the model struct's, and a model whose
// table is absent is off. Reference: docs/scenes.md's tables, which
// docs.solid_models checks against the same lists.
TEST(Scene, SolidModelTablesTakeLibraryValuesAndNameMissingKeys) {
  const std::string head = R"(
[run]
end_time = 1
[bodies.b]
shape = "sphere"
radius = "1 m"
material = "rock"
spacing = "0.5 m"
[materials.rock]
)";
  auto read = [&](const std::string& rest) {
    auto doc = config::Document::from_string(head + rest, "scene.toml");
    return read_scene(doc, "scene.toml");
  };
  const Scene basalt = read(R"(base = "basalt"
[materials.rock.strength]
model = "collins"
cohesion = "1 MPa"
[materials.rock.fracture]
model = "tensor"
[materials.rock.porosity]
model = "p_alpha"
porosity = 0.2
)");
  const SolidModel& s = basalt.materials[0].solid;
  ASSERT_STREQ(s.strength_name(), "collins");
  const Collins& c = std::get<Collins>(*s.strength);
  EXPECT_EQ(c.cohesion, 1e6);
  EXPECT_EQ(c.friction_angle_intact, 0.982793);  // the library's
  EXPECT_EQ(c.friction_intact, std::tan(0.982793));
  EXPECT_EQ(c.yield_max, 3.5e9);
  EXPECT_EQ(s.shear_modulus, 2.27e10);
  ASSERT_TRUE(s.tensor_damage());
  EXPECT_EQ(s.flaws()->weibull_k, 1e61);
  EXPECT_EQ(s.flaws()->initial_damage, 0.0);  // Weibull's default
  ASSERT_NE(s.p_alpha(), nullptr);
  EXPECT_DOUBLE_EQ(s.alpha0(), 1.25);
  EXPECT_EQ(s.p_alpha()->p_s, 2.13e8);
  EXPECT_GT(s.p_alpha()->c_0, s.p_alpha()->c_e);  // derived from the EOS at rest
  EXPECT_EQ(s.bulk_modulus, 2.67e10);

  auto refused = [&](const std::string& rest, const std::string& key) {
    try {
      read(rest);
      ADD_FAILURE() << "accepted a table without '" << key << "'";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(key), std::string::npos) << what;
    }
  };
  // Aluminium has a von Mises set only: Collins's angles are required.
  refused("base = \"aluminium\"\n[materials.rock.strength]\nmodel = \"collins\"\ncohesion = 1e6\n",
          "friction_angle_intact");
  refused("base = \"basalt\"\n[materials.rock.strength]\nmodel = \"von_mises\"\n", "cohesion");
  refused(
      "base = \"basalt\"\n[materials.rock.strength]\nmodel = \"collins\"\ncohesion = 1e6\n"
      "[materials.rock.porosity]\nmodel = \"epsilon_alpha\"\nalpha0 = 1.5\neps_e = -1e-3\nkappa = 0.9\n",
      "alpha_x");

  const Scene dust = read(R"(base = "silica_dust"
[materials.rock.porosity]
model = "filling_factor"
filling_factor = 0.3
K0 = "5 kPa"
)");
  const FillingFactor* f = dust.materials[0].solid.filling_factor();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->K0, 5e3);
  EXPECT_EQ(f->phi_rbd, FillingFactor{}.phi_rbd);
  EXPECT_FALSE(dust.materials[0].solid.has_strength());
  EXPECT_FALSE(dust.materials[0].solid.fractures());
}

// A cylinder along x with a bore (a tube) holds the mass of its annulus,
// pi (R^2 - r^2) H rho, within the lattice's surface error (measured
// +0.59 % at R/dx = 20, r/dx = 10; bound 1 %), and only particles between
// the two radii and within half the height. A velocity wave gives each
// particle A p sin(2 pi x.k / lambda) on top of the bulk velocity; a
// radial velocity points away from the centre. Reference: the geometry.
TEST(Scene, CylinderTubeAndVelocityFields) {
  const double pi = constants::pi;
  auto b = build(R"(
[run]
end_time = 1
[bodies.tube]
shape = "cylinder"
axis = "x"
radius = 10
inner_radius = 5
height = 8
center = [1, 2, 3]
material = "basalt"
spacing = 0.5
velocity = [1, 0, 0]
[bodies.tube.velocity_wave]
amplitude = 2
wavelength = 4
direction = [1, 0, 0]
polarisation = [0, 0, 3]
[bodies.wind]
shape = "sphere"
radius = 3
center = [40, 0, 0]
material = "ice"
spacing = 0.5
radial_velocity = -2
)");
  const double M = 2860 * pi * (100 - 25) * 8;
  EXPECT_NEAR(body_mass(b.p, 0), M, 0.01 * M) << "measured " << body_mass(b.p, 0) / M - 1;
  std::printf("tube mass %+.4f of pi (R^2 - r^2) H rho\n", body_mass(b.p, 0) / M - 1);
  double worst = 0;
  for (std::size_t i = 0; i < b.p.n; ++i) {
    const double x = b.p.var(X)[i], y = b.p.var(Y)[i] - 2, z = b.p.var(Z)[i] - 3;
    if (b.p.body[i] == 0) {
      const double r = std::hypot(y, z);
      ASSERT_GE(r, 5.0);
      ASSERT_LT(r, 10.0);
      ASSERT_LT(std::fabs(x - 1), 4.0);
      worst = std::max(worst, std::fabs(b.p.var(VX)[i] - 1.0) + std::fabs(b.p.var(VY)[i]) +
                                  std::fabs(b.p.var(VZ)[i] - 2.0 * std::sin(2 * pi * x / 4)));
    } else {
      const double dx = x - 40, Y0 = b.p.var(Y)[i], Z0 = b.p.var(Z)[i], r = std::sqrt(dx * dx + Y0 * Y0 + Z0 * Z0);
      worst = std::max(worst, std::fabs(b.p.var(VX)[i] + 2.0 * dx / r));
    }
  }
  EXPECT_LT(worst, 1e-12) << "largest velocity error";
}

// initial_stress = "spin_equilibrium" on a tube spinning about x in a box
// periodic along x, checked against the properties that define the long
// rotating cylinder's equilibrium (Timoshenko & Goodier 1970, section 32)
// rather than against the formula itself: (1) the SPH acceleration of the
// interior particles (more than a support radius from either surface) is
// the centripetal -w^2 r; (2) the radial stress, which has the form
// A + B/r^2 + C r^2, vanishes on both free surfaces; (3) plane strain,
// sigma_x = nu (sigma_r + sigma_theta); (4) each particle's density gives the
// pressure -tr(sigma)/3 through the EOS. Without the prestress (1) fails by
// 100 %; the tube's bore terms (B/r^2) are what (2) checks.
TEST(Scene, SpinEquilibriumHoldsTheRotatingTubeInBalance) {
  // (eta = 1.3, at which the measures below were taken; the period of 8
  // spacings holds three support radii only up to eta = 1.33)
  const std::string head = R"(
[run]
end_time = 1
[numerics]
h_max = 0.1
eta = 1.3
[boundaries]
periodic_x = true
box_min = [0, -2, -2]
box_max = [0.4, 2, 2]
[materials.matrix]
eos = "murnaghan"
rho0 = 1000
K0 = 5e7
n = 4
[materials.matrix.strength]
model = "von_mises"
shear_modulus = 2.5e7
cohesion = 1e12
[bodies.tube]
shape = "cylinder"
axis = "x"
radius = 1
inner_radius = 0.4
height = 0.4
center = [0.2, 0, 0]
material = "matrix"
spacing = 0.05
)";
  const double w = 20.0, a = 0.4, b = 1.0, rho0 = 1000.0, K = 5e7, mu = 2.5e7;
  const double nu = (3 * K - 2 * mu) / (2 * (3 * K + mu)), scale = rho0 * w * w * b * b;
  auto doc = config::Document::from_string(
      head + "angular_velocity = [20, 0, 0]\ninitial_stress = \"spin_equilibrium\"\n", "scene.toml");
  const Scene sc = read_scene(doc, "scene.toml");
  Sph sph = make_sph(sc);
  Particles p = initial_particles(sc, sph);
  std::vector<double> d(p.state.size());
  sph.derivatives(p, p.state.data(), d.data());
  const double support = 2 * p.var(H)[0];
  double acc = 0, plane = 0, eos = 0;
  std::size_t inner = 0;
  Eigen::MatrixXd basis(static_cast<Eigen::Index>(p.n), 3);
  Eigen::VectorXd radial(static_cast<Eigen::Index>(p.n));
  for (std::size_t i = 0; i < p.n; ++i) {
    const double y = p.var(Y)[i], z = p.var(Z)[i], r = std::hypot(y, z), c = y / r, s = z / r;
    const SolidState st = sph.solid_state(p, p.state.data(), i, p.var(RHO)[i]);
    const auto& sg = st.sigma;  // xx yy zz xy xz yz
    const double s_r = sg[1] * c * c + sg[2] * s * s + 2 * sg[5] * c * s;
    const double s_t = sg[1] * s * s + sg[2] * c * c - 2 * sg[5] * c * s;
    const auto row = static_cast<Eigen::Index>(i);
    basis(row, 0) = 1, basis(row, 1) = 1 / (r * r), basis(row, 2) = r * r;
    radial(row) = s_r;
    plane = std::max(plane, std::fabs(sg[0] - nu * (s_r + s_t)) / scale);
    eos = std::max(eos, std::fabs(st.eos.pressure + (sg[0] + sg[1] + sg[2]) / 3) / scale);
    if (r < a + support || r > b - support) continue;
    const double a_r = d[VY * p.n + i] * c + d[VZ * p.n + i] * s;
    acc += (a_r / (-w * w * r) - 1) * (a_r / (-w * w * r) - 1);
    ++inner;
  }
  const Eigen::Vector3d fit = basis.colPivHouseholderQr().solve(radial);
  const double at_a = (fit[0] + fit[1] / (a * a) + fit[2] * a * a) / scale, at_b = (fit[0] + fit[1] + fit[2]) / scale;
  acc = std::sqrt(acc / static_cast<double>(inner));
  std::printf(
      "spinning tube (%zu particles, %zu interior): rms error of the centripetal acceleration %.3e; sigma_r on the "
      "surfaces %.1e, %.1e; plane strain %.1e; EOS pressure %.1e (of rho w^2 R^2)\n",
      p.n, inner, acc, at_a, at_b, plane, eos);
  // Measured 1.9e-2 (the SPH gradient's error on the cubic lattice); 2.8e-2.
  EXPECT_LT(acc, 2.8e-2) << "rms relative error of the interior particles' acceleration against -w^2 r";
  EXPECT_LT(std::fabs(at_a), 1e-12) << "sigma_r on the bore";
  EXPECT_LT(std::fabs(at_b), 1e-12) << "sigma_r on the outer surface";
  EXPECT_LT(plane, 1e-12) << "sigma_x - nu (sigma_r + sigma_theta), largest";
  EXPECT_LT(eos, 1e-9) << "EOS pressure against -tr(sigma)/3, largest";
  auto refused = [&](const std::string& extra, const std::string& says) {
    try {
      auto bad = config::Document::from_string(head + extra, "scene.toml");
      const Scene s = read_scene(bad, "scene.toml");
      Sph sp = make_sph(s);
      initial_particles(s, sp);
      ADD_FAILURE() << "accepted: " << extra;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused("angular_velocity = [0, 0, 20]\ninitial_stress = \"spin_equilibrium\"\n", "along the cylinder's axis");
  refused("angular_velocity = [20, 0, 0]\ninitial_stress = \"spin\"\n", "spin_equilibrium");
  std::string open = head;
  open.replace(open.find("periodic_x = true"), 17, "periodic_y = true");
  try {
    auto bad = config::Document::from_string(
        open + "angular_velocity = [20, 0, 0]\ninitial_stress = \"spin_equilibrium\"\n", "scene.toml");
    const Scene s = read_scene(bad, "scene.toml");
    Sph sp = make_sph(s);
    initial_particles(s, sp);
    ADD_FAILURE() << "accepted a box that is not periodic along the axis";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("periodic_x = true"), std::string::npos) << e.what();
  }
}

// numerics.time_bins: read and checked; individual steps are refused where
// they are not built (ARKODE), naming the key; self-gravity takes them.
TEST(Scene, TimeBinsAreReadAndRefusedWhereNotBuilt) {
  const std::string head = R"(
[run]
end_time = 1
[bodies.ball]
shape = "sphere"
radius = 1
material = "basalt"
spacing = 0.5
)";
  auto read = [&](const std::string& extra) {
    auto doc = config::Document::from_string(head + extra, "scene.toml");
    return read_scene(doc, "scene.toml");
  };
  const Scene sc = read("[numerics]\ntime_bins = 4\ntime_bin_gap = 2\n");
  EXPECT_EQ(sc.sph.time_bins, 4);
  EXPECT_EQ(sc.sph.time_bin_gap, 2);
  EXPECT_EQ(read("").sph.time_bins, 0) << "one global step by default";
  auto refused = [&](const std::string& extra, const std::string& says) {
    try {
      read(extra);
      ADD_FAILURE() << "accepted: " << extra;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused("[numerics]\ntime_bins = 21\n", "numerics.time_bins");
  refused("[numerics]\ntime_bins = 2\ntime_bin_gap = 0\n", "numerics.time_bin_gap");
  refused("[numerics]\nintegrator = \"arkode\"\ntime_bins = 2\n", "built for the leapfrog");
  const Scene grav = read("[numerics]\ntime_bins = 2\n[physics]\nself_gravity = true\n");
  EXPECT_TRUE(grav.sph.self_gravity && grav.sph.time_bins == 2) << "self-gravity runs with time bins";
}
