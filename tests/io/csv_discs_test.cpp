#include "cellstress/io/csv_discs.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cellstress/io/read_packing.hpp"
#include "input_error_matchers.hpp"

#include <unistd.h>

using namespace cellstress::io;

namespace {

Packing read_discs(const std::string& text) {
  std::istringstream in(text);
  return read_csv_discs(in, "d.csv");
}

void expect_disc_error(const std::string& text, long line, const std::string& words) {
  expect_input_error([&] { read_discs(text); }, "d.csv", line, words);
}

void read_contacts(const std::string& text, Packing& packing, ForceOn force_on = ForceOn::i,
                   const std::string& spec = default_csv_contact_columns) {
  std::istringstream in(text);
  read_csv_contacts(in, "c.csv", parse_contact_columns(spec), force_on, packing);
}

void expect_contact_error(const std::string& discs, const std::string& contacts, long line, const std::string& words) {
  Packing packing = read_discs(discs);
  expect_input_error([&] { read_contacts(contacts, packing); }, "c.csv", line, words);
}

// A file in a fresh temporary folder, removed with it.
class TemporaryFiles {
 public:
  TemporaryFiles() : folder_(std::filesystem::temp_directory_path() / ("csv_discs_test." + std::to_string(getpid()))) {
    std::filesystem::create_directories(folder_);
  }
  ~TemporaryFiles() { std::filesystem::remove_all(folder_); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = (folder_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

 private:
  std::filesystem::path folder_;
};

// Three discs in a row: 1 and 2 touch (overlap 0.1), 3 is apart.
const std::string row_of_three = "id,x,y,r\n1,1,2,0.5\n2,1.9,2,0.5\n3,5,2.5,1\n";

}  // namespace

TEST(CsvDiscs, TheBoxIsTheBoundingBoxOfTheDiscsOpenAndAtTheOrigin) {
  const Packing p = read_discs(row_of_three);
  ASSERT_EQ(p.discs.size(), 3u);
  EXPECT_FALSE(p.box.periodic_x());
  EXPECT_FALSE(p.box.periodic_y());
  EXPECT_TRUE(p.walls.empty());
  // x from 1 - 0.5 to 5 + 1, y from 2 - 0.5 to 2.5 + 1.
  EXPECT_DOUBLE_EQ(p.box.lx(), 5.5);
  EXPECT_DOUBLE_EQ(p.box.ly(), 2);
  EXPECT_DOUBLE_EQ(p.discs[0].x, 0.5);
  EXPECT_DOUBLE_EQ(p.discs[0].y, 0.5);
  EXPECT_DOUBLE_EQ(p.discs[2].x, 4.5);
  EXPECT_EQ(p.discs[2].line, 4);
  EXPECT_FALSE(p.has_forces);
  EXPECT_FALSE(p.has_velocities);
  ASSERT_EQ(p.notes.size(), 1u);
  EXPECT_NE(p.notes[0].find("shifted by (-0.5, -1.5)"), std::string::npos) << p.notes[0];
}

TEST(CsvDiscs, AGivenBoxWithWallsCommentsBlanksAndColumnsInAnyOrder) {
  const Packing p = read_discs(
      "# photoelastic discs, frame 12\n"
      "# cellstress box 0 6 -1 3\n"
      "# cellstress walls ylo yhi\n"
      "\n"
      "frame, r, id, y, x, mass, bx, by\r\n"
      "12, 0.5, 7, -0.5, 1, 0.2, 0, -1.96\r\n"
      "# a comment between rows\n"
      "12, 0.5, 8, 2.6, 3, 0.2, 0, -1.96\r\n");
  EXPECT_DOUBLE_EQ(p.box.lx(), 6);
  EXPECT_DOUBLE_EQ(p.box.ly(), 4);
  ASSERT_EQ(p.walls.size(), 2u);
  EXPECT_EQ(p.walls[0].face, BoxFace::ylo);
  EXPECT_EQ(p.walls[0].line, 3);
  EXPECT_EQ(p.discs[0].id, 7);
  EXPECT_DOUBLE_EQ(p.discs[0].y, 0.5);
  EXPECT_DOUBLE_EQ(p.discs[1].x, 3);
  EXPECT_DOUBLE_EQ(p.discs[1].mass, 0.2);
  ASSERT_EQ(p.body_forces.size(), 2u);
  EXPECT_DOUBLE_EQ(p.body_forces[1].y, -1.96);
  EXPECT_EQ(p.discs[1].line, 8);
  ASSERT_EQ(p.notes.size(), 2u);
  EXPECT_EQ(p.notes[1], "columns of d.csv not read: frame");
}

TEST(CsvDiscs, ContactsWithDiscsAndWalls) {
  Packing p = read_discs("# cellstress box 0 4 0 3\n# cellstress walls ylo\nid,x,y,r\n1,1,0.45,0.5\n2,1.9,0.5,0.5\n");
  read_contacts("i,j,fx,fy\n1,2,-2,0.5\n1,ylo,0,3\n2,ylo,0,1\n", p);
  ASSERT_EQ(p.contacts.size(), 1u);
  EXPECT_EQ(p.contacts[0].i, 0u);
  EXPECT_EQ(p.contacts[0].j, 1u);
  EXPECT_EQ(p.contacts[0].image, (cellstress::mechanics::Image{0, 0}));
  EXPECT_EQ(p.contacts[0].fx, -2);
  EXPECT_EQ(p.contacts[0].line, 2);
  EXPECT_TRUE(p.has_forces);
  EXPECT_EQ(p.contacts_source, "c.csv");
  ASSERT_EQ(p.wall_contacts.size(), 2u);
  EXPECT_TRUE(p.has_wall_forces);
  EXPECT_EQ(p.wall_contacts[0].disc, 0u);
  EXPECT_EQ(p.wall_contacts[0].wall, 0u);
  EXPECT_EQ(p.wall_contacts[0].fy, 3);
  EXPECT_EQ(p.wall_contacts[1].line, 4);
  // The force given on j, in columns of other names.
  Packing q = read_discs(row_of_three);
  read_contacts("a,b,f_x,f_y,t_x\n1,2,1.5,0,0.25\n", q, ForceOn::j, "i=a,j=b,fx=f_x+t_x,fy=f_y");
  EXPECT_EQ(q.contacts[0].fx, -1.75);
  EXPECT_FALSE(q.has_wall_forces);
}

TEST(CsvDiscs, ReadPackingFileRecognisesTheCsvAndTakesItsContacts) {
  TemporaryFiles files;
  const std::string discs = files.write("discs.csv", "# from the camera\n" + row_of_three);
  const std::string contacts = files.write("contacts.csv", "i,j,fx,fy\n2,1,2,0\n");
  ReadOptions options;
  options.contacts_path = contacts;  // the default (LAMMPS) columns become i,j,fx,fy
  const Packing p = read_packing_file(discs, options);
  ASSERT_EQ(p.discs.size(), 3u);
  ASSERT_EQ(p.contacts.size(), 1u);
  EXPECT_EQ(p.contacts[0].fx, 2);
  EXPECT_TRUE(p.source_hash.has_value());
  EXPECT_TRUE(p.contacts_source_hash.has_value());
  EXPECT_EQ(read_packing_file(discs, ReadOptions{}).contacts.size(), 0u);
  const std::string not_csv = files.write("other.csv", "a,b\n1,2\n");
  expect_input_error([&] { read_packing_file(not_csv, ReadOptions{}); }, not_csv, 1, "no CSV header 'id,x,y,r'");
}

TEST(CsvDiscsErrors, Header) {
  expect_disc_error("", 0, "empty file: no header line");
  expect_disc_error("# only comments\n", 0, "empty file");
  expect_disc_error("id,x,y\n1,1,1\n", 1, "required column 'r' is missing");
  expect_disc_error("id,x,y,r,x\n", 1, "column 'x' named twice");
  expect_disc_error("id,x,y,r,fx,fy\n", 1, "column 'fx': a net force per disc is not a contact list");
  expect_disc_error("id,x,y,r,bx\n", 1, "'bx' and 'by' go together");
  expect_disc_error("# cellstress box 0 1\n", 1, "'# cellstress box XLO XHI YLO YHI'");
  expect_disc_error("# cellstress box 0 1 2 1\n", 1, "YHI above YLO");
  expect_disc_error("# cellstress walls top\n", 1, "'top' is not a face");
  expect_disc_error("# cellstress frame 3\n", 1, "unknown directive");
  expect_disc_error("id,x,y,r\n1,1,1,1\n# cellstress box 0 4 0 4\n", 3, "goes before the header");
}

TEST(CsvDiscsErrors, Rows) {
  expect_disc_error("id,x,y,r\n1,1,1\n", 2, "row has 3 fields, the header names 4");
  expect_disc_error("id,x,y,r\n1,1,,1\n", 2, "y: '' is not a number");
  expect_disc_error("id,x,y,r\n1,1,nan,1\n", 2, "not finite");
  expect_disc_error("id,x,y,r\n1,1,1,0\n", 2, "radius must be > 0");
  expect_disc_error("id,x,y,r,mass\n1,1,1,1,-1\n", 2, "mass must be > 0");
  expect_disc_error("id,x,y,r\n1,1,1,1\n1,3,1,1\n", 3, "duplicate disc id 1 (first at line 2)");
  expect_disc_error("id,x,y,r\n", 0, "no discs, and no '# cellstress box' line");
  // A radius lost in the rounding of its coordinates would leave a box of
  // width 0 (found by fuzz_csv_discs).
  expect_disc_error("id,x,y,r\n1,0.5,8.9e42,0.6\n", 2, "disc 1 has radius 0.59999999999999998, below the precision");
  expect_disc_error("id,x,y,r\n1,1,1,1\n2,1e17,1,1\n", 3, "below the precision of its coordinates");
}

TEST(CsvDiscsErrors, ADiscOutsideTheGivenBoxOrCrossingAWall) {
  expect_disc_error("# cellstress box 0 4 0 4\nid,x,y,r\n1,1,1,0.5\n2,4.5,1,0.5\n", 4,
                    "disc 2 lies outside the box: its centre (4.5) is beyond the bounded face xhi");
  expect_disc_error("# cellstress box 0 4 0 4\n# cellstress walls ylo\nid,x,y,r\n1,1,-0.1,0.5\n", 4,
                    "disc 1 crosses the wall at ylo");
  expect_disc_error("# cellstress box 0 4 0 4\n# cellstress walls ylo ylo\nid,x,y,r\n", 2, "two walls at ylo");
}

TEST(CsvDiscsErrors, Contacts) {
  expect_contact_error(row_of_three, "i,j,fx\n", 1, "column 'fy' of the contact columns (fy=fy) is not in the header");
  expect_contact_error(row_of_three, "i,j,fx,fy\n1,9,0,0\n", 2, "j = 9 is not among the discs of d.csv");
  expect_contact_error(row_of_three, "i,j,fx,fy\n1,1,0,0\n", 2, "paired with itself");
  expect_contact_error(row_of_three, "i,j,fx,fy\n1,2,1,0\n2,1,-1,0\n", 3, "listed twice (first at line 2)");
  expect_contact_error(row_of_three, "i,j,fx,fy\n1,ylo,0,1\n", 2, "names a face without a wall");
  const std::string walled = "# cellstress box 0 4 0 4\n# cellstress walls ylo\nid,x,y,r\n1,1,0.5,0.5\n2,1,2,0.5\n";
  expect_contact_error(walled, "i,j,fx,fy\n2,ylo,0,1\n", 2, "the disc does not touch that wall");
  expect_contact_error(walled, "i,j,fx,fy\n1,ylo,0,1\n1,ylo,0,1\n", 3, "listed twice (first at line 2)");
  Packing packing = read_discs(row_of_three);
  expect_input_error(
      [&] { read_contacts("i,j,fx,fy,a,b\n", packing, ForceOn::i, "i=i,j=j,fx=fx,fy=fy,dx=a,dy=b"); }, "c.csv", 0,
      "dx,dy are not used with a CSV of discs");
}

// data/samples/pyramid_*.csv, the example of data/FORMATS.md: every disc
// balances its contacts, wall contacts and weight.
TEST(CsvDiscs, TheDocumentedExampleBalances) {
  const std::string data_dir = CELLSTRESS_DATA_DIR;
  ReadOptions options;
  options.contacts_path = data_dir + "/samples/pyramid_contacts.csv";
  const Packing p = read_packing_file(data_dir + "/samples/pyramid_discs.csv", options);
  ASSERT_EQ(p.discs.size(), 3u);
  EXPECT_EQ(p.walls.size(), 3u);
  EXPECT_EQ(p.contacts.size(), 2u);
  EXPECT_EQ(p.wall_contacts.size(), 4u);
  std::vector<cellstress::mechanics::Vector2> net = p.body_forces;
  for (const Contact& c : p.contacts) {
    net[c.i].x += c.fx, net[c.i].y += c.fy;
    net[c.j].x -= c.fx, net[c.j].y -= c.fy;
  }
  for (const WallContact& c : p.wall_contacts) net[c.disc].x += c.fx, net[c.disc].y += c.fy;
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(net[k].x, 0, 1e-15) << "disc " << p.discs[k].id;
    EXPECT_NEAR(net[k].y, 0, 1e-15) << "disc " << p.discs[k].id;
  }
}
