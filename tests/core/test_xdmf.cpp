// SPDX-License-Identifier: GPL-3.0-or-later
// XDMF sidecars: every HDF5 reference in the XML names a dataset that exists
// with the stated dimensions; series files are temporal collections.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "../support/temp_dir.hpp"
#include "../support/sample_files.hpp"
#include "rubble/core/h5.hpp"
#include "rubble/core/xdmf.hpp"

using namespace rubble;
namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
fs::path temp_dir() { return samples::temp_dir("rubble_xdmf"); }
}  // namespace

TEST(Xdmf, SidecarReferencesExistingDatasets) {
  auto dir = temp_dir();
  samples::write_sample_state(dir / "state.h5");
  ASSERT_TRUE(fs::exists(dir / "state.xmf"));
  std::string xml = slurp(dir / "state.xmf");
  EXPECT_NE(xml.find("TopologyType=\"Polyvertex\" NumberOfElements=\"64\""), std::string::npos);
  EXPECT_NE(xml.find("<Time Value=\"0.25\"/>"), std::string::npos);
  EXPECT_NE(xml.find("Name=\"DeviatoricStress\" AttributeType=\"Matrix\""), std::string::npos);
  EXPECT_NE(xml.find("Name=\"Velocities\" AttributeType=\"Vector\""), std::string::npos);
  EXPECT_NE(xml.find("Name=\"Density\" AttributeType=\"Scalar\""), std::string::npos);

  auto f = h5::File::open(dir / "state.h5");
  std::regex item("<DataItem Dimensions=\"([0-9 ]+)\"[^>]*>state\\.h5:([^<]+)</DataItem>");
  int n = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), item); it != std::sregex_iterator(); ++it, ++n) {
    std::string dims = (*it)[1], path = (*it)[2];
    ASSERT_TRUE(f.has(path.substr(1))) << path;
    auto shape = f.group("PartType0").dataset(path.substr(path.rfind('/') + 1)).shape();
    std::string expect;
    for (size_t k = 0; k < shape.size(); ++k) expect += (k ? " " : "") + std::to_string(shape[k]);
    EXPECT_EQ(dims, expect) << path;
  }
  EXPECT_EQ(n, 13);  // every dataset of the sample state
  fs::remove_all(dir);
}

TEST(Xdmf, SeriesIsATemporalCollection) {
  auto dir = temp_dir();
  samples::write_sample_state(dir / "state_0000.h5");
  samples::write_sample_bodies(dir / "bodies_0001.h5");
  xdmf::write_series(dir / "series.xmf", {dir / "state_0000.h5", dir / "bodies_0001.h5"});
  std::string xml = slurp(dir / "series.xmf");
  EXPECT_NE(xml.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_NE(xml.find("<Time Value=\"0.25\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<Time Value=\"3600\"/>"), std::string::npos);
  EXPECT_NE(xml.find(">state_0000.h5:/PartType0/Coordinates<"), std::string::npos);
  EXPECT_NE(xml.find(">bodies_0001.h5:/PartType1/Coordinates<"), std::string::npos);
  fs::remove_all(dir);
}
