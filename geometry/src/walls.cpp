#include "cellstress/geometry/walls.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "cellstress/io/input_error.hpp"
#include "cellstress/mechanics/overlap_force.hpp"

namespace cellstress::geometry {

std::vector<std::size_t> PlaneGraph::edges_to_check() const {
  // The segments are the last edges, and embedded last (plane_graph).
  const auto n_segments = static_cast<std::ptrdiff_t>(wall_vertices.empty() ? 0 : edges_with_walls.size() - first_segment);
  return {embedded.begin(), embedded.end() - n_segments};
}
namespace {

bool along_x(io::BoxFace face) { return face == io::BoxFace::ylo || face == io::BoxFace::yhi; }

void check_walls(const io::Packing& p) {
  for (std::size_t w = 0; w < p.walls.size(); ++w) {
    const io::Wall& wall = p.walls[w];
    const bool periodic = along_x(wall.face) ? p.box.periodic_y() : p.box.periodic_x();
    if (periodic)
      throw io::InputError(p.source, wall.line,
                           std::string("a wall on the box face ") + io::face_name(wall.face) +
                               ", but the box is periodic across it");
    for (std::size_t v = 0; v < w; ++v)
      if (p.walls[v].face == wall.face)
        throw io::InputError(p.source, wall.line,
                             std::string("a second wall on the box face ") + io::face_name(wall.face));
  }
}

Eigen::Vector2d centre(const io::Disc& d) { return {d.x, d.y}; }

std::string disc_name(const io::Packing& p, std::size_t g) { return std::to_string(p.discs[g].id); }

WallContactEdge touching(const io::Packing& p, std::size_t disc, std::size_t wall) {
  const io::Disc& d = p.discs[disc];
  const io::BoxFace face = p.walls[wall].face;
  WallContactEdge c;
  c.disc = disc;
  c.wall = wall;
  c.point = centre(d) - d.r * inward_normal(face);
  c.overlap = d.r - io::distance_inside(p.box, face, d.x, d.y);
  return c;
}

WallContacts listed_wall_contacts(const io::Packing& p, double tolerance) {
  WallContacts out;
  out.forces = WallForces::listed;
  const std::string& file = contacts_file(p);
  std::vector<std::pair<std::size_t, std::size_t>> seen;  // (disc, wall) of the contacts so far, with their index
  std::vector<long> seen_line;
  for (const io::WallContact& k : p.wall_contacts) {
    if (k.disc >= p.discs.size() || k.wall >= p.walls.size())
      throw io::InputError(file, k.line, "wall contact names a disc or a wall that does not exist");
    WallContactEdge c = touching(p, k.disc, k.wall);
    c.force = {k.fx, k.fy};
    c.line = k.line;
    if (-c.overlap > tolerance) {
      std::ostringstream what;
      what.precision(6);
      what << "wall contact of disc " << disc_name(p, k.disc) << " with the wall on " << io::face_name(p.walls[k.wall].face)
           << ", but the disc is " << -c.overlap << " away from it, beyond the gap tolerance " << tolerance;
      throw io::InputError(file, k.line, what.str());
    }
    if (!(c.force.dot(inward_normal(p.walls[k.wall].face)) > 0)) {
      ++out.n_nonrepulsive_dropped;
      continue;
    }
    out.contacts.push_back(c);
  }
  // Each (disc, wall) once.
  std::vector<std::size_t> order(out.contacts.size());
  for (std::size_t a = 0; a < order.size(); ++a) order[a] = a;
  const auto key = [&](std::size_t a) { return std::make_pair(out.contacts[a].disc, out.contacts[a].wall); };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return std::make_pair(key(a), a) < std::make_pair(key(b), b); });
  for (std::size_t a = 1; a < order.size(); ++a)
    if (key(order[a]) == key(order[a - 1])) {
      const WallContactEdge& second = out.contacts[std::max(order[a], order[a - 1])];
      throw io::InputError(file, second.line,
                           "wall contact of disc " + disc_name(p, second.disc) + " with the wall on " +
                               io::face_name(p.walls[second.wall].face) + " is listed twice");
    }
  return out;
}

WallContacts overlap_wall_contacts(const io::Packing& p, mechanics::OverlapLaw law, double kn) {
  WallContacts out;
  out.forces = WallForces::overlap;
  for (std::size_t g = 0; g < p.discs.size(); ++g)
    for (std::size_t w = 0; w < p.walls.size(); ++w) {
      WallContactEdge c = touching(p, g, w);
      if (!(c.overlap > 0)) continue;
      // A wall is a disc of infinite radius: R = r, which two discs of
      // radius 2r give as well.
      const double r = p.discs[g].r;
      c.force = mechanics::overlap_normal_force(law, kn, c.overlap, 2 * r, 2 * r) * inward_normal(p.walls[w].face);
      out.contacts.push_back(c);
    }
  return out;
}

WallContacts balancing_wall_contacts(const io::Packing& p, const ContactNetwork& net,
                                     const std::vector<Eigen::Vector2d>& body, double tolerance) {
  WallContacts out;
  out.forces = WallForces::balance;
  std::vector<Eigen::Vector2d> net_force(p.discs.size(), Eigen::Vector2d::Zero());
  for (const ContactEdge& e : net.edges) {
    net_force[e.i] += e.force;
    net_force[e.j] -= e.force;
  }
  if (!body.empty())
    for (std::size_t g = 0; g < p.discs.size(); ++g) net_force[g] += body[g];
  std::vector<WallContactEdge> touched;
  for (std::size_t g = 0; g < p.discs.size(); ++g) {
    touched.clear();
    for (std::size_t w = 0; w < p.walls.size(); ++w) {
      const WallContactEdge c = touching(p, g, w);
      if (-c.overlap <= tolerance) touched.push_back(c);
    }
    if (touched.size() > 2)
      throw io::InputError(p.source, p.discs[g].line,
                           "disc " + disc_name(p, g) +
                               " touches three walls: its wall forces cannot be found from its balance");
    for (WallContactEdge& c : touched) {
      const Eigen::Vector2d n = inward_normal(p.walls[c.wall].face);
      // One wall takes the whole force that closes the balance; two walls
      // (at a corner, perpendicular) each the normal part along theirs.
      c.force = touched.size() == 1 ? Eigen::Vector2d(-net_force[g]) : Eigen::Vector2d(-net_force[g].dot(n) * n);
      if (!(c.force.dot(n) > 0)) {
        ++out.n_nonrepulsive_dropped;
        continue;
      }
      out.contacts.push_back(c);
    }
  }
  return out;
}

}  // namespace

std::vector<Eigen::Vector2d> body_forces(const io::Packing& p, const Options& options) {
  std::vector<Eigen::Vector2d> body;
  if (p.body_forces.empty() && !options.gravity) return body;
  if (!p.body_forces.empty() && p.body_forces.size() != p.discs.size())
    throw io::InputError(p.source, "the packing gives body forces for " + std::to_string(p.body_forces.size()) +
                                       " of its " + std::to_string(p.discs.size()) + " discs");
  body.assign(p.discs.size(), Eigen::Vector2d::Zero());
  for (std::size_t g = 0; g < p.body_forces.size(); ++g) body[g] = {p.body_forces[g].x, p.body_forces[g].y};
  if (options.gravity) {
    const Eigen::Vector2d gravity(options.gravity->x, options.gravity->y);
    for (std::size_t g = 0; g < p.discs.size(); ++g) {
      const io::Disc& d = p.discs[g];
      double mass = d.mass;
      if (!(mass > 0)) {
        if (!options.density)
          throw io::InputError(p.source, d.line,
                               "gravity needs the mass of disc " + std::to_string(d.id) +
                                   ", which the packing does not give: give a density (cellify --density RHO, "
                                   "mass = RHO pi r^2)");
        mass = *options.density * M_PI * d.r * d.r;
      }
      body[g] += mass * gravity;
    }
  }
  return body;
}

Eigen::Vector2d inward_normal(io::BoxFace face) {
  switch (face) {
    case io::BoxFace::xlo: return {1, 0};
    case io::BoxFace::xhi: return {-1, 0};
    case io::BoxFace::ylo: return {0, 1};
    case io::BoxFace::yhi: return {0, -1};
  }
  return {0, 0};
}

WallContacts find_wall_contacts(const io::Packing& p, const ContactNetwork& net,
                                const std::vector<Eigen::Vector2d>& body, const Options& options) {
  check_walls(p);
  if (p.walls.empty()) return {};
  if (net.from_overlaps) return overlap_wall_contacts(p, options.contact_law, net.kn);
  const double tolerance = gap_tolerance(p, options);
  if (p.has_wall_forces) return listed_wall_contacts(p, tolerance);
  return balancing_wall_contacts(p, net, body, tolerance);
}

BackboneWithWalls find_backbone_with_walls(const io::Packing& p, const ContactNetwork& net, const WallContacts& walls,
                                           int min_contacts) {
  const std::size_t n = p.discs.size(), n_contacts = net.edges.size();
  std::vector<mechanics::DiscPair> pairs = disc_pairs(net.edges);
  BackboneWithWalls out;
  if (p.walls.empty()) {
    out.backbone = mechanics::find_backbone(n, pairs, min_contacts);
    return out;
  }
  for (const WallContactEdge& c : walls.contacts) pairs.push_back({c.disc, n + c.wall});
  // A wall is never removed: it holds itself by self-contacts, each
  // counting 2, up to the threshold.
  const std::size_t first_pseudo = pairs.size();
  for (std::size_t w = 0; w < p.walls.size(); ++w)
    for (int k = 0; 2 * k < min_contacts; ++k) pairs.push_back({n + w, n + w});
  mechanics::Backbone all = mechanics::find_backbone(n + p.walls.size(), pairs, min_contacts);
  mechanics::Backbone& bb = out.backbone;
  bb.member.assign(all.member.begin(), all.member.begin() + static_cast<std::ptrdiff_t>(n));
  bb.z.assign(all.z.begin(), all.z.begin() + static_cast<std::ptrdiff_t>(n));
  bb.n_discs = static_cast<std::size_t>(std::count(bb.member.begin(), bb.member.end(), 1));
  for (std::size_t k : all.edges) {
    if (k < n_contacts) bb.edges.push_back(k);
    else if (k < first_pseudo) out.wall_edges.push_back(k - n_contacts);
  }
  return out;
}

PlaneGraph plane_graph(const io::Packing& p, const ContactNetwork& net, const mechanics::Backbone& backbone,
                       const std::vector<std::size_t>& wall_edges, const WallContacts& walls) {
  PlaneGraph g;
  g.n_discs = p.discs.size();
  g.embedded = backbone.edges;
  g.first_wall_edge = g.first_segment = net.edges.size();
  if (wall_edges.empty()) return g;
  std::vector<ContactEdge>& edges = g.edges_with_walls;
  edges = net.edges;
  // Each wall's vertices with their coordinate along it.
  std::vector<std::vector<std::pair<double, std::size_t>>> chain(p.walls.size());
  const auto add_vertex = [&](const Eigen::Vector2d& at) {
    g.wall_vertices.push_back(at);
    return g.n_discs + g.wall_vertices.size() - 1;
  };
  for (std::size_t k : wall_edges) {
    const WallContactEdge& c = walls.contacts[k];
    const std::size_t v = add_vertex(c.point);
    ContactEdge e;
    e.i = c.disc;
    e.j = v;
    e.branch = c.point - centre(p.discs[c.disc]);
    e.force = c.force;
    e.overlap = c.overlap;
    e.line = c.line;
    edges.push_back(e);
    g.embedded.push_back(edges.size() - 1);
    chain[c.wall].emplace_back(along_x(p.walls[c.wall].face) ? c.point.x() : c.point.y(), v);
  }
  // A corner joins the chains of two walls that meet there.
  for (std::size_t a = 0; a < p.walls.size(); ++a)
    for (std::size_t b = 0; b < p.walls.size(); ++b) {
      const io::BoxFace fa = p.walls[a].face, fb = p.walls[b].face;
      if (!along_x(fa) || along_x(fb)) continue;
      const double x = fb == io::BoxFace::xlo ? 0 : p.box.lx(), y = fa == io::BoxFace::ylo ? 0 : p.box.ly();
      const std::size_t v = add_vertex({x, y});
      chain[a].emplace_back(x, v);
      chain[b].emplace_back(y, v);
    }
  g.first_segment = edges.size();
  for (std::size_t w = 0; w < p.walls.size(); ++w) {
    std::vector<std::pair<double, std::size_t>>& vertices = chain[w];
    std::sort(vertices.begin(), vertices.end());
    const auto join = [&](std::size_t from, std::size_t to, mechanics::Image image) {
      ContactEdge e;
      e.i = from;
      e.j = to;
      e.image = image;
      const mechanics::Vector2 t = p.box.translation(image);
      e.branch = g.wall_vertices[to - g.n_discs] + Eigen::Vector2d(t.x, t.y) - g.wall_vertices[from - g.n_discs];
      edges.push_back(e);
      g.embedded.push_back(edges.size() - 1);
    };
    for (std::size_t k = 1; k < vertices.size(); ++k) join(vertices[k - 1].second, vertices[k].second, {});
    // Along a periodic direction the chain closes through the next image.
    const bool periodic = along_x(p.walls[w].face) ? p.box.periodic_x() : p.box.periodic_y();
    if (periodic && !vertices.empty())
      join(vertices.back().second, vertices.front().second,
           along_x(p.walls[w].face) ? mechanics::Image{1, 0} : mechanics::Image{0, 1});
  }
  return g;
}

}  // namespace cellstress::geometry
