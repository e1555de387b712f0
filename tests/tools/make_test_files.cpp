// SPDX-License-Identifier: GPL-3.0-or-later
// Writes the files the CLI and Python tests inspect: good files of every
// format and broken ones (truncated, text, foreign HDF5, missing dataset).
#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "../support/sample_files.hpp"
#include "rubble/core/h5.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_test_files DIR\n");
    return 2;
  }
  namespace fs = std::filesystem;
  fs::path dir = argv[1];
  fs::create_directories(dir);
  rubble::samples::write_sample_state(dir / "state.h5");
  rubble::samples::write_sample_bodies(dir / "bodies.h5");
  rubble::samples::write_sample_fragments(dir / "fragments.h5");

  // Truncated: the first half of a good file.
  {
    std::ifstream in(dir / "state.h5", std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(dir / "truncated.h5", std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  // Text under an .h5 name.
  std::ofstream(dir / "notes.h5") << "these are notes, not HDF5\n";
  // HDF5 that is not a rubble file.
  {
    auto f = rubble::h5::File::create(dir / "foreign.h5");
    std::vector<double> x{1, 2, 3};
    f.write<double>("x", x);
  }
  // A rubble-state file with its Density dataset removed.
  fs::copy_file(dir / "state.h5", dir / "missing_density.h5", fs::copy_options::overwrite_existing);
  {
    auto f = rubble::h5::File::open_rw(dir / "missing_density.h5");
    if (H5Ldelete(f.id(), "/PartType0/Density", H5P_DEFAULT) < 0) {
      std::fprintf(stderr, "make_test_files: cannot delete Density\n");
      return 1;
    }
  }
  std::printf("test files written to %s\n", dir.c_str());
  return 0;
}
