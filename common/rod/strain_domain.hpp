#pragma once
// The model's domain of validity in strain.
//
// The cross-section law (12) is linear in xi - xi* and the tendon wrench (14e) pulls along the cable tangent
// t = normalize(nu + k x d). Both describe the rod only while every material line the model follows keeps a
// length well above zero. The stretch of the line through the point r of the cross-section (r_x = 0) is
//   lambda(r) = e1 . (nu + k x r) = nu_x + kappa_y r_z - kappa_z r_y            (the centre line: lambda(0) = nu_x)
// As lambda(d) -> 0 on a tendon's path, that side of the arm is compressed to zero length, the cable tangent
// turns over and the tendon force changes sign: more tension then no longer bends the arm further (the same tip
// at 25 N and at 30 N) and the integrator eventually fails. The model's domain here:
//   lambda >= kMinStretch on the centre line and on the path of every tendon, in every piece.
// PCS strains are constant over a piece, so the check is one evaluation per piece and path.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rod/model.hpp"

namespace softloop::rod {

// [-] the smallest stretch of the centre line and of every tendon path the model is taken to hold for: no
// material line it follows compressed to less than half its length (a linear, small-strain law at 50 %
// compression is already far outside what it was fitted for).
constexpr double kMinStretch = 0.5;

// The smallest stretch over the arm and where it is.
struct Stretch {
  double lambda = 1.0;  // [-] e1 . (nu + k x r)
  int piece = -1;       // the piece where it is smallest
  int tendon = -1;      // the tendon whose path it is; -1: the centre line
};

// lambda over the centre line and every tendon path of every piece, at q; the smallest one.
Stretch min_stretch(const RodModel& model, const Eigen::VectorXd& q);

inline bool in_domain(const Stretch& s) { return s.lambda >= kMinStretch; }

// "the path of tendon T0 in piece 0 (section 0) is at stretch 0.31, below the model's minimum 0.5"
std::string describe(const RodModel& model, const Stretch& s);

// The check of a configuration's tension range against the domain, on load (rod::build_model).
//
// Why this bound: without gravity and tip loads, the static equilibrium of a piece under tendon tensions T_i is
// the exact arc Sigma (xi - xi*) = sum_i T_i [e1 x d_i; -e1] (tangent t = e1 while lambda > 0; both tendon
// models agree; README Physics, the tendon-arc check), so the stretch of the path at r is linear in the tensions:
//   lambda(r) = 1 - sum_i T_i c_i(r),   c_i(r) = 1 / (E A) + (d_i . r) / (E J)
// and its smallest value over the box [tension_min, tension_max] is at the corner T_i = tension_max where
// c_i > 0 and tension_min elsewhere. This is evaluated for the centre line and every tendon path of every section,
// at both ends of a tapered section (E A, E J at radius_base and radius_tip). It is exact for the arc and needs
// no solver; gravity and a tip load come on top and are caught at run time by min_stretch.
//
// nullopt when every corner stays in the domain, else the refusal "tendons[i].tension_max", "VALUE", "why".
struct RangeViolation {
  std::string field;  // e.g. "tendons[0].tension_max"
  std::string value;  // e.g. "50"
  std::string why;
};
std::optional<RangeViolation> check_tension_range(const std::vector<Section>& sections, const std::vector<Tendon>& tendons);

}  // namespace softloop::rod
