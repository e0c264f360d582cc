// The one way the planners call liblbfgs: a cost-and-gradient function, the solver settings
// and the initial point in, the last accepted iterate and the solver's status out.
#pragma once

#include <functional>
#include <vector>

namespace vigo {

// The settings the planners choose; everything else (the More-Thuente line search, ftol
// 1e-4, gtol 0.9, xtol 1e-16, ...) as lbfgs_parameter_init sets it. The defaults here are
// liblbfgs's own.
struct LbfgsParams {
  int memory{6};         // m: corrections kept
  double epsilon{1e-5};  // stop when |g| < epsilon max(1, |x|)
  int past{0};           // > 0: stop when the cost improved less than delta over `past` steps
  double delta{1e-5};
  int max_iterations{0};  // 0: until convergence or an error
  int max_linesearch{40};
};

struct LbfgsResult {
  int status{0};        // liblbfgs's return code
  int iterations{0};    // the iteration of the last progress report (0: none)
  double cost{0.0};     // at the final point
  bool stopped{false};  // the stop function ended the solve (status is then 1, as liblbfgs
                        // passes the progress callback's answer through)
  // liblbfgs's own LBFGSERR_CANCELED.
  bool canceled() const;
  // The final point is still the best one found (converged, stopped, a limit reached, or a
  // failed line search that liblbfgs reverted); otherwise a usage error. LBFGSERR_CANCELED
  // is not counted here (callers decide themselves).
  bool usable() const;
};

// The cost at x, its gradient written to g (both as long as the variable vector).
using LbfgsCost = std::function<double(const double* x, double* g)>;
// Called after each iteration with its number: true ends the solve there.
using LbfgsStop = std::function<bool(int iteration)>;

// Minimises the cost from *x; *x is then the last accepted iterate, whatever the status.
// Throws std::bad_alloc when liblbfgs cannot allocate its variable vector.
LbfgsResult minimizeLbfgs(std::vector<double>* x, const LbfgsCost& cost, const LbfgsParams& params,
                          const LbfgsStop& stop = {});

}  // namespace vigo
