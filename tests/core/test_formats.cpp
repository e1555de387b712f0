// SPDX-License-Identifier: GPL-3.0-or-later
// File formats: round trip of every format through the writer and the
// validating reader, and validation catching a missing dataset, a wrong
// shape, a wrong format name and a writer that breaks its schema.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <filesystem>

#include "../support/temp_dir.hpp"
#include "../support/sample_files.hpp"
#include "rubble/core/formats.hpp"

using namespace rubble;
using formats::Format;
namespace fs = std::filesystem;

namespace {
fs::path temp_dir() { return samples::temp_dir("rubble_fmt"); }

bool has_problem(const formats::Report& r, const std::string& text) {
  for (const auto& p : r.problems)
    if (p.find(text) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST(Formats, StateRoundTrip) {
  auto dir = temp_dir();
  auto s = samples::write_sample_state(dir / "state.h5");
  auto f = formats::open(dir / "state.h5", Format::state);
  EXPECT_DOUBLE_EQ(formats::file_time(f), 0.25);
  EXPECT_EQ(formats::file_step(f), 42);
  EXPECT_NE(formats::file_parameters(f).find("material = \"basalt\""), std::string::npos);
  EXPECT_EQ(formats::read_field<double>(f, "PartType0", "Coordinates", 3), s.coordinates);
  EXPECT_EQ(formats::read_field<double>(f, "PartType0", "Velocities", 3), s.velocities);
  EXPECT_EQ(formats::read_field<double>(f, "PartType0", "Density", 1), s.density);
  EXPECT_EQ(formats::read_field<double>(f, "PartType0", "DeviatoricStress", 6), s.deviatoric_stress);
  EXPECT_EQ(formats::read_field<std::int64_t>(f, "PartType0", "ParticleIDs", 1), s.ids);
  EXPECT_EQ(formats::read_field<std::int32_t>(f, "PartType0", "BodyIDs", 1), s.body_ids);
  EXPECT_THROW(formats::read_field<double>(f, "PartType0", "Density", 3), InputError);

  auto header = f.group("Header");
  EXPECT_EQ(header.attribute_string("Code"), "rubble");
  EXPECT_EQ(header.attribute_string("Format"), "rubble-state");
  EXPECT_EQ(header.attribute_ints("NumPart_ThisFile"), (std::vector<std::int64_t>{64, 0, 0, 0, 0, 0}));
  EXPECT_DOUBLE_EQ(header.attribute_double("BoxSize"), 3.0);  // lattice spans [-1.5, 1.5]
  auto dens = f.group("PartType0").dataset("Density");
  EXPECT_EQ(dens.attribute_string("units"), "kg/m^3");
  EXPECT_DOUBLE_EQ(dens.attribute_double("U_M exponent"), 1.0);
  EXPECT_DOUBLE_EQ(dens.attribute_double("U_L exponent"), -3.0);
  EXPECT_DOUBLE_EQ(dens.attribute_double("Conversion factor to CGS (not including cosmology)"), 1e-3);
  auto mat = f.group("Materials").group("basalt");
  EXPECT_EQ(mat.attribute_int("MaterialID"), 0);
  EXPECT_DOUBLE_EQ(mat.attribute_double("bulk_modulus"), 2.67e10);
  EXPECT_EQ(mat.attribute_string("eos"), "tillotson");
  auto params = f.group("Parameters");
  EXPECT_DOUBLE_EQ(params.attribute_double("bodies.target.radius"), 2.0);
  EXPECT_EQ(params.attribute_string("bodies.target.shape"), "sphere");
  EXPECT_FALSE(f.group("Provenance").attribute_string("CodeVersion").empty());
  fs::remove_all(dir);
}

TEST(Formats, BodiesAndFragmentsRoundTrip) {
  auto dir = temp_dir();
  samples::write_sample_bodies(dir / "bodies.h5", 10);
  auto b = formats::open(dir / "bodies.h5", Format::bodies);
  EXPECT_EQ(formats::read_field<double>(b, "PartType1", "Radii", 1).size(), 10u);
  EXPECT_EQ(formats::read_field<std::int64_t>(b, "PartType1", "ParticleIDs", 1).front(), 100);
  EXPECT_EQ(b.group("Header").attribute_ints("NumPart_ThisFile")[1], 10);

  samples::write_sample_fragments(dir / "fragments.h5");
  auto fr = formats::open(dir / "fragments.h5", Format::fragments);
  EXPECT_EQ(fr.group("Fragments").attribute_int("Count"), 3);
  EXPECT_EQ(formats::read_field<double>(fr, "Fragments", "Masses", 1), (std::vector<double>{5e9, 2e8, 1e7}));
  EXPECT_EQ(formats::read_field<std::int64_t>(fr, "Membership", "FragmentIDs", 1),
            (std::vector<std::int64_t>{0, 0, 1, 2}));
  EXPECT_EQ(fr.group("Statistics").group("size").dataset("CDF").read<double>().back(), 1.0);
  fs::remove_all(dir);
}

TEST(Formats, DispersionFilesNeedTheirDebrisGroup) {
  auto dir = temp_dir();
  {
    formats::Writer w(dir / "d.h5", Format::dispersion);
    w.set_parameters_text("[orbits]\nlead_time = 10.0\n");
    const std::vector<double> one{1, 2}, three(6, 0.5);
    const std::vector<std::int64_t> flags{1, 0};
    using formats::Column;
    std::vector<Column> cols;
    for (const char* n : {"Masses", "Radii", "ClosestApproachDistances", "ClosestApproachTimes", "ImpactParameters"}) {
      const auto* spec = formats::find_field(formats::spec(Format::dispersion).groups[0], n);
      ASSERT_NE(spec, nullptr) << n;
      cols.push_back(Column{n, std::string(spec->units), 1, std::span<const double>(one), {}});
    }
    for (const char* n : {"DeltaVelocities", "Coordinates", "Velocities"})
      cols.push_back(Column{n, n == std::string("Coordinates") ? "m" : "m/s", 3, std::span<const double>(three), {}});
    cols.push_back(Column{"ImpactFlags", "1", 1, std::span<const std::int64_t>(flags), {}});
    w.add_group("Debris", 2, cols);
    w.commit();
  }
  auto f = formats::open(dir / "d.h5", Format::dispersion);
  EXPECT_EQ(f.group("Header").attribute_string("Format"), "rubble-dispersion");
  EXPECT_EQ(formats::read_field<std::int64_t>(f, "Debris", "ImpactFlags", 1), (std::vector<std::int64_t>{1, 0}));
  // Without the Debris group the writer refuses to commit.
  {
    formats::Writer w(dir / "empty.h5", Format::dispersion);
    EXPECT_THROW(w.commit(), Error);
  }
  EXPECT_FALSE(fs::exists(dir / "empty.h5"));
  fs::remove_all(dir);
}

TEST(Formats, ValidationCatchesMissingDataset) {
  auto dir = temp_dir();
  samples::write_sample_state(dir / "s.h5");
  {
    auto f = h5::File::open_rw(dir / "s.h5");
    ASSERT_GE(H5Ldelete(f.id(), "/PartType0/SoundSpeed", H5P_DEFAULT), 0);
  }
  auto r = formats::validate(h5::File::open(dir / "s.h5"));
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_problem(r, "/PartType0/SoundSpeed: missing (required in rubble-state)"));
  try {
    formats::open(dir / "s.h5", Format::state);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/PartType0/SoundSpeed: missing"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(Formats, ValidationCatchesWrongShape) {
  auto dir = temp_dir();
  samples::write_sample_state(dir / "s.h5");
  {
    auto f = h5::File::open_rw(dir / "s.h5");
    ASSERT_GE(H5Ldelete(f.id(), "/PartType0/Velocities", H5P_DEFAULT), 0);
    std::vector<double> v(64 * 2, 0.0);
    auto d = f.group("PartType0").write<double>("Velocities", v, 2);
    formats::write_unit_attributes(d, "m/s", "");
  }
  auto r = formats::validate(h5::File::open(dir / "s.h5"));
  EXPECT_TRUE(has_problem(r, "/PartType0/Velocities: shape [64, 2], expected [64, 3]"));
  fs::remove_all(dir);
}

TEST(Formats, ValidationCatchesWrongFormatNameAndUnits) {
  auto dir = temp_dir();
  samples::write_sample_state(dir / "s.h5");
  {
    auto f = h5::File::open_rw(dir / "s.h5");
    f.group("Header").set_attribute("Format", "rubble-stat");
    f.group("PartType0").dataset("Density").set_attribute("units", "g/cm^3");
  }
  auto r = formats::validate(h5::File::open(dir / "s.h5"));
  EXPECT_TRUE(has_problem(r, "/Header: unknown Format 'rubble-stat'"));
  {
    auto f = h5::File::open_rw(dir / "s.h5");
    f.group("Header").set_attribute("Format", "rubble-state");
  }
  r = formats::validate(h5::File::open(dir / "s.h5"));
  EXPECT_TRUE(has_problem(r, "/PartType0/Density: units 'g/cm^3', expected 'kg/m^3'"));
  fs::remove_all(dir);
}

TEST(Formats, OpenRejectsOtherFormatAndForeignFiles) {
  auto dir = temp_dir();
  samples::write_sample_bodies(dir / "b.h5");
  try {
    formats::open(dir / "b.h5", Format::state);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "b.h5").string() + ": is a rubble-bodies file, expected rubble-state");
  }
  {
    auto f = h5::File::create(dir / "foreign.h5");
    f.create_group("Header");
  }
  EXPECT_THROW(formats::open(dir / "foreign.h5", Format::state), InputError);
  fs::remove_all(dir);
}

TEST(Formats, WriterRefusesToBreakTheSchema) {
  auto dir = temp_dir();
  std::vector<double> x(6, 0.0), m(2, 1.0);
  // Missing required datasets: commit fails and nothing appears under the name.
  {
    formats::Writer w(dir / "bad.h5", Format::bodies);
    w.add_group("PartType1", 2,
                {formats::Column{"Coordinates", "m", 3, std::span<const double>(x), ""},
                 formats::Column{"Masses", "kg", 1, std::span<const double>(m), ""}});
    EXPECT_THROW(w.commit(), RunError);
  }
  EXPECT_FALSE(fs::exists(dir / "bad.h5"));
  EXPECT_TRUE(fs::is_empty(dir));
  // Wrong units or column count for a known field.
  {
    formats::Writer w(dir / "bad2.h5", Format::bodies);
    EXPECT_THROW(w.add_group("PartType1", 2, {formats::Column{"Masses", "g", 1, std::span<const double>(m), ""}}),
                 RunError);
    EXPECT_THROW(w.add_group("Fragments", 2, {}), RunError);  // not a group of rubble-bodies
  }
  {
    formats::Writer w(dir / "bad3.h5", Format::bodies);
    EXPECT_THROW(w.add_group("PartType1", 3, {formats::Column{"Masses", "kg", 1, std::span<const double>(m), ""}}),
                 RunError);  // 2 values for 3 rows
  }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}
