// The cellify program end to end: the tables' headers, the summary's keys,
// exit codes and no output on bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

// The exit code of cellify with these arguments; its stderr into *errors when given.
int run_cellify(const std::string& arguments, std::string* errors = nullptr) {
  const std::string log =
      (fs::temp_directory_path() / ("cellify_test_" + std::to_string(::getpid()) + ".stderr")).string();
  const std::string command = std::string(CELLIFY_PROGRAM) + " " + arguments + " >/dev/null 2>" + log;
  const int status = std::system(command.c_str());
  if (errors) {
    std::ifstream in(log);
    errors->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  fs::remove(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string first_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return line;
}

std::size_t count_lines(const fs::path& file) {
  std::ifstream in(file);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

fs::path fresh_folder(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("cellify_test_" + name + std::to_string(::getpid()));
  fs::remove_all(folder);
  return folder;
}

const std::string handmade = CELLSTRESS_HANDMADE_DIR;
const std::string lammps = CELLSTRESS_LAMMPS_DIR;

nlohmann::json read_summary(const fs::path& folder) {
  std::ifstream in(folder / "summary.json");
  return nlohmann::json::parse(in);
}

// hexagonal_loaded.packing with the force of its contact 0-1 (line 33,
// "0 1 0 0 -2 -0") replaced, and `meta` records after the version line,
// written to a file of the test's own.
std::string loaded_lattice_with_force(const std::string& fx, const std::string& name, const std::string& meta = "") {
  std::ifstream in(handmade + "/hexagonal_loaded.packing");
  std::string text, line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (number == 33) {
      EXPECT_EQ(line, "0 1 0 0 -2 -0");
      line = "0 1 0 0 " + fx + " -0";
    }
    text += line + "\n";
    if (number == 1) text += meta;
  }
  const fs::path file = fs::temp_directory_path() / ("cellify_test_" + name + std::to_string(::getpid()) + ".packing");
  std::ofstream(file) << text;
  return file.string();
}

const std::string lammps_atoms = lammps + "/discs.atoms --contacts " + lammps + "/discs.contacts";

TEST(CellifyApp, WritesTheTablesOfTheContract) {
  const fs::path out = fresh_folder("ok");
  const fs::path svg = out / "picture.svg";
  ASSERT_EQ(run_cellify(handmade + "/hexagonal.packing -o " + out.string() + " --svg " + svg.string()), 0);
  EXPECT_EQ(first_line(out / "cells.csv"),
            "cell,order,cx,cy,area,aspect,theta_c,sxx,sxy,syy,s1,s2,p,q,h,theta_s,dtheta,tau_over_p,simple,"
            "contractible,theta_c_centres,aspect_centres,theta_c_contacts,aspect_contacts,theta_s_discs,h_discs,"
            "theta_s_boundary,h_boundary,discs,kind");
  EXPECT_EQ(first_line(out / "discs.csv"), "disc,x,y,r,z,rattler,area,sxx,sxy,syx,syy,outline");
  EXPECT_EQ(first_line(out / "cell_neighbours.csv"), "cell_a,cell_b");
  EXPECT_EQ(count_lines(out / "cells.csv"), 1u + 48);
  EXPECT_EQ(count_lines(out / "discs.csv"), 1u + 24);
  EXPECT_EQ(count_lines(out / "cell_neighbours.csv"), 1u + 72);
  std::ifstream in(out / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  for (const char* key :
       {"format", "format_version", "program_version", "input", "protocol", "mu", "seed", "n_discs", "n_backbone",
        "n_rattlers", "n_contacts", "n_cells", "z_mean", "z_std", "euler", "area_sum_residual", "stress_sum_residual",
        "max_torque_residual", "max_net_force_ratio", "system_stress", "system_stress_backbone", "lx", "ly",
        "cell_shape", "cell_stress", "order_histogram", "n_noncontractible_faces", "n_nonsimple_cells", "notes"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_EQ(summary["format"], "cellstress-cells");
  EXPECT_EQ(summary["protocol"], "iso");
  EXPECT_EQ(summary["mu"], 0.5);
  EXPECT_EQ(summary["seed"], 17);
  EXPECT_EQ(summary["n_cells"], 48);
  EXPECT_EQ(summary["euler"], 0);
  EXPECT_EQ(summary["order_histogram"]["3"], 48);
  for (const char* c : {"xx", "xy", "yy"}) EXPECT_TRUE(summary["system_stress"].contains(c)) << c;
  EXPECT_EQ(summary["contacts_from"], "overlaps");
  EXPECT_EQ(first_line(svg).rfind("<?xml", 0), 0u);
  std::ifstream svg_in(svg);
  const std::string picture((std::istreambuf_iterator<char>(svg_in)), std::istreambuf_iterator<char>());
  std::size_t polygons = 0;
  for (std::size_t at = picture.find("<polygon"); at != std::string::npos; at = picture.find("<polygon", at + 1))
    ++polygons;
  EXPECT_GE(polygons, 48u);  // every cell, and again at each image for cells crossing the boundary
  EXPECT_NE(picture.find("cell order n"), std::string::npos);
  EXPECT_NE(picture.find("</svg>"), std::string::npos);
  fs::remove_all(out);
}

TEST(CellifyApp, OptionsReachTheSummary) {
  const fs::path out = fresh_folder("options");
  ASSERT_EQ(run_cellify(handmade + "/hexagonal_loaded.packing -o " + out.string() +
                        " --cell-stress boundary --cell-shape contacts --rattler-threshold 3"),
            0);
  std::ifstream in(out / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["cell_stress"], "boundary");
  EXPECT_EQ(summary["cell_shape"], "contacts");
  EXPECT_EQ(summary["rattler_threshold"], 3);
  EXPECT_EQ(summary["contacts_from"], "listed");
  EXPECT_FALSE(summary.contains("n_cells_conic_fallback"));
  EXPECT_FALSE(summary.contains("body_forces"));
  EXPECT_FALSE(summary.contains("wall_forces"));
  EXPECT_EQ(summary["xy"], 0.0);
  EXPECT_EQ(summary["periodic_x"], true);
  EXPECT_EQ(summary["euler_expected"], 0);
  fs::remove_all(out);
  // Gravity with masses from a density: recorded. On the torus nothing
  // holds the weight, so the overlaps' forces do not balance it.
  ASSERT_EQ(run_cellify(handmade + "/hexagonal.packing -o " + out.string() + " --gravity 0,-0.001 --density 2"), 0);
  std::ifstream with_gravity(out / "summary.json");
  const nlohmann::json gravity_summary = nlohmann::json::parse(with_gravity);
  EXPECT_EQ(gravity_summary["body_forces"], "gravity");
  EXPECT_GT(gravity_summary["max_net_force_ratio"].get<double>(), 0.01);
  fs::remove_all(out);
}

TEST(CellifyApp, ConicShapeCountsTheCellsThatFallBack) {
  // 66 triangles (3 contact points) and one regular hexagon, whose contact
  // points lie on a circle.
  const fs::path out = fresh_folder("conic");
  ASSERT_EQ(run_cellify(handmade + "/hexagonal_vacancy.packing -o " + out.string() + " --cell-shape conic"), 0);
  std::ifstream in(out / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["cell_shape"], "conic");
  EXPECT_EQ(summary["n_cells_conic_fallback"], 66);
  std::ifstream cells(out / "cells.csv");
  std::string line;
  std::getline(cells, line);
  int hexagons = 0;
  while (std::getline(cells, line)) {
    std::vector<std::string> fields;
    for (std::size_t at = 0, comma; at <= line.size(); at = comma + 1) {
      comma = std::min(line.find(',', at), line.size());
      fields.push_back(line.substr(at, comma - at));
    }
    if (fields[1] != "6") continue;
    ++hexagons;
    EXPECT_NEAR(std::stod(fields[5]), 1, 1e-12);  // aspect
    EXPECT_EQ(fields[6], "nan");                  // theta_c: a circle has no axis
  }
  EXPECT_EQ(hexagons, 1);
  fs::remove_all(out);
}

TEST(CellifyApp, BadInputExitsTwoAndWritesNoTable) {
  for (const char* file : {"apart_contact.packing", "crossing_contacts.packing", "all_rattlers.packing"}) {
    const fs::path out = fresh_folder("bad");
    EXPECT_EQ(run_cellify(handmade + "/" + file + " -o " + out.string()), 2) << file;
    EXPECT_FALSE(fs::exists(out / "cells.csv")) << file;
    EXPECT_FALSE(fs::exists(out / "summary.json")) << file;
  }
  EXPECT_EQ(run_cellify(handmade + "/no_such_file.packing -o " + fresh_folder("missing").string()), 2);
}

// The bounded hand-made packings (data/handmade/README.md) end to end: exit
// 0, the kinds of cells and wall forces the README gives, every invariant
// of the summary. The free patch is not at rest (nothing holds its
// outline): its net force ratio is the corner disc's 2, its virial sum rule
// does not apply.
TEST(CellifyApp, BoundedHandmadePackingsHoldEveryInvariant) {
  struct Case {
    const char* file;
    const char* options;
    int open_cells, wall_cells, outline_discs;
    const char* wall_forces;  // "": no walls, no key
    bool at_rest;
  };
  for (const Case& c : {Case{"hexagonal_patch_open", "", 1, 0, 12, "", false},
                        Case{"square_between_walls", "", 2, 8, 0, "overlap", true},
                        Case{"square_between_walls_loaded", "", 2, 8, 0, "listed", true},
                        Case{"square_between_walls_disc_forces", "", 2, 8, 0, "balance", true},
                        Case{"hexagonal_between_walls", "", 2, 8, 0, "overlap", true},
                        Case{"column_under_gravity", " --gravity 0,-1 --rattler-threshold 1", 1, 0, 3, "balance", true},
                        Case{"column_under_gravity_weights", " --rattler-threshold 1", 1, 0, 3, "balance", true}}) {
    SCOPED_TRACE(c.file);
    const fs::path out = fresh_folder(c.file);
    ASSERT_EQ(run_cellify(handmade + "/" + c.file + ".packing -o " + out.string() + c.options), 0);
    const nlohmann::json s = read_summary(out);
    EXPECT_EQ(s["euler"], s["euler_expected"]);
    EXPECT_EQ(s["euler_expected"], 2);
    EXPECT_EQ(s["sum_order"], s["twice_edges"]);
    EXPECT_LT(s["area_sum_residual"].get<double>(), 1e-12);
    EXPECT_LT(s["stress_sum_residual"].get<double>(), 1e-12);
    EXPECT_EQ(s["n_open_cells"], c.open_cells);
    EXPECT_EQ(s["n_wall_cells"], c.wall_cells);
    EXPECT_EQ(s["n_outline_discs"], c.outline_discs);
    if (*c.wall_forces) {
      EXPECT_EQ(s["wall_forces"], c.wall_forces);
    } else {
      EXPECT_FALSE(s.contains("wall_forces"));
    }
    if (c.at_rest) {
      EXPECT_LT(s["virial_sum_residual"].get<double>(), 1e-12);
      EXPECT_LT(s["max_net_force_ratio"].get<double>(), 1e-12);
    } else {
      EXPECT_NEAR(s["max_net_force_ratio"].get<double>(), 2, 1e-12);
    }
    fs::remove_all(out);
  }
}

TEST(CellifyApp, PositionsOnlyWithoutKnExitsTwoNamingTheFileAndTheOption) {
  const fs::path out = fresh_folder("positions_only");
  const std::string atoms = std::string(CELLSTRESS_HANDMADE_DIR) + "/../lammps/discs.atoms";
  const fs::path log = out.string() + ".log";
  const std::string command = std::string(CELLIFY_PROGRAM) + " " + atoms + " -o " + out.string() + " >" +
                              log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2);
  std::ifstream in(log);
  const std::string message((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(message.find("discs.atoms"), std::string::npos) << message;
  EXPECT_NE(message.find("--kn"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(out / "cells.csv"));
  // With a stiffness and either law it runs; the summary records the law.
  for (const char* law : {"linear", "hertz"}) {
    const fs::path folder = fresh_folder(std::string("positions_") + law);
    ASSERT_EQ(run_cellify(atoms + " --kn 1e7 --contact-law " + law + " -o " + folder.string()), 0) << law;
    std::ifstream summary(folder / "summary.json");
    const std::string text((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find(std::string("\"contact_law\": \"") + law + "\""), std::string::npos) << text;
  }
  EXPECT_EQ(run_cellify(atoms + " --contact-law hertz -o " + out.string()), 2);  // a law needs its stiffness
}

// The pour's f faces read as open: no walls, so nothing holds the pile up
// against gravity, and the balance check says so.
TEST(CellifyApp, FixedFacesOpenLeavesTheWallsOut) {
  const fs::path out = fresh_folder("fixed_open");
  const std::string pour = lammps + "/pour.atoms --contacts " + lammps + "/pour.contacts --gravity 0,-1 -o " + out.string();
  std::string errors;
  EXPECT_EQ(run_cellify(pour + " --fixed-faces open", &errors), 2);
  EXPECT_NE(errors.find("the listed contact forces do not balance"), std::string::npos) << errors;
  EXPECT_FALSE(fs::exists(out));
  ASSERT_EQ(run_cellify(pour + " --fixed-faces open --accept-unbalanced"), 0);
  const nlohmann::json open = read_summary(out);
  EXPECT_EQ(open["n_wall_cells"], 0);
  EXPECT_EQ(open["n_wall_contacts"], 0);
  EXPECT_FALSE(open.contains("wall_forces"));
  EXPECT_EQ(open["force_balance"], "accepted_unbalanced");
  fs::remove_all(out);
  ASSERT_EQ(run_cellify(pour + " --fixed-faces wall"), 0);
  EXPECT_EQ(read_summary(out)["wall_forces"], "balance");
  fs::remove_all(out);
  EXPECT_EQ(run_cellify(pour + " --fixed-faces sideways"), 2);
  EXPECT_EQ(run_cellify(pour + " --fixed-faces open --wall-fixes xwalls"), 2);
}

TEST(CellifyApp, BadUsageExitsTwo) {
  const std::string out = " -o " + fresh_folder("usage").string();
  EXPECT_EQ(run_cellify(handmade + "/hexagonal.packing"), 2);  // no -o
  EXPECT_EQ(run_cellify(handmade + "/hexagonal.packing --cell-stress both" + out), 2);
  EXPECT_EQ(run_cellify(handmade + "/hexagonal.packing --kn -1" + out), 2);
  EXPECT_EQ(run_cellify(handmade + "/hexagonal.packing --no-such-option" + out), 2);
  EXPECT_EQ(run_cellify(handmade + "/hexagonal.packing --gravity 1" + out), 2);
  EXPECT_EQ(run_cellify(handmade + "/hexagonal.packing --gravity 0,-1,2" + out), 2);
  EXPECT_EQ(run_cellify(handmade + "/hexagonal.packing --density 1" + out), 2);  // no --gravity
  EXPECT_EQ(run_cellify(handmade + "/hexagonal.packing --gravity 0,-1" + out), 2);  // no masses, no --density
  EXPECT_EQ(run_cellify("-o /tmp/x"), 2);  // no FILE
}

// Good input, but the tables cannot be written: a run failure.
TEST(CellifyApp, AnUnwritableOutputFolderExitsOne) {
  const fs::path folder = fresh_folder("unwritable");
  fs::create_directories(folder);
  const fs::path file = folder / "a_file";
  std::ofstream(file) << "not a folder\n";
  EXPECT_EQ(run_cellify(handmade + "/hexagonal.packing -o " + (file / "cells").string()), 1);
}

// The LAMMPS recipe's dump balances to the relaxation LAMMPS reached
// (1.3e-6 of the mean contact force): within the limit.
TEST(CellifyForceBalance, TheLammpsRecipeBalances) {
  const fs::path out = fresh_folder("lammps_ok");
  ASSERT_EQ(run_cellify(lammps_atoms + " -o " + out.string()), 0);
  const nlohmann::json summary = read_summary(out);
  EXPECT_EQ(summary["force_balance"], "balanced");
  EXPECT_LT(summary["max_net_force_ratio"].get<double>(), 1e-5);
  fs::remove_all(out);
}

// fx and fy mapped to each other's columns: about half the contacts point
// the wrong way and are dropped as not repulsive; the rest do not balance.
TEST(CellifyForceBalance, SwappedForceColumnsFailNamingTheMapping) {
  const fs::path out = fresh_folder("swapped");
  std::string errors;
  EXPECT_EQ(run_cellify(lammps_atoms + " --contact-columns 'i=c_pa[1],j=c_pa[2],fx=c_pl[2]+c_pl[4],fy=c_pl[1]+c_pl[3]'" +
                            " -o " + out.string(),
                        &errors),
            2);
  EXPECT_NE(errors.find(lammps + "/discs.contacts: the listed contact forces do not balance: disc "), std::string::npos)
      << errors;
  EXPECT_NE(errors.find("(" + lammps + "/discs.atoms:"), std::string::npos) << errors;  // the worst disc's line
  EXPECT_NE(errors.find("listed contacts were left out because their force is not repulsive"), std::string::npos)
      << errors;
  EXPECT_NE(errors.find("fx and fy swapped"), std::string::npos) << errors;
  EXPECT_NE(errors.find("--contact-columns, --force-on i|j"), std::string::npos) << errors;
  EXPECT_NE(errors.find("--accept-unbalanced"), std::string::npos) << errors;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

// Only pair/local's fx fy (the normal part) mapped, without p1 p2 (the
// tangential part): every contact is repulsive, but friction is missing.
TEST(CellifyForceBalance, OnlyTheNormalPartFailsNamingIt) {
  const fs::path out = fresh_folder("normal_only");
  std::string errors;
  EXPECT_EQ(run_cellify(lammps_atoms + " --contact-columns 'i=c_pa[1],j=c_pa[2],fx=c_pl[1],fy=c_pl[2]' -o " +
                            out.string(),
                        &errors),
            2);
  EXPECT_NE(errors.find(lammps + "/discs.contacts: the listed contact forces do not balance"), std::string::npos)
      << errors;
  EXPECT_NE(errors.find("every listed force lies along its line of centres"), std::string::npos) << errors;
  EXPECT_NE(errors.find("only the normal part"), std::string::npos) << errors;
  EXPECT_EQ(errors.find("not repulsive"), std::string::npos) << errors;
  EXPECT_NE(errors.find("--accept-unbalanced"), std::string::npos) << errors;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

// A flowing snapshot on purpose: the same mapping with --accept-unbalanced
// is analysed, and the summary says so.
TEST(CellifyForceBalance, AcceptUnbalancedIsRecorded) {
  const fs::path out = fresh_folder("accepted");
  ASSERT_EQ(run_cellify(lammps_atoms + " --contact-columns 'i=c_pa[1],j=c_pa[2],fx=c_pl[1],fy=c_pl[2]'" +
                        " --accept-unbalanced -o " + out.string()),
            0);
  const nlohmann::json summary = read_summary(out);
  EXPECT_EQ(summary["force_balance"], "accepted_unbalanced");
  EXPECT_NEAR(summary["max_net_force_ratio"].get<double>(), 0.954, 0.001);
  bool noted = false;
  for (const auto& note : summary["notes"])
    noted = noted || note.get<std::string>().find("do not balance") != std::string::npos;
  EXPECT_TRUE(noted);
  fs::remove_all(out);
}

// The limit on a native file: the loaded lattice (exactly balanced, mean
// force 4/3) with one force changed by 0.01 of 2 leaves discs 0 and 1 with
// a net force 0.0075 times the mean force (refused); by 0.0001, 7.5e-5
// times (accepted).
TEST(CellifyForceBalance, TheLimitSitsBetweenRoundOffAndAWrongForce) {
  const fs::path out = fresh_folder("native_unbalanced");
  std::string errors;
  const std::string unbalanced = loaded_lattice_with_force("-2.01", "unbalanced");
  EXPECT_EQ(run_cellify(unbalanced + " -o " + out.string(), &errors), 2);
  EXPECT_NE(errors.find(unbalanced + ": the listed contact forces do not balance: disc 0 (" + unbalanced + ":4)"),
            std::string::npos)
      << errors;
  EXPECT_NE(errors.find("0.0075 times the mean contact force, beyond the limit 0.001"), std::string::npos) << errors;
  EXPECT_EQ(errors.find("--contact-columns"), std::string::npos) << errors;  // not a LAMMPS dump
  EXPECT_FALSE(fs::exists(out / "summary.json"));

  // A run that stopped before it came to rest says so in its record.
  const std::string snapshot = loaded_lattice_with_force("-2.01", "snapshot", "meta stop-reason max-steps\n");
  EXPECT_EQ(run_cellify(snapshot + " -o " + out.string(), &errors), 2);
  EXPECT_NE(errors.find("the packing's record says its run stopped by max-steps, before it came to rest"),
            std::string::npos)
      << errors;
  fs::remove(snapshot);

  const std::string nearly = loaded_lattice_with_force("-2.0001", "nearly_balanced");
  ASSERT_EQ(run_cellify(nearly + " -o " + out.string()), 0);
  const nlohmann::json summary = read_summary(out);
  EXPECT_EQ(summary["force_balance"], "balanced");
  EXPECT_NEAR(summary["max_net_force_ratio"].get<double>(), 0.0001 / (96.0001 / 72), 1e-12);  // 72 contacts, forces 2 + 1 + 1 per disc
  fs::remove_all(out);
  fs::remove(unbalanced);
  fs::remove(nearly);
}

// Forces from overlaps are a model of the positions, not a measured
// equilibrium: a vacancy leaves its neighbours with a net force of one
// contact force, and the check does not apply.
TEST(CellifyForceBalance, ForcesFromOverlapsAreNotChecked) {
  const fs::path out = fresh_folder("overlaps");
  ASSERT_EQ(run_cellify(handmade + "/hexagonal_vacancy.packing -o " + out.string()), 0);
  const nlohmann::json summary = read_summary(out);
  EXPECT_EQ(summary["force_balance"], "not_checked");
  EXPECT_NEAR(summary["max_net_force_ratio"].get<double>(), 1, 1e-9);
  fs::remove_all(out);
}

}  // namespace
