#include "rod/strain_domain.hpp"

#include "app/number.hpp"
#include "rod/kinematics.hpp"

#include <cmath>
#include <limits>
#include <sstream>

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
         (in_domain(s) ? ", within" : ", below") + " the model's minimum " + app::number(kMinStretch);
}

std::optional<RangeViolation> check_tension_range(const std::vector<Section>& sections, const std::vector<Tendon>& tendons) {
  const std::size_t n = tendons.size();
  for (std::size_t s = 0; s < sections.size(); ++s) {
    const Section& sec = sections[s];
    std::vector<std::size_t> through;  // the tendons running through section s
    for (std::size_t i = 0; i < n; ++i)
      if (tendons[i].sections > static_cast<int>(s)) through.push_back(i);
    if (through.empty()) continue;
    for (const double R : {sec.radius_base, sec.radius_tip}) {
      const Vector6 Sigma = stiffness_diagonal(sec.material, R);
      // the paths: the centre line (-1) and every tendon through the section
      std::vector<int> paths{-1};
      for (std::size_t k : through) paths.push_back(static_cast<int>(k));
      for (const int k : paths) {
        const Eigen::Vector3d r = k < 0 ? Eigen::Vector3d::Zero() : tendons[static_cast<std::size_t>(k)].d;
        // lambda(r) = 1 - sum_i T_i c_i(r),  c_i(r) = 1/(E A) + d_iz r_z / (E J) + d_iy r_y / (E J)
        std::vector<double> c(n, 0.0), T(n, 0.0);
        double lambda = 1.0;
        for (std::size_t i : through) {
          const Eigen::Vector3d& d = tendons[i].d;
          c[i] = 1.0 / Sigma(lie::kLinear) + d.z() * r.z() / Sigma(lie::kAngular + 1) + d.y() * r.y() / Sigma(lie::kAngular + 2);
          T[i] = c[i] > 0.0 ? tendons[i].tension_max : tendons[i].tension_min;  // the worst corner of the box
          lambda -= T[i] * c[i];
        }
        if (lambda >= kMinStretch) continue;
        // the largest contributor, and the tension_max it may have with the others at this corner
        std::size_t worst = through.front();
        for (std::size_t i : through)
          if (T[i] * c[i] > T[worst] * c[worst]) worst = i;
        const double others = 1.0 - lambda - T[worst] * c[worst];
        const double allowed = (1.0 - kMinStretch - others) / c[worst];
        std::ostringstream why;
        why << "outside the model's domain: in the static arc of section " << s << " (radius " << app::number(R)
            << " m, no gravity), the tensions (";
        for (std::size_t i : through) why << (i == through.front() ? "" : ", ") << tendons[i].name;
        why << ") = (";
        for (std::size_t i : through) why << (i == through.front() ? "" : ", ") << app::number(T[i]);
        why << ") N compress " << path_name(tendons, k) << " to stretch " << app::number(lambda) << " (below "
            << app::number(kMinStretch) << ": that side of the arm is squeezed to "
            << (lambda > 0 ? "a fraction" : "nothing") << " of its length and the tendon force stops bending it); ";
        if (allowed >= tendons[worst].tension_min)
          why << "with the other tendons at these tensions, " << tendons[worst].name << " may reach at most "
              << app::number(allowed) << " N";
        else
          why << "with the other tendons at these tensions no tension of " << tendons[worst].name << " is inside it";
        return RangeViolation{"tendons[" + std::to_string(worst) + "].tension_max", app::number(tendons[worst].tension_max),
                              why.str()};
      }
    }
  }
  return std::nullopt;
}

}  // namespace softloop::rod
