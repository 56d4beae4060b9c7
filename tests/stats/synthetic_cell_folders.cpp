// synthetic_cell_folders: writes a cellify output folder (format version 2)
// of synthetic cells whose statistics are known by construction, for the
// end-to-end tests and the benchmark of stresscorr.
//
//   synthetic_cell_folders OUTDIR --cells N [--protocol iso] [--mu 0.1]
//       [--seed 1] [--lambda 1.1] [--m 2.2] [--hmax 2.4] [--noise 0.3]
//
// Per cell: order n from a fixed distribution (3..9); h_hat from the
// Weibull(lambda, m) truncated at hmax, h = h_hat (0.15 + 0.02 n);
// theta_c uniform in [0, pi), theta_s = theta_c + N(0, noise^2) (mod pi),
// so <cos 2(theta_s - theta_c)> = exp(-2 noise^2); 1% of the cells are
// isotropic (angles nan). Variant angles: contacts = centres turned by pi/2
// for triangles; boundary stress = centres + N(0, (2 noise)^2).
// Neighbour edges pair the cells' edge slots at random; discs have
// z in {3, 4, 5}, 10% rattlers with z in {0, 1}.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "cellstress/io/content_hash.hpp"

namespace {

constexpr double pi = 3.14159265358979323846;

double wrap_axial(double t) {
  double r = std::fmod(t, pi);
  return r < 0 ? r + pi : r;
}

std::string g17(double x) {
  if (std::isnan(x)) return "nan";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

// The summary's record of a table written in `path` with `rows` rows.
std::string table_record(const std::string& path, std::size_t rows) {
  std::ifstream in(path, std::ios::binary);
  return "{\"rows\": " + std::to_string(rows) + ", \"xxh3_64\": \"" +
         cellstress::io::hash_text(cellstress::io::content_hash(in, path)) + "\"}";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: synthetic_cell_folders OUTDIR --cells N [--protocol P] [--mu M] [--seed S] "
                 "[--lambda L] [--m M] [--hmax H] [--noise S]\n";
    return 2;
  }
  const std::string out = argv[1];
  long cells = 1000;
  std::string protocol = "iso";
  double mu = 0.1, lambda = 1.1, m = 2.2, hmax = 2.4, noise = 0.3;
  unsigned long seed = 1;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--cells") cells = std::stol(value);
    else if (key == "--protocol") protocol = value;
    else if (key == "--mu") mu = std::stod(value);
    else if (key == "--seed") seed = std::stoul(value);
    else if (key == "--lambda") lambda = std::stod(value);
    else if (key == "--m") m = std::stod(value);
    else if (key == "--hmax") hmax = std::stod(value);
    else if (key == "--noise") noise = std::stod(value);
    else {
      std::cerr << "synthetic_cell_folders: unknown option " << key << "\n";
      return 2;
    }
  }
  std::filesystem::create_directories(out);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::normal_distribution<double> normal(0, 1);
  std::discrete_distribution<int> order_law{0, 0, 0, 30, 28, 20, 12, 6, 3, 1};
  const double f_max = -std::expm1(-std::pow(hmax / lambda, m));

  std::vector<int> order(cells);
  std::ofstream cell_file(out + "/cells.csv");
  cell_file << "cell,order,cx,cy,area,aspect,theta_c,sxx,sxy,syy,s1,s2,p,q,h,theta_s,dtheta,tau_over_p,simple,"
               "contractible,theta_c_centres,aspect_centres,theta_c_contacts,aspect_contacts,theta_s_discs,h_discs,"
               "theta_s_boundary,h_boundary,discs\n";
  for (long c = 0; c < cells; ++c) {
    const int n = order_law(rng);
    order[c] = n;
    const double h_hat = lambda * std::pow(-std::log1p(-uniform(rng) * f_max), 1 / m);
    const double h = h_hat * (0.15 + 0.02 * n);
    const bool isotropic = uniform(rng) < 0.01;
    double theta_c = uniform(rng) * pi;
    double theta_s = wrap_axial(theta_c + noise * normal(rng));
    double theta_contacts = wrap_axial(theta_c + (n == 3 ? pi / 2 : 0.05 * normal(rng)));
    double theta_boundary = wrap_axial(theta_c + 2 * noise * normal(rng));
    if (isotropic) theta_c = theta_s = theta_contacts = theta_boundary = NAN;
    double dtheta = NAN, tau = NAN;
    if (!isotropic) {
      dtheta = theta_s - theta_c;
      if (dtheta >= pi / 2) dtheta -= pi;
      if (dtheta < -pi / 2) dtheta += pi;
      tau = h * std::sin(2 * dtheta);
    }
    const double p = 1.0, q = h * p;
    cell_file << c << "," << n << "," << g17(uniform(rng) * 100) << "," << g17(uniform(rng) * 100) << ","
              << g17(1 + uniform(rng)) << "," << g17(1 + uniform(rng)) << "," << g17(theta_c) << ",1,0,1,"
              << g17(p + q) << "," << g17(p - q) << "," << g17(p) << "," << g17(q) << "," << g17(h) << ","
              << g17(theta_s) << "," << g17(dtheta) << "," << g17(tau) << ",1,1," << g17(theta_c) << ",1.5,"
              << g17(theta_contacts) << ",1.4," << g17(theta_s) << "," << g17(h) << "," << g17(theta_boundary) << ","
              << g17(h * 1.1) << ",";
    for (int k = 0; k < n; ++k) cell_file << (k ? " " : "") << (c * 7 + k) % (2 * cells);
    cell_file << "\n";
  }

  // Neighbours: every cell has n edge slots; random slots are paired.
  std::vector<long> slots;
  for (long c = 0; c < cells; ++c)
    for (int k = 0; k < order[c]; ++k) slots.push_back(c);
  std::shuffle(slots.begin(), slots.end(), rng);
  std::ofstream neighbour_file(out + "/cell_neighbours.csv");
  neighbour_file << "cell_a,cell_b\n";
  for (std::size_t k = 0; k + 1 < slots.size(); k += 2) neighbour_file << slots[k] << "," << slots[k + 1] << "\n";

  std::ofstream disc_file(out + "/discs.csv");
  disc_file << "disc,x,y,r,z,rattler,area,sxx,sxy,syx,syy\n";
  long backbone = 0, rattlers = 0;
  for (long d = 0; d < 2 * cells; ++d) {
    const bool rattler = uniform(rng) < 0.1;
    const int z = rattler ? static_cast<int>(uniform(rng) * 2) : 3 + static_cast<int>(uniform(rng) * 3);
    (rattler ? rattlers : backbone)++;
    disc_file << d << "," << g17(uniform(rng) * 100) << "," << g17(uniform(rng) * 100) << "," << g17(0.7 + 0.6 * uniform(rng))
              << "," << z << "," << rattler << "," << (rattler ? "0" : g17(2 + uniform(rng))) << ","
              << (rattler ? "nan,nan,nan,nan" : "1,0,0,1") << "\n";
  }

  cell_file.close();
  neighbour_file.close();
  disc_file.close();
  const double stress_xx = protocol == "aniso" ? 0.7 : 1.0;
  std::ofstream summary(out + "/summary.json");
  summary << "{\"format\": \"cellstress-cells\", \"format_version\": 2, \"program_version\": \"synthetic\",\n"
          << " \"input\": \"synthetic\",\n"
          << " \"tables\": {\"cells.csv\": " << table_record(out + "/cells.csv", static_cast<std::size_t>(cells))
          << ", \"discs.csv\": " << table_record(out + "/discs.csv", static_cast<std::size_t>(2 * cells))
          << ", \"cell_neighbours.csv\": " << table_record(out + "/cell_neighbours.csv", slots.size() / 2) << "},\n"
          << " \"protocol\": \"" << protocol << "\", \"mu\": " << g17(mu) << ", \"seed\": " << seed << ",\n"
          << " \"n_discs\": " << 2 * cells << ", \"n_backbone\": " << backbone << ", \"n_rattlers\": " << rattlers
          << ", \"n_cells\": " << cells << ",\n"
          << " \"system_stress\": {\"xx\": " << g17(stress_xx) << ", \"xy\": 0, \"yy\": 1},\n"
          << " \"system_stress_backbone\": {\"xx\": " << g17(stress_xx) << ", \"xy\": 0, \"yy\": 1},\n"
          << " \"lx\": 100, \"ly\": 100, \"cell_shape\": \"centres\", \"cell_stress\": \"discs\", \"notes\": []}\n";
  return 0;
}
