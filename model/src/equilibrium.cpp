#include "amcd/model/equilibrium.hpp"

#include <cmath>
#include <sstream>

#include "amcd/model/bearings.hpp"
#include "quad_precision.hpp"

namespace amcd {

double equilibrium_residual(const PlantParameters& plant, const ControllerParameters& controller,
                            double set_point, double gap) {
  // Twelve segments at one gap, each with the PD law's position term (eq. 42 via bearings.hpp).
  const double command = controller.axial_position_gain * (set_point - gap);
  return 12.0 * axial_segment_force(plant.bearing, gap, command) - plant.rim.weight();
}

EquilibriumSolution solve_equilibrium_gap(const PlantParameters& plant,
                                          const ControllerParameters& controller,
                                          double set_point, int max_iterations) {
  // The listing declares X, X30, Y.. and FCNY DOUBLE PRECISION; compiled with
  // gfortran -fdefault-real-8 (the golden outputs) those are promoted to 16-byte reals
  // while the REAL parameters are 8-byte. Quad arithmetic here reproduces the golden
  // X30 to the last bit; the result is returned rounded plus its low part.
  using Quad = detail::Quad;  // binary128; see quad_precision.hpp
  const BearingParameters& b = plant.bearing;
  const double twelve_k1 = 12.0 * b.axial_force_constant;  // 12.*K1, both REAL: 8-byte product
  const double weight = plant.rim.weight();
  // Eq. 42 written out here rather than through axial_segment_force<T>: the listing forms the
  // 8-byte product 12.*K1 first and the rest in 16-byte reals, an order the template (K1 times
  // the quad bracket) cannot reproduce bit for bit.
  auto f = [&](Quad z) {
    const Quad command = controller.axial_position_gain * (set_point - z);
    const Quad upper = (b.bias_current + command) / (b.nominal_gap - z);
    const Quad lower = (b.bias_current - command) / (b.nominal_gap + z);
    return twelve_k1 * (upper * upper - lower * lower) - weight;
  };
  auto finite = [](Quad v) { return std::isfinite(static_cast<double>(v)); };
  Quad x_prev = 0.010 / 12.0;  // X30P, ft
  Quad y_prev = f(x_prev);     // Y0P
  Quad x = 0.020 / 12.0;       // X30
  Quad y = f(x);               // Y0
  const Quad tolerance = 1.0e-10;  // lb, the listing's test ABS(Y).GT.1.E-10
  for (int iteration = 1; iteration <= max_iterations; ++iteration) {
    const Quad denominator = y - y_prev;
    if (!(denominator != 0) || !finite(denominator)) break;
    const Quad x_next = (x_prev * y - x * y_prev) / denominator;
    const Quad y_next = f(x_next);
    x_prev = x;
    y_prev = y;
    x = x_next;
    y = y_next;
    if (!finite(x) || !finite(y)) break;
    if ((y < 0 ? -y : y) <= tolerance) {
      const double gap = static_cast<double>(x);
      if (std::abs(gap) >= plant.bearing.nominal_gap) break;  // a root beyond the pole faces
      return {gap, static_cast<double>(x - gap), static_cast<double>(y), iteration};
    }
  }
  std::ostringstream msg;
  msg << "the secant solve for the equilibrium axial gap (listing FCNY, set point "
      << set_point * kInchesPerFoot << " in) did not converge in " << max_iterations
      << " iterations to |FCNY| <= 1e-10 lb inside the nominal gap +-"
      << plant.bearing.nominal_gap * kInchesPerFoot
      << " in; the gains, bias current or weight leave no levitated equilibrium";
  throw EquilibriumError(msg.str());
}

const char* integrator_name(Integrator integrator) {
  return integrator == Integrator::kRungeKutta4 ? "rk4" : "ab2";
}

}  // namespace amcd
