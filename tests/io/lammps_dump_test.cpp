#include "cellstress/io/lammps_dump.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <tuple>
#include <sstream>

#include "cellstress/io/read_packing.hpp"
#include "input_error_matchers.hpp"

using namespace cellstress::io;

namespace {

const std::string data_dir = CELLSTRESS_DATA_DIR;

// An atom dump snapshot with the given box flags, columns and rows.
std::string atom_snapshot(const std::string& rows, const std::string& columns = "id type x y z radius",
                          const std::string& flags = "pp pp pp", long timestep = 0) {
  std::size_t count = 0;
  for (char c : rows) count += c == '\n';
  return "ITEM: TIMESTEP\n" + std::to_string(timestep) + "\nITEM: NUMBER OF ATOMS\n" + std::to_string(count) +
         "\nITEM: BOX BOUNDS " + flags + "\n0 10\n0 5\n-0.5 0.5\nITEM: ATOMS " + columns + "\n" + rows;
}

std::string contact_snapshot(const std::string& rows, long timestep = 0, const std::string& columns = "c_p[1] c_p[2] c_f[1] c_f[2]") {
  std::size_t count = 0;
  for (char c : rows) count += c == '\n';
  return "ITEM: TIMESTEP\n" + std::to_string(timestep) + "\nITEM: NUMBER OF ENTRIES\n" + std::to_string(count) +
         "\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 5\n-0.5 0.5\nITEM: ENTRIES " + columns + "\n" + rows;
}

Packing read_atoms(const std::string& text) {
  std::istringstream in(text);
  return read_lammps_atom_dump(in, "a.dump");
}

void expect_atom_error(const std::string& text, long line, const std::string& words) {
  expect_input_error([&] { read_atoms(text); }, "a.dump", line, words);
}

const std::string three_atoms = atom_snapshot("1 1 1 1 0 0.5\n2 1 2 1 0 0.5\n3 1 9.5 1 0 0.5\n");

void read_contacts(const std::string& text, Packing& packing, const std::string& spec = "i=c_p[1],j=c_p[2],fx=c_f[1],fy=c_f[2]",
                   ForceOn force_on = ForceOn::i) {
  std::istringstream in(text);
  read_lammps_contact_dump(in, "c.dump", parse_contact_columns(spec), force_on, packing);
}

void expect_contact_error(const std::string& text, long line, const std::string& words,
                          const std::string& spec = "i=c_p[1],j=c_p[2],fx=c_f[1],fy=c_f[2]") {
  Packing packing = read_atoms(three_atoms);
  expect_input_error([&] { read_contacts(text, packing, spec); }, "c.dump", line, words);
}

bool has_note_containing(const Packing& packing, const std::string& words) {
  for (const auto& note : packing.notes)
    if (note.find(words) != std::string::npos) return true;
  return false;
}

ReadOptions tiny_options(ForceOn force_on = ForceOn::j) {
  ReadOptions options;
  options.contacts_path = data_dir + "/lammps/tiny.contacts";
  options.contact_columns = "i=c_pa[1], j=c_pa[2], fx=c_f[1]+c_t[1], fy=c_f[2]+c_t[2], dx=-c_d[1], dy=-c_d[2]";
  options.force_on = force_on;
  return options;
}

}  // namespace

// data/lammps/tiny.*: three discs in a 4 x 2 box; disc 5 (r = 1.05) touches
// its own image across y, disc 7, and disc 9 through the x boundary.
TEST(LammpsDump, TinyPairReadsToTheExpectedPacking) {
  const std::string atoms = data_dir + "/lammps/tiny.atoms";
  const Packing p = read_packing_file(atoms, tiny_options());
  EXPECT_EQ(p.source, atoms);
  EXPECT_EQ(p.contacts_source, data_dir + "/lammps/tiny.contacts");
  EXPECT_DOUBLE_EQ(p.box.lx(), 4.0);
  EXPECT_DOUBLE_EQ(p.box.ly(), 2.0);
  ASSERT_EQ(p.discs.size(), 3u);
  // The last snapshot (timestep 200), scaled coordinates, shifted box.
  EXPECT_EQ(p.discs[0].id, 7);
  EXPECT_DOUBLE_EQ(p.discs[0].x, 2.0);
  EXPECT_DOUBLE_EQ(p.discs[0].y, 1.0);
  EXPECT_DOUBLE_EQ(p.discs[0].r, 0.5);
  EXPECT_DOUBLE_EQ(p.discs[0].vx, 0.25);
  EXPECT_DOUBLE_EQ(p.discs[0].vy, -0.125);
  EXPECT_DOUBLE_EQ(p.discs[0].omega, 0.5);
  EXPECT_EQ(p.discs[0].line, 22);
  EXPECT_EQ(p.discs[1].id, 5);
  EXPECT_DOUBLE_EQ(p.discs[1].x, 0.5);
  EXPECT_DOUBLE_EQ(p.discs[1].r, 1.05);
  EXPECT_EQ(p.discs[2].id, 9);
  EXPECT_NEAR(p.discs[2].x, 3.45, 1e-14);  // xs = -0.1375, wrapped in
  EXPECT_TRUE(p.has_velocities);
  ASSERT_NE(find_metadata(p, "lammps_timestep"), nullptr);
  EXPECT_EQ(*find_metadata(p, "lammps_timestep"), "200");
  EXPECT_TRUE(has_note_containing(p, "read the last of 2 snapshots"));
  EXPECT_TRUE(has_note_containing(p, "1 disc lay outside the box"));
  EXPECT_TRUE(has_note_containing(p, "significant digits"));
  EXPECT_TRUE(has_note_containing(p, "1 row of"));  // the zero-force pair 7-9

  ASSERT_TRUE(p.has_forces);
  ASSERT_EQ(p.contacts.size(), 3u);
  struct Expected {
    std::int64_t i, j;
    int sx, sy;
    double fx, fy, dx, dy;
    long line;
  };
  const Expected expected[] = {{5, 5, 0, 1, 0, -10, 0, 2, 20}, {7, 5, 0, 0, 5, -0.5, -1.5, 0, 21}, {9, 5, 1, 0, -50, 0, 1.05, 0, 22}};
  for (std::size_t k = 0; k < 3; ++k) {
    const Contact& c = p.contacts[k];
    const Expected& e = expected[k];
    EXPECT_EQ(p.discs[c.i].id, e.i) << k;
    EXPECT_EQ(p.discs[c.j].id, e.j) << k;
    EXPECT_EQ(c.image.x, e.sx) << k;
    EXPECT_EQ(c.image.y, e.sy) << k;
    EXPECT_DOUBLE_EQ(c.fx, e.fx) << k;
    EXPECT_DOUBLE_EQ(c.fy, e.fy) << k;
    EXPECT_NEAR(p.discs[c.j].x + c.image.x * p.box.lx() - p.discs[c.i].x, e.dx, 1e-14) << k;
    EXPECT_NEAR(p.discs[c.j].y + c.image.y * p.box.ly() - p.discs[c.i].y, e.dy, 1e-14) << k;
    EXPECT_EQ(c.line, e.line) << k;
    EXPECT_FALSE(c.has_point);
  }
}

TEST(LammpsDump, ForceOnIKeepsTheSignsForceOnJNegates) {
  const Packing on_j = read_packing_file(data_dir + "/lammps/tiny.atoms", tiny_options(ForceOn::j));
  const Packing on_i = read_packing_file(data_dir + "/lammps/tiny.atoms", tiny_options(ForceOn::i));
  ASSERT_EQ(on_i.contacts.size(), on_j.contacts.size());
  for (std::size_t k = 0; k < on_i.contacts.size(); ++k) {
    EXPECT_EQ(on_i.contacts[k].fx, -on_j.contacts[k].fx);
    EXPECT_EQ(on_i.contacts[k].fy, -on_j.contacts[k].fy);
  }
  EXPECT_DOUBLE_EQ(on_i.contacts[1].fx, -5.0);
  EXPECT_DOUBLE_EQ(on_i.contacts[1].fy, 0.5);
}

TEST(LammpsDump, SelfContactWithoutBranchColumnsTakesTheRepulsiveImage) {
  ReadOptions options = tiny_options();
  options.contact_columns = "i=c_pa[1],j=c_pa[2],fx=c_f[1]+c_t[1],fy=c_f[2]+c_t[2]";
  const Packing without = read_packing_file(data_dir + "/lammps/tiny.atoms", options);
  const Packing with = read_packing_file(data_dir + "/lammps/tiny.atoms", tiny_options());
  ASSERT_EQ(without.contacts.size(), with.contacts.size());
  for (std::size_t k = 0; k < with.contacts.size(); ++k) {
    const Contact &a = without.contacts[k], &b = with.contacts[k];
    EXPECT_EQ(std::tie(a.i, a.j, a.image.x, a.image.y, a.fx, a.fy), std::tie(b.i, b.j, b.image.x, b.image.y, b.fx, b.fy)) << k;
  }
  // The same row with the force reversed (attractive through +y) means the image at -y.
  for (auto [force_y, image_y] : {std::pair{-3, 1}, {3, -1}}) {
    Packing packing = read_atoms(atom_snapshot("5 1 1 1 0 2.6\n"));  // 10 x 5 box: overlaps its y images only
    read_contacts(contact_snapshot("5 5 0.5 " + std::to_string(force_y) + "\n"), packing);
    ASSERT_EQ(packing.contacts.size(), 1u);
    EXPECT_EQ(std::make_pair(packing.contacts[0].image.x, packing.contacts[0].image.y), std::make_pair(0, image_y));
  }
}

TEST(LammpsDump, WithoutBranchColumnsSeveralOverlappingImagesAreAnError) {
  // r = 4.9 in a 5 x 5 box: the disc overlaps its images (1,0), (0,1), (1,1), (1,-1).
  const auto in_square_box = [](std::string snapshot) { return snapshot.replace(snapshot.find("0 10\n"), 5, "0 5\n"); };
  Packing packing = read_atoms(in_square_box(atom_snapshot("5 1 1 1 0 4.9\n")));
  expect_input_error([&] { read_contacts(in_square_box(contact_snapshot("5 5 0 -3\n")), packing); }, "c.dump", 10,
                     "atom 5 overlaps 4 of its own periodic images: map dx,dy");
  Packing pair = read_atoms(atom_snapshot("1 1 1 1 0 2.6\n2 1 2 1 0 2.6\n"));
  expect_input_error([&] { read_contacts(contact_snapshot("1 2 -1 0\n"), pair); }, "c.dump", 10,
                     "atoms 1 and 2 overlap through 3 periodic images: map dx,dy");
  Packing apart = read_atoms(atom_snapshot("5 1 1 1 0 1\n"));
  expect_input_error([&] { read_contacts(contact_snapshot("5 5 0 -3\n"), apart); }, "c.dump", 10,
                     "atom 5 is paired with itself but overlaps none of its periodic images");
}

TEST(LammpsDump, BranchColumnsWithTheWrongSignAreCaught) {
  ReadOptions options = tiny_options();
  options.contact_columns = "i=c_pa[1],j=c_pa[2],fx=c_f[1]+c_t[1],fy=c_f[2]+c_t[2],dx=c_d[1],dy=c_d[2]";
  expect_input_error([&] { read_packing_file(data_dir + "/lammps/tiny.atoms", options); },
                     data_dir + "/lammps/tiny.contacts", 21, "matches no periodic image of atoms 7 and 5");
}

TEST(LammpsDump, BranchColumnsPickTheImageBetweenTwoPossibleOnes) {
  // Discs 1 and 2 (r = 2.6) in a 10 x 5 box touch directly (branch +1 in x)
  // and through the y images (branch (1, +5) and (1, -5)): dx, dy tell which.
  const std::string atoms = atom_snapshot("1 1 1 1 0 2.6\n2 1 2 1 0 2.6\n");
  Packing packing = read_atoms(atoms);
  read_contacts(contact_snapshot("1 2 -1 0 1 0\n1 2 0 -1 1 5\n2 1 0 -1 -1 5\n", 0, "c_p[1] c_p[2] c_f[1] c_f[2] c_d[1] c_d[2]"),
                packing, "i=c_p[1],j=c_p[2],fx=c_f[1],fy=c_f[2],dx=c_d[1],dy=c_d[2]");
  ASSERT_EQ(packing.contacts.size(), 3u);
  EXPECT_EQ(std::make_pair(packing.contacts[0].image.x, packing.contacts[0].image.y), std::make_pair(0, 0));
  EXPECT_EQ(std::make_pair(packing.contacts[1].image.x, packing.contacts[1].image.y), std::make_pair(0, 1));
  EXPECT_EQ(std::make_pair(packing.contacts[2].image.x, packing.contacts[2].image.y), std::make_pair(0, 1));
  // The same pair through one image twice is one contact listed twice.
  expect_input_error(
      [&] {
        Packing again = read_atoms(atoms);
        read_contacts(contact_snapshot("1 2 0 -1 1 5\n2 1 0 1 -1 -5\n", 0, "c_p[1] c_p[2] c_f[1] c_f[2] c_d[1] c_d[2]"),
                      again, "i=c_p[1],j=c_p[2],fx=c_f[1],fy=c_f[2],dx=c_d[1],dy=c_d[2]");
      },
      "c.dump", 11, "listed twice (first at line 10)");
}

// LAMMPS's total force on each atom, from the fx fy columns of an atom dump
// written as in data/lammps/in.discs (single snapshot).
std::map<std::int64_t, std::pair<double, double>> lammps_atom_forces(const std::string& path) {
  std::map<std::int64_t, std::pair<double, double>> force;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line.rfind("ITEM: ATOMS", 0) != 0) {
  }
  while (std::getline(in, line)) {
    std::istringstream row(line);
    double id, type, x, y, z, r, vx, vy, omega, fx, fy;
    if (!(row >> id >> type >> x >> y >> z >> r >> vx >> vy >> omega >> fx >> fy)) break;
    force[static_cast<std::int64_t>(id)] = {fx, fy};
  }
  return force;
}

// Reads a LAMMPS atom + contact dump pair with the default columns and
// checks that the contact forces add up, on every disc, to the total force
// LAMMPS reports for it, and that each force on i pushes it away from j.
Packing expect_lammps_forces_add_up(const std::string& stem) {
  ReadOptions options;
  options.contacts_path = data_dir + "/lammps/" + stem + ".contacts";
  const Packing p = read_packing_file(data_dir + "/lammps/" + stem + ".atoms", options);
  EXPECT_FALSE(has_note_containing(p, "significant digits"));
  const auto atom_force = lammps_atom_forces(data_dir + "/lammps/" + stem + ".atoms");
  EXPECT_EQ(atom_force.size(), p.discs.size());
  std::vector<std::pair<double, double>> sum(p.discs.size(), {0.0, 0.0});
  double mean_force = 0;
  for (const Contact& c : p.contacts) {
    sum[c.i].first += c.fx, sum[c.i].second += c.fy;
    sum[c.j].first -= c.fx, sum[c.j].second -= c.fy;
    mean_force += std::hypot(c.fx, c.fy) / p.contacts.size();
    // Only touching pairs ("cutoff radius"), through the right image.
    const double dx = p.discs[c.j].x + c.image.x * p.box.lx() - p.discs[c.i].x;
    const double dy = p.discs[c.j].y + c.image.y * p.box.ly() - p.discs[c.i].y;
    EXPECT_LT(std::hypot(dx, dy), p.discs[c.i].r + p.discs[c.j].r);
    EXPECT_LT(c.fx * dx + c.fy * dy, 0.0);
  }
  for (std::size_t k = 0; k < p.discs.size(); ++k) {
    const auto [fx, fy] = atom_force.at(p.discs[k].id);
    EXPECT_NEAR(sum[k].first, fx, 1e-6 * mean_force) << "disc " << p.discs[k].id;
    EXPECT_NEAR(sum[k].second, fy, 1e-6 * mean_force) << "disc " << p.discs[k].id;
  }
  return p;
}

// data/lammps/discs.*: written by LAMMPS from data/lammps/in.discs.
TEST(LammpsDump, RecipeOutputForcesAddUpToTheAtomForces) {
  const Packing p = expect_lammps_forces_add_up("discs");
  EXPECT_EQ(p.discs.size(), 40u);
  EXPECT_EQ(p.contacts.size(), 95u);
}

// data/lammps/self.*: written by LAMMPS from data/lammps/in.self: disc 1
// (r = 1.05) touches its own image across y (box 4 x 2), spinning.
TEST(LammpsDump, RecipeOutputWithASelfContact) {
  const Packing p = expect_lammps_forces_add_up("self");
  ASSERT_EQ(p.contacts.size(), 2u);
  const Contact& self = p.contacts[1];
  EXPECT_EQ(self.i, self.j);
  EXPECT_EQ(p.discs[self.i].id, 1);
  EXPECT_EQ(std::make_pair(self.image.x, self.image.y), std::make_pair(0, 1));
  EXPECT_DOUBLE_EQ(self.fy, -100.00000000000009);  // normal part: kn * overlap 0.1
  EXPECT_DOUBLE_EQ(self.fx, 2.3990597821202888);   // tangential part, from the spin
}

TEST(LammpsAtomDump, MatchesColumnsByNameAndConvertsDiameterAndUnwrapped) {
  const Packing p = read_atoms(atom_snapshot("4 1 -0.5 12.5 0 1.0\n", "id type xu yu z diameter"));
  ASSERT_EQ(p.discs.size(), 1u);
  EXPECT_DOUBLE_EQ(p.discs[0].x, 9.5);
  EXPECT_DOUBLE_EQ(p.discs[0].y, 2.5);
  EXPECT_DOUBLE_EQ(p.discs[0].r, 0.5);
  EXPECT_FALSE(p.has_velocities);
  EXPECT_FALSE(p.has_forces);
  EXPECT_TRUE(p.contacts.empty());
}

TEST(LammpsAtomDump, ShiftsTheBoxToTheOrigin) {
  const Packing p = read_atoms(
      "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n-5 5\n100 102.5\n-1 1\n"
      "ITEM: ATOMS id x y radius\n1 0 101 0.5\n");
  EXPECT_DOUBLE_EQ(p.box.lx(), 10);
  EXPECT_DOUBLE_EQ(p.box.ly(), 2.5);
  EXPECT_DOUBLE_EQ(p.discs[0].x, 5);
  EXPECT_DOUBLE_EQ(p.discs[0].y, 1);
}

TEST(LammpsAtomDumpErrors, BoxMustBeOrthogonalAndPeriodic) {
  expect_atom_error(atom_snapshot("1 1 1 1 0 0.5\n", "id type x y z radius", "xy xz yz pp pp pp"), 5, "triclinic");
  expect_atom_error(atom_snapshot("1 1 1 1 0 0.5\n", "id type x y z radius", "pp fm pp"), 5, "periodic in x and y");
  expect_atom_error(atom_snapshot("1 1 1 1 0 0.5\n", "id type x y z radius", ""), 5, "three boundary flags");
  expect_atom_error("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS pp pp pp\n5 5\n0 1\n0 1\n", 6,
                    "hi must be above lo");
}

TEST(LammpsAtomDumpErrors, MissingColumns) {
  expect_atom_error(atom_snapshot("1 1 1 0 0.5\n", "id type x z radius"), 9, "no y coordinate");
  expect_atom_error(atom_snapshot("1 1 1 0\n", "id x y z"), 9, "neither a radius nor a diameter");
  expect_atom_error(atom_snapshot("1 1 1 0.5\n", "type x y radius"), 9, "no id column");
}

TEST(LammpsAtomDumpErrors, BadRows) {
  expect_atom_error(atom_snapshot("1 1 1 1 0 0.5\n1 1 2 2 0 0.5\n"), 11, "duplicate atom id 1 (first at line 10)");
  expect_atom_error(atom_snapshot("1 1 1 1 0 0\n"), 10, "radius must be > 0");
  expect_atom_error(atom_snapshot("1 1 nan 1 0 0.5\n"), 10, "x: 'nan' is not finite");
  expect_atom_error(atom_snapshot("1 1 1 1 0\n"), 10, "atom row has 5 fields, ITEM: ATOMS names 6");
  expect_atom_error(atom_snapshot("1.5 1 1 1 0 0.5\n"), 10, "not an integer id");
}

TEST(LammpsAtomDumpErrors, ADiscAsLargeAsTheBoxIsRefused) {
  // The box is 10 x 5.
  expect_atom_error(atom_snapshot("1 1 1 1 0 0.5\n2 1 2 1 0 5\n"), 11, "disc 2 has radius 5, not smaller than the box");
  EXPECT_NO_THROW(read_atoms(atom_snapshot("1 1 1 1 0 4.9\n")));
}

TEST(LammpsAtomDumpErrors, TruncatedAndMiscounted) {
  std::string text = atom_snapshot("1 1 1 1 0 0.5\n2 1 2 1 0 0.5\n");
  expect_atom_error(text.substr(0, text.size() - 14), 10, "file ends after 1 of the 2 atom rows");
  expect_atom_error(text.substr(0, 40), 4, "file ends inside a snapshot header");
  expect_atom_error("ITEM: TIMESTEP\n", 1, "file ends after ITEM: TIMESTEP");
  std::string miscounted = atom_snapshot("1 1 1 1 0 0.5\n2 1 2 1 0 0.5\n");
  miscounted.replace(miscounted.find("ATOMS\n2"), 7, "ATOMS\n3");
  expect_atom_error(miscounted + three_atoms, 12, "has 2 atom rows, its count says 3");
  expect_atom_error(atom_snapshot("1 1 1 1 0 0.5\n") + "1 1 1 1 0 0.5\n", 11, "expected an 'ITEM:' line");
}

TEST(LammpsAtomDumpErrors, EmptyFileAndWrongKind) {
  expect_atom_error("", 0, "empty file");
  expect_atom_error("\n\n", 0, "empty file");
  expect_atom_error(contact_snapshot("1 2 0 0\n"), 3, "this is a local dump");
  expect_atom_error("ITEM: TIMESTEP\nlate\n", 2, "timestep: 'late' is not an integer");
  expect_atom_error("ITEM: BONDS\n", 1, "unknown item 'ITEM: BONDS'");
  expect_atom_error("ITEM: TIMESTEP\n1\nITEM: ATOMS id x y radius\n", 3, "comes before the snapshot's ITEM: NUMBER OF ATOMS");
}

TEST(LammpsAtomDumpErrors, HugeCountDoesNotAllocate) {
  expect_atom_error("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1000000000000\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
                    "ITEM: ATOMS id x y radius\n1 0.5 0.5 0.1\n",
                    10, "file ends after 1 of the 1000000000000 atom rows");
}

TEST(LammpsContactDump, UsesTheSnapshotOfTheAtomTimestep) {
  Packing packing = read_atoms(atom_snapshot("1 1 1 1 0 0.6\n2 1 2 1 0 0.6\n", "id type x y z radius", "pp pp pp", 200));
  read_contacts(contact_snapshot("1 2 -1 0\n", 100) + contact_snapshot("1 2 -2 0\n", 200) + contact_snapshot("1 2 -3 0\n", 300),
                packing);
  ASSERT_EQ(packing.contacts.size(), 1u);
  EXPECT_EQ(packing.contacts[0].fx, -2);
  EXPECT_EQ(packing.contacts[0].line, 20);
  expect_input_error([&] { read_contacts(contact_snapshot("1 2 -1 0\n", 100), packing); }, "c.dump", 0,
                     "no snapshot at timestep 200 (the atom dump's); the last one is at timestep 100");
}

TEST(LammpsContactDump, MinimumImageAcrossTheBoundary) {
  Packing packing = read_atoms(three_atoms);  // disc 3 at x = 9.5 touches disc 1 at x = 1 through x = 0
  read_contacts(contact_snapshot("3 1 -1 0\n"), packing);
  ASSERT_EQ(packing.contacts.size(), 1u);
  EXPECT_EQ(packing.contacts[0].image.x, 1);
  EXPECT_EQ(packing.contacts[0].image.y, 0);
}

TEST(LammpsContactDumpErrors, UnknownAtomAndColumn) {
  expect_contact_error(contact_snapshot("1 2 0.5 0\n1 8 1 0\n"), 11, "atom j = 8 (column c_p[2]) is not in the atom dump");
  expect_contact_error(contact_snapshot("1 2 0.5 0\n"), 9, "column 'c_t[1]' of the contact columns (fx=c_f[1]+c_t[1])",
                       "i=c_p[1],j=c_p[2],fx=c_f[1]+c_t[1],fy=c_f[2]");
}

TEST(LammpsContactDumpErrors, BadRowsAndBox) {
  expect_contact_error(contact_snapshot("1 2 inf 0\n"), 10, "c_f[1]: 'inf' is not finite");
  expect_contact_error(contact_snapshot("1 2 1e308 0\n", 0, "c_p[1] c_p[2] c_f[1] c_f[2]"), 10, "fx: the sum of its columns overflows",
                       "i=c_p[1],j=c_p[2],fx=c_f[1]+c_f[1],fy=c_f[2]");
  expect_contact_error(contact_snapshot("1 2 1 0\n2 1 -1 0\n"), 11, "listed twice (first at line 10)");
  std::string other_box = contact_snapshot("1 2 1 0\n");
  other_box.replace(other_box.find("0 10\n"), 5, "0 11\n");
  expect_contact_error(other_box, 6, "differs from the atom dump's");
  std::string truncated = contact_snapshot("1 2 1 0\n2 3 1 0\n");
  expect_contact_error(truncated.substr(0, truncated.size() - 8), 10, "file ends after 1 of the 2 entry rows");
  expect_contact_error("", 0, "empty file");
  expect_contact_error(three_atoms, 3, "this is an atom dump");
}

TEST(ContactColumns, ParsesSignedSumsAndBlanks) {
  const ContactColumns c = parse_contact_columns(" i = c_a[1] ,j=c_a[2],fx=c_b[1]+c_b[3]-v_x,fy=-c_b[2],dx=-c_d[1],dy=c_d[2] ");
  EXPECT_EQ(c.i, "c_a[1]");
  EXPECT_EQ(c.j, "c_a[2]");
  EXPECT_EQ(c.fx, "c_b[1]+c_b[3]-v_x");
  EXPECT_EQ(c.fy, "-c_b[2]");
  EXPECT_EQ(c.dx, "-c_d[1]");
  EXPECT_EQ(c.dy, "c_d[2]");
  const ContactColumns d = parse_contact_columns(default_contact_columns);
  EXPECT_TRUE(d.dx.empty());
  EXPECT_TRUE(d.dy.empty());
}

TEST(ContactColumns, RejectsBadSpecsWithAClearMessage) {
  auto message = [](const std::string& spec) {
    try {
      parse_contact_columns(spec);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("i=a,j=b,fx=c").find("key 'fy' is missing"), std::string::npos);
  EXPECT_NE(message("i=a,j=b,fx=c,fy=d,q=e").find("unknown key 'q'"), std::string::npos);
  EXPECT_NE(message("i=a,j=b,fx=c,fy=d,fx=e").find("key 'fx' given twice"), std::string::npos);
  EXPECT_NE(message("i=a,j=b,fx=c,fy=d,dx=e").find("dx and dy go together"), std::string::npos);
  EXPECT_NE(message("i=a,j=b,fx=c++d,fy=d").find("is not a signed sum of column names"), std::string::npos);
  EXPECT_NE(message("i=a,j=b,fx=c,fy=").find("'fy' has no column"), std::string::npos);
  EXPECT_NE(message("i=-a,j=b,fx=c,fy=d").find("'i' must name one column"), std::string::npos);
  EXPECT_NE(message("i=a+b,j=b,fx=c,fy=d").find("'i' must name one column"), std::string::npos);
  EXPECT_NE(message("i=a,j=b,fx=c,fy=d,").find("is not KEY=COLUMNS"), std::string::npos);
  EXPECT_NE(message("").find("is not KEY=COLUMNS"), std::string::npos);
  EXPECT_NE(message("i=a,j=b,fx=c d,fy=d").find("is not a signed sum"), std::string::npos);
}
