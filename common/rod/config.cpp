#include "rod/config.hpp"

#include "app/number.hpp"
#include "app/printable.hpp"
#include "rod/strain_domain.hpp"

#include <proto/rod_model.pb.h>

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

namespace softloop::rod {

namespace {

class Checker {
 public:
  explicit Checker(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void fail(const std::string& field, const std::string& value, const std::string& why) const {
    throw ConfigError(source_ + ": " + field + " = " + value + ": " + why);
  }
  void finite(const std::string& field, double v) const {
    if (!std::isfinite(v)) fail(field, app::number(v), "must be finite");
  }
  void positive(const std::string& field, double v) const {
    finite(field, v);
    if (!(v > 0.0)) fail(field, app::number(v), "must be > 0");
  }
  void non_negative(const std::string& field, double v) const {
    finite(field, v);
    if (!(v >= 0.0)) fail(field, app::number(v), "must be >= 0");
  }
  Eigen::Vector3d vector(const std::string& field, const config::Vector3& v) const {
    finite(field + ".x", v.x());
    finite(field + ".y", v.y());
    finite(field + ".z", v.z());
    return {v.x(), v.y(), v.z()};
  }

 private:
  std::string source_;
};

class Collector : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, int column, const std::string& message) override {
    if (first.empty())
      first = "line " + std::to_string(line + 1) + ", column " + std::to_string(column + 1) + ": " + app::printable(message, 200);
  }
  void AddWarning(int, int, const std::string&) override {}
  std::string first;
};

int strain_from_enum(config::Strain s) {
  switch (s) {
    case config::KAPPA_X: return 0;
    case config::KAPPA_Y: return 1;
    case config::KAPPA_Z: return 2;
    case config::NU_X: return 3;
    case config::NU_Y: return 4;
    case config::NU_Z: return 5;
    default: return -1;
  }
}

}  // namespace

std::shared_ptr<const RodModel> build_model(const config::RodModel& c, const std::string& source) {
  const Checker check(source);
  RodDescription d;
  d.name = c.name();

  if (c.sections_size() == 0) check.fail("sections", "[]", "at least one section is required");
  for (int i = 0; i < c.sections_size(); ++i) {
    const auto& s = c.sections(i);
    const std::string f = "sections[" + std::to_string(i) + "]";
    Section sec;
    sec.name = s.name();
    check.positive(f + ".length", s.length());
    check.positive(f + ".radius_base", s.radius_base());
    sec.length = s.length();
    sec.radius_base = s.radius_base();
    sec.radius_tip = s.has_radius_tip() ? s.radius_tip() : s.radius_base();
    check.positive(f + ".radius_tip", sec.radius_tip);
    if (!s.has_material()) check.fail(f + ".material", "<absent>", "a material is required");
    const auto& m = s.material();
    check.positive(f + ".material.youngs_modulus", m.youngs_modulus());
    check.finite(f + ".material.poisson_ratio", m.poisson_ratio());
    if (!(m.poisson_ratio() > -1.0 && m.poisson_ratio() <= 0.5))
      check.fail(f + ".material.poisson_ratio", app::number(m.poisson_ratio()), "must be in (-1, 0.5]");
    check.non_negative(f + ".material.shear_viscosity", m.shear_viscosity());
    check.positive(f + ".material.density", m.density());
    sec.material.E = m.youngs_modulus();
    sec.material.nu = m.poisson_ratio();
    sec.material.G = m.youngs_modulus() / (2.0 * (1.0 + m.poisson_ratio()));
    sec.material.eta = m.shear_viscosity();
    sec.material.rho = m.density();
    sec.pieces = s.has_pieces() ? static_cast<int>(s.pieces()) : 1;
    if (sec.pieces < 1 || sec.pieces > 1000) check.fail(f + ".pieces", std::to_string(s.pieces()), "must be in [1, 1000]");
    std::vector<int> strains;
    std::set<int> seen;
    for (int k = 0; k < s.strains_size(); ++k) {
      const int idx = strain_from_enum(s.strains(k));
      const std::string fk = f + ".strains[" + std::to_string(k) + "]";
      if (idx < 0) check.fail(fk, config::Strain_Name(s.strains(k)), "not a strain");
      if (!seen.insert(idx).second) check.fail(fk, config::Strain_Name(s.strains(k)), "listed twice");
      strains.push_back(idx);
    }
    if (strains.empty()) strains = {0, 1, 2, 3, 4, 5};
    std::sort(strains.begin(), strains.end());
    sec.strains = std::move(strains);
    d.sections.push_back(sec);
  }
  // n_q = sum over sections of pieces x strains; the dense M, C, K, D are n_q x n_q
  std::size_t n_q = 0;
  for (const auto& sec : d.sections) n_q += static_cast<std::size_t>(sec.pieces) * sec.strains.size();
  if (n_q > kMaxCoordinates)
    check.fail("sections", std::to_string(n_q) + " coordinates (pieces x strains, every section)",
               "at most " + std::to_string(kMaxCoordinates) + ", the coordinates a RobotState carries (MAX_DOFS)");

  for (int i = 0; i < c.tendons_size(); ++i) {
    const auto& t = c.tendons(i);
    const std::string f = "tendons[" + std::to_string(i) + "]";
    Tendon tendon;
    tendon.name = t.name();
    if (tendon.name.empty()) tendon.name.append("T").append(std::to_string(i));  // (append: GCC 12's false -Wrestrict)
    check.non_negative(f + ".offset", t.offset());
    check.finite(f + ".angle_deg", t.angle_deg());
    tendon.sections = t.has_sections() ? static_cast<int>(t.sections()) : 1;
    if (tendon.sections < 1 || tendon.sections > c.sections_size())
      check.fail(f + ".sections", std::to_string(t.sections()),
                 "must be in [1, " + std::to_string(c.sections_size()) + "] (the number of sections)");
    for (int s = 0; s < tendon.sections; ++s) {
      const auto& sec = d.sections[static_cast<std::size_t>(s)];
      const double r = std::min(sec.radius_base, sec.radius_tip);
      if (!(t.offset() < r))
        check.fail(f + ".offset", app::number(t.offset()),
                   "must lie inside the cross-section of section " + std::to_string(s) + " (radius " + app::number(r) + " m)");
    }
    check.non_negative(f + ".tension_min", t.tension_min());
    check.finite(f + ".tension_max", t.tension_max());
    if (!(t.tension_max() >= t.tension_min()))
      check.fail(f + ".tension_max", app::number(t.tension_max()), "must be >= tension_min = " + app::number(t.tension_min()));
    tendon.offset = t.offset();
    tendon.angle = t.angle_deg() * std::numbers::pi / 180.0;
    tendon.d = Eigen::Vector3d(0.0, t.offset() * std::cos(tendon.angle), t.offset() * std::sin(tendon.angle));
    tendon.tension_min = t.tension_min();
    tendon.tension_max = t.tension_max();
    d.tendons.push_back(tendon);
  }

  // the tension range inside the model's domain (rod/strain_domain.hpp: the static arc at the worst corner)
  if (const auto v = check_tension_range(d.sections, d.tendons)) check.fail(v->field, v->value, v->why);

  if (c.has_gravity()) d.gravity = check.vector("gravity", c.gravity());
  if (c.has_water()) {
    const auto& w = c.water();
    check.non_negative("water.density", w.density());
    check.non_negative("water.drag_tangential", w.drag_tangential());
    check.non_negative("water.drag_normal", w.drag_normal());
    check.non_negative("water.added_mass_normal", w.added_mass_normal());
    d.water = {w.density(), w.drag_tangential(), w.drag_normal(), w.added_mass_normal()};
  }
  Eigen::Vector3d base_p = Eigen::Vector3d::Zero();
  if (c.has_base_position()) base_p = check.vector("base_position", c.base_position());
  Eigen::Quaterniond base_q = Eigen::Quaterniond::Identity();
  if (c.has_base_orientation()) {
    const auto& o = c.base_orientation();
    base_q = Eigen::Quaterniond(o.w(), o.x(), o.y(), o.z());
    const double n = base_q.norm();
    if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-3)
      check.fail("base_orientation", "(" + app::number(o.w()) + ", " + app::number(o.x()) + ", " + app::number(o.y()) + ", " + app::number(o.z()) + ")",
                 "must be a unit quaternion (norm " + app::number(n) + ")");
    base_q.normalize();
  }
  d.base.setIdentity();
  d.base.topLeftCorner<3, 3>() = base_q.toRotationMatrix();
  d.base.topRightCorner<3, 1>() = base_p;
  if (c.has_tip_force()) d.tip_force = check.vector("tip_force", c.tip_force());
  if (c.has_tip_moment()) d.tip_moment = check.vector("tip_moment", c.tip_moment());
  d.quadrature_points = c.has_quadrature_points() ? static_cast<int>(c.quadrature_points()) : 3;
  if (d.quadrature_points < 1 || d.quadrature_points > 64)
    check.fail("quadrature_points", std::to_string(c.quadrature_points()), "must be in [1, 64]");
  d.tendon_model = c.tendon_model() == config::LINEARIZED ? TendonModel::linearized : TendonModel::exact;
  return std::make_shared<const RodModel>(std::move(d));
}

std::shared_ptr<const RodModel> parse_model(const std::string& text, const std::string& source) {
  config::RodModel c;
  google::protobuf::TextFormat::Parser parser;
  Collector errors;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, &c))
    throw ConfigError(source + ": parse error: " + (errors.first.empty() ? "malformed text format" : errors.first));
  return build_model(c, source);
}

std::shared_ptr<const RodModel> load_model(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the model file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_model(text.str(), path);
}

}  // namespace softloop::rod
