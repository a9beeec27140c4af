#include "rod/strain_domain.hpp"

#include "app/number.hpp"
#include "rod/kinematics.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

namespace softloop::rod {

namespace {

// lambda(r) = nu_x + kappa_y r_z - kappa_z r_y
double stretch(const Vector6& xi, const Eigen::Vector3d& r) {
  const Eigen::Vector3d k = xi.segment<3>(lie::kAngular);
  const Eigen::Vector3d nu = xi.segment<3>(lie::kLinear);
  return nu.x() + k.y() * r.z() - k.z() * r.y();
}

std::string path_name(const std::vector<Tendon>& tendons, int tendon) {
  return tendon < 0 ? std::string("the centre line")
                    : "the path of tendon " + tendons[static_cast<std::size_t>(tendon)].name;
}

}  // namespace

Stretch min_stretch(const RodModel& model, const Eigen::VectorXd& q) {
  Stretch s;
  s.lambda = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < model.pieces.size(); ++j) {
    const Piece& piece = model.pieces[j];
    const Vector6 xi = piece_strain(piece, q);
    const auto consider = [&](double lambda, int tendon) {
      if (lambda < s.lambda || std::isnan(lambda)) s = {lambda, static_cast<int>(j), tendon};
    };
    consider(stretch(xi, Eigen::Vector3d::Zero()), -1);
    for (int i : piece.tendons) consider(stretch(xi, model.tendon(i).d), i);
  }
  return s;
}

std::string describe(const RodModel& model, const Stretch& s) {
  std::vector<Tendon> tendons;
  for (int i = 0; i < model.n_tendons(); ++i) tendons.push_back(model.tendon(i));
  const Piece& piece = model.pieces.at(static_cast<std::size_t>(s.piece));
  return path_name(tendons, s.tendon) + " in piece " + std::to_string(s.piece) + " (section " +
         std::to_string(piece.section) + ") is at stretch " + app::number(s.lambda) +
         (in_domain(s) ? ", at or above" : ", below") + " the model's minimum " + app::number(kMinStretch);
}

namespace {

// One place the range is checked at: a section, one of its radii, one path (-1: the centre line), with
// c_i(r) = 1/(E A) + d_iz r_z / (E J) + d_iy r_y / (E J) for every tendon i through the section (0 otherwise).
struct Point {
  std::size_t section = 0;
  double radius = 0.0;  // [m]
  int path = -1;
  std::vector<double> c;  // [1/N]
};

std::vector<Point> points(const std::vector<Section>& sections, const std::vector<Tendon>& tendons) {
  std::vector<Point> out;
  for (std::size_t s = 0; s < sections.size(); ++s) {
    std::vector<std::size_t> through;  // the tendons running through section s
    for (std::size_t i = 0; i < tendons.size(); ++i)
      if (tendons[i].sections > static_cast<int>(s)) through.push_back(i);
    if (through.empty()) continue;
    for (const double R : {sections[s].radius_base, sections[s].radius_tip}) {
      const Vector6 Sigma = stiffness_diagonal(sections[s].material, R);
      std::vector<int> paths{-1};
      for (std::size_t k : through) paths.push_back(static_cast<int>(k));
      for (const int k : paths) {
        const Eigen::Vector3d r = k < 0 ? Eigen::Vector3d::Zero() : tendons[static_cast<std::size_t>(k)].d;
        Point p{s, R, k, std::vector<double>(tendons.size(), 0.0)};
        for (std::size_t i : through) {
          const Eigen::Vector3d& d = tendons[i].d;
          p.c[i] = 1.0 / Sigma(lie::kLinear) + d.z() * r.z() / Sigma(lie::kAngular + 1) +
                   d.y() * r.y() / Sigma(lie::kAngular + 2);
        }
        out.push_back(std::move(p));
      }
    }
  }
  return out;
}

// The worst corner of the tension box for a point: T_i = tension_max where c_i > 0, tension_min elsewhere.
std::vector<double> worst_corner(const Point& p, const std::vector<Tendon>& tendons) {
  std::vector<double> T(tendons.size());
  for (std::size_t i = 0; i < tendons.size(); ++i) T[i] = p.c[i] > 0.0 ? tendons[i].tension_max : tendons[i].tension_min;
  return T;
}

double lambda_at(const Point& p, const std::vector<double>& T) {
  double lambda = 1.0;  // lambda(r) = 1 - sum_i T_i c_i(r)
  for (std::size_t i = 0; i < T.size(); ++i) lambda -= T[i] * p.c[i];
  return lambda;
}

}  // namespace

std::optional<RangeViolation> check_tension_range(const std::vector<Section>& sections, const std::vector<Tendon>& tendons) {
  const std::vector<Point> all = points(sections, tendons);
  // the most compressed line over every point at its worst corner
  const Point* worst_point = nullptr;
  double worst_lambda = kMinStretch;
  for (const Point& p : all) {
    const double lambda = lambda_at(p, worst_corner(p, tendons));
    if (lambda < worst_lambda) {
      worst_lambda = lambda;
      worst_point = &p;
    }
  }
  if (!worst_point) return std::nullopt;
  const Point& p = *worst_point;
  const std::vector<double> T = worst_corner(p, tendons);
  std::size_t w = 0;  // the tendon that contributes most there
  for (std::size_t i = 0; i < tendons.size(); ++i)
    if (T[i] * p.c[i] > T[w] * p.c[w]) w = i;
  // The largest tension_max of tendon w that keeps every point in the domain, with the other tendons at `others`
  // (each point's worst corner, or every other tendon at tension_min).
  const auto bound = [&](bool at_corner) {
    double b = std::numeric_limits<double>::infinity();
    for (const Point& q : all) {
      if (!(q.c[w] > 0.0)) continue;
      const std::vector<double> corner = worst_corner(q, tendons);
      double others = 0.0;
      for (std::size_t j = 0; j < tendons.size(); ++j)
        if (j != w) others += (at_corner ? corner[j] : tendons[j].tension_min) * q.c[j];
      b = std::min(b, (1.0 - kMinStretch - others) / q.c[w]);
    }
    return b;
  };
  const double with_others = bound(true), alone = bound(false);
  std::ostringstream why;
  why << "outside the model's domain: in the static arc of section " << p.section << " (radius " << app::number(p.radius)
      << " m, no gravity) the tensions (";
  bool first = true;
  for (std::size_t i = 0; i < tendons.size(); ++i)
    if (p.c[i] != 0.0) why << (std::exchange(first, false) ? "" : ", ") << tendons[i].name;
  why << ") = (";
  first = true;
  for (std::size_t i = 0; i < tendons.size(); ++i)
    if (p.c[i] != 0.0) why << (std::exchange(first, false) ? "" : ", ") << app::number(T[i]);
  why << ") N compress " << path_name(tendons, p.path) << " to stretch " << app::number(worst_lambda)
      << ", below the minimum " << app::number(kMinStretch) << " (no line the model follows may shrink below half its "
      << "length; at stretch 0 a tendon's force stops bending the arm); ";
  const std::string& name = tendons[w].name;
  if (with_others >= tendons[w].tension_min)
    why << "with the other tendons' ranges as they are, " << name << " may reach at most " << app::number(with_others) << " N";
  else if (alone >= tendons[w].tension_min)
    why << "the other tendons' ranges alone leave the domain; " << name
        << " alone (the others at tension_min) may reach at most " << app::number(alone) << " N";
  else
    why << "no tension of " << name << " stays inside it";
  return RangeViolation{"tendons[" + std::to_string(w) + "].tension_max", app::number(tendons[w].tension_max), why.str()};
}

}  // namespace softloop::rod
