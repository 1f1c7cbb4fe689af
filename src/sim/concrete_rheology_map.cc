#include "sim/concrete_rheology_map.h"

#include "io/csv_row.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

namespace sfrscc::sim {

namespace {

std::string text(double x) {
  std::ostringstream o;
  o << std::setprecision(4) << x;
  return o.str();
}

}  // namespace

ConcreteRheologyMap parse_concrete_rheology_map(const std::string& csv, const std::string& origin) {
  auto fail = [&](int line, const std::string& what) {
    throw std::invalid_argument(origin + ":" + std::to_string(line) + ": " + what);
  };
  static const char* const kColumns[] = {"bond_s_N",        "c_s_N_s_per_m",     "c_n_N_s_per_m",     "bridge_yield_stress_Pa",
                                         "cohesive_shear_cap", "yield_stress_Pa", "yield_stress_se_Pa", "pressure_slope",
                                         "plastic_viscosity_Pa_s", "plastic_viscosity_se_Pa_s"};
  ConcreteRheologyMap m;
  std::map<std::string, size_t> col;
  std::istringstream in(csv);
  std::string line;
  int number = 0;
  bool first_row = true;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> cells = io::csv_cells(line);
    if (col.empty()) {
      for (size_t i = 0; i < cells.size(); ++i) col[cells[i]] = i;
      for (const char* c : kColumns)
        if (!col.count(c)) fail(number, std::string("the header has no column '") + c + "'");
      continue;
    }
    if (cells.size() != col.size()) fail(number, std::to_string(cells.size()) + " cells, the header has " + std::to_string(col.size()));
    auto value = [&](const char* name) {
      const std::string& s = cells[col.at(name)];
      size_t used = 0;
      double v = 0;
      try {
        v = std::stod(s, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != s.size() || !std::isfinite(v)) fail(number, std::string(name) + " = '" + s + "' is not a number");
      return v;
    };
    ConcreteRheologyRow r;
    r.bridge_yield_stress_Pa = value("bridge_yield_stress_Pa");
    r.c_n_N_s_per_m = value("c_n_N_s_per_m");
    r.yield_stress_Pa = value("yield_stress_Pa");
    r.yield_stress_se_Pa = value("yield_stress_se_Pa");
    r.pressure_slope = value("pressure_slope");
    r.plastic_viscosity_Pa_s = value("plastic_viscosity_Pa_s");
    r.plastic_viscosity_se_Pa_s = value("plastic_viscosity_se_Pa_s");
    const double c_s = value("c_s_N_s_per_m"), bond = value("bond_s_N");
    const bool cap = value("cohesive_shear_cap") != 0.0;
    if (first_row) {
      m.c_s_N_s_per_m = c_s, m.bond_s_N = bond, m.cohesive_shear_cap = cap;
      first_row = false;
    } else if (c_s != m.c_s_N_s_per_m || bond != m.bond_s_N || cap != m.cohesive_shear_cap) {
      fail(number, "c_s_N_s_per_m, bond_s_N and cohesive_shear_cap must be the same in every row");
    }
    if (!(r.bridge_yield_stress_Pa > 0 && r.c_n_N_s_per_m > 0) || c_s < 0 || bond < 0)
      fail(number, "bridge_yield_stress_Pa and c_n_N_s_per_m must be > 0, c_s_N_s_per_m and bond_s_N >= 0");
    m.rows.push_back(r);
  }
  if (m.rows.size() < 3) fail(number, "the table needs at least three rows, has " + std::to_string(m.rows.size()));
  // The planes c(B, C_n) and mu_p(B, C_n) by least squares over the rows. The
  // parameters are scaled by their largest value so that the normal equations stay conditioned.
  double sb = 0, sc = 0;
  for (const auto& r : m.rows) sb = std::max(sb, r.bridge_yield_stress_Pa), sc = std::max(sc, r.c_n_N_s_per_m);
  Eigen::MatrixXd A(m.rows.size(), 3);
  Eigen::VectorXd yc(m.rows.size()), ym(m.rows.size());
  for (size_t i = 0; i < m.rows.size(); ++i) {
    A(i, 0) = 1, A(i, 1) = m.rows[i].bridge_yield_stress_Pa / sb, A(i, 2) = m.rows[i].c_n_N_s_per_m / sc;
    yc(i) = m.rows[i].yield_stress_Pa, ym(i) = m.rows[i].plastic_viscosity_Pa_s;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < 3) fail(number, "the rows' (bridge_yield_stress_Pa, c_n_N_s_per_m) lie on a line: no plane to fit");
  const Eigen::Vector3d a = qr.solve(yc), b = qr.solve(ym);
  m.a0 = a(0), m.a1 = a(1) / sb, m.a2 = a(2) / sc;
  m.b0 = b(0), m.b1 = b(1) / sb, m.b2 = b(2) / sc;
  const auto [cmin, cmax] = std::minmax_element(m.rows.begin(), m.rows.end(), [](const auto& x, const auto& y) {
    return x.yield_stress_Pa < y.yield_stress_Pa;
  });
  const auto [mmin, mmax] = std::minmax_element(m.rows.begin(), m.rows.end(), [](const auto& x, const auto& y) {
    return x.plastic_viscosity_Pa_s < y.plastic_viscosity_Pa_s;
  });
  m.yield_stress_min_Pa = cmin->yield_stress_Pa, m.yield_stress_max_Pa = cmax->yield_stress_Pa;
  m.plastic_viscosity_min_Pa_s = mmin->plastic_viscosity_Pa_s, m.plastic_viscosity_max_Pa_s = mmax->plastic_viscosity_Pa_s;
  double bmin = sb, cmin_s = sc;
  for (const auto& r : m.rows) {
    bmin = std::min(bmin, r.bridge_yield_stress_Pa), cmin_s = std::min(cmin_s, r.c_n_N_s_per_m);
    m.yield_stress_error_Pa += r.yield_stress_se_Pa / double(m.rows.size());
    m.plastic_viscosity_error_Pa_s += r.plastic_viscosity_se_Pa_s / double(m.rows.size());
  }
  m.bridge_min_Pa = bmin, m.bridge_max_Pa = sb, m.c_n_min_N_s_per_m = cmin_s, m.c_n_max_N_s_per_m = sc;
  m.yield_stress_effect_Pa = std::max(std::abs(m.a1) * (sb - bmin), std::abs(m.a2) * (sc - cmin_s));
  m.plastic_viscosity_effect_Pa_s = std::max(std::abs(m.b1) * (sb - bmin), std::abs(m.b2) * (sc - cmin_s));
  return m;
}

ConcreteRheologyMap::Parameters ConcreteRheologyMap::invert(double tau0, double mu_p) const {
  if (!resolved())
    throw std::invalid_argument(
        "contact.concrete_yield_stress_Pa = " + text(tau0) + " Pa: the calibration table (src/sim/concrete_rheology_map.csv) " +
        "does not resolve the readback's dependence on its controls (yield stress: effect " + text(yield_stress_effect_Pa) +
        " Pa against errors of " + text(yield_stress_error_Pa) + " Pa; plastic viscosity: " + text(plastic_viscosity_effect_Pa_s) +
        " against " + text(plastic_viscosity_error_Pa_s) + " Pa s; needed " + text(kResolution) +
        " x): no map; give the raw contact laws (docs/rheology.md)");
  const std::string range_tau = "[" + text(yield_stress_min_Pa) + ", " + text(yield_stress_max_Pa) + "] Pa";
  const std::string range_mu = "[" + text(plastic_viscosity_min_Pa_s) + ", " + text(plastic_viscosity_max_Pa_s) + "] Pa s";
  if (!(tau0 >= yield_stress_min_Pa && tau0 <= yield_stress_max_Pa))
    throw std::invalid_argument("contact.concrete_yield_stress_Pa = " + text(tau0) +
                                " Pa: outside the calibration table's range " + range_tau + " (docs/rheology.md)");
  if (!(mu_p >= plastic_viscosity_min_Pa_s && mu_p <= plastic_viscosity_max_Pa_s))
    throw std::invalid_argument("contact.concrete_plastic_viscosity_Pa_s = " + text(mu_p) +
                                " Pa s: outside the calibration table's range " + range_mu + " (docs/rheology.md)");
  // [a1 a2; b1 b2] (B, C_n) = (tau0 - a0, mu_p - b0).
  const double det = a1 * b2 - a2 * b1;
  Parameters p;
  p.bridge_yield_stress_Pa = ((tau0 - a0) * b2 - a2 * (mu_p - b0)) / det;
  p.c_n_N_s_per_m = (a1 * (mu_p - b0) - b1 * (tau0 - a0)) / det;
  // The plane is measured over the rows' controls only: a pair that needs either control outside
  // them is refused, not clamped to the edge nor extrapolated.
  if (!(p.bridge_yield_stress_Pa >= bridge_min_Pa && p.bridge_yield_stress_Pa <= bridge_max_Pa &&
        p.c_n_N_s_per_m >= c_n_min_N_s_per_m && p.c_n_N_s_per_m <= c_n_max_N_s_per_m))
    throw std::invalid_argument("contact.concrete_yield_stress_Pa = " + text(tau0) + " Pa with contact.concrete_plastic_viscosity_Pa_s = " +
                                text(mu_p) + " Pa s: the map needs bridge_yield_stress_Pa = " + text(p.bridge_yield_stress_Pa) +
                                " Pa, c_n_N_s_per_m = " + text(p.c_n_N_s_per_m) + " N s/m; the table's rows cover [" +
                                text(bridge_min_Pa) + ", " + text(bridge_max_Pa) + "] Pa and [" + text(c_n_min_N_s_per_m) +
                                ", " + text(c_n_max_N_s_per_m) + "] N s/m (docs/rheology.md)");
  return p;
}

const ConcreteRheologyMap& concrete_rheology_map() {
  static const ConcreteRheologyMap m = parse_concrete_rheology_map(concrete_rheology_map_csv(), "src/sim/concrete_rheology_map.csv");
  return m;
}

void apply_concrete_rheology(const ConcreteRheologyMap& map, double tau0, double mu_p, core::SfrsccContactParams& p) {
  const ConcreteRheologyMap::Parameters q = map.invert(tau0, mu_p);
  p.ball_ball.bridge_yield_stress_Pa = q.bridge_yield_stress_Pa;
  p.ball_ball.kelvin.c_n_N_s_per_m = q.c_n_N_s_per_m;
  p.cohesive_shear_cap = map.cohesive_shear_cap;
  for (core::BinghamHookeParams* t : {&p.tangential_ball_ball, &p.tangential_ball_wall}) {
    t->bond_s_N = map.bond_s_N;
    t->c_s_N_s_per_m = map.c_s_N_s_per_m;
  }
}

}  // namespace sfrscc::sim
