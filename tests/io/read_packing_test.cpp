#include "cellstress/io/read_packing.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <tuple>

#include "cellstress/io/content_hash.hpp"
#include "input_error_matchers.hpp"

#include <unistd.h>

using namespace cellstress::io;

namespace {

const std::string data_dir = CELLSTRESS_DATA_DIR;

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = (std::filesystem::temp_directory_path() / ("cellstress_read_packing_" + name + "_" + std::to_string(::getpid()))).string();
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(ReadPackingFile, RecognisesTheNativeFormat) {
  const Packing p = read_packing_file(data_dir + "/samples/three_discs.packing", {});
  EXPECT_EQ(p.discs.size(), 3u);
  EXPECT_EQ(p.source, data_dir + "/samples/three_discs.packing");
}

TEST(ReadPackingFile, RecognisesALammpsAtomDumpAndReadsPositionsOnly) {
  const Packing p = read_packing_file(data_dir + "/lammps/discs.atoms", {});
  EXPECT_EQ(p.discs.size(), 40u);
  EXPECT_FALSE(p.has_forces);
  EXPECT_TRUE(p.contacts.empty());
}

TEST(ReadPackingFile, RecordsTheContentHashOfEachFileRead) {
  const auto hash_of_file = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return content_hash(in, path);
  };
  const std::string native = data_dir + "/samples/three_discs.packing";
  const Packing p = read_packing_file(native, {});
  EXPECT_EQ(p.source_hash, hash_of_file(native));
  EXPECT_FALSE(p.contacts_source_hash);
  ReadOptions options;
  options.contacts_path = data_dir + "/lammps/discs.contacts";
  const Packing lammps = read_packing_file(data_dir + "/lammps/discs.atoms", options);
  EXPECT_EQ(lammps.source_hash, hash_of_file(data_dir + "/lammps/discs.atoms"));
  EXPECT_EQ(lammps.contacts_source_hash, hash_of_file(options.contacts_path));
  // One byte more (a trailing comment line) is another input.
  std::ifstream in(native, std::ios::binary);
  const std::string copy = write_temp("copy", std::string(std::istreambuf_iterator<char>(in), {}) + "# copy\n");
  EXPECT_NE(read_packing_file(copy, {}).source_hash, p.source_hash);
}

TEST(ReadPackingFile, UnknownFormatEmptyAndMissingFiles) {
  expect_input_error([] { read_packing_file(write_temp("unknown", "x y r\n1 2 3\n"), {}); },
                     write_temp("unknown", "x y r\n1 2 3\n"), 1, "unknown format");
  const std::string empty = write_temp("empty", "");
  expect_input_error([&] { read_packing_file(empty, {}); }, empty, 0, "empty file");
  expect_input_error([] { read_packing_file("/nonexistent/packing", {}); }, "/nonexistent/packing", 0, "cannot open");
  expect_input_error([] { read_packing_file(data_dir, {}); }, data_dir, 0, "is a directory");
}

TEST(ReadPackingFile, ContactsFileGoesWithLammpsOnly) {
  ReadOptions options;
  options.contacts_path = data_dir + "/lammps/discs.contacts";
  expect_input_error([&] { read_packing_file(data_dir + "/samples/three_discs.packing", options); }, options.contacts_path,
                     0, "goes with a LAMMPS atom dump only");
}

TEST(ReadPackingFile, BadContactColumnsNameTheContactsFile) {
  ReadOptions options;
  options.contacts_path = data_dir + "/lammps/discs.contacts";
  options.contact_columns = "i=c_pa[1],j=c_pa[2]";
  expect_input_error([&] { read_packing_file(data_dir + "/lammps/discs.atoms", options); }, options.contacts_path, 0,
                     "key 'fx' is missing");
}

// data/samples/lammps_discs40.packing was written from data/lammps/discs.*
// by save_native_packing: both must give the same numbers, bit for bit.
TEST(ReadPackingFile, NativeCopyOfTheLammpsSampleIsIdentical) {
  ReadOptions options;
  options.contacts_path = data_dir + "/lammps/discs.contacts";
  const Packing lammps = read_packing_file(data_dir + "/lammps/discs.atoms", options);
  const Packing native = read_packing_file(data_dir + "/samples/lammps_discs40.packing", {});
  EXPECT_EQ(native.box.lx(), lammps.box.lx());
  EXPECT_EQ(native.box.ly(), lammps.box.ly());
  ASSERT_EQ(native.discs.size(), lammps.discs.size());
  for (std::size_t k = 0; k < native.discs.size(); ++k) {
    const Disc &a = native.discs[k], &b = lammps.discs[k];
    EXPECT_EQ(std::tie(a.id, a.x, a.y, a.r, a.vx, a.vy, a.omega), std::tie(b.id, b.x, b.y, b.r, b.vx, b.vy, b.omega));
  }
  ASSERT_EQ(native.contacts.size(), lammps.contacts.size());
  for (std::size_t k = 0; k < native.contacts.size(); ++k) {
    const Contact &a = native.contacts[k], &b = lammps.contacts[k];
    EXPECT_EQ(std::tie(a.i, a.j, a.image.x, a.image.y, a.fx, a.fy), std::tie(b.i, b.j, b.image.x, b.image.y, b.fx, b.fy));
  }
  EXPECT_TRUE(native.has_forces);
  EXPECT_EQ(*find_metadata(native, "lammps_timestep"), "40000");
  EXPECT_EQ(*find_metadata(native, "protocol"), "iso");
}
