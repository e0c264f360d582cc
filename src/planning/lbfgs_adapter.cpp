#include "planning/lbfgs_adapter.h"

#include <lbfgs.h>

#include <algorithm>
#include <new>
#include <tuple>

namespace vigo {

namespace {

struct Callbacks {
  const LbfgsCost* cost{nullptr};
  const LbfgsStop* stop{nullptr};
  int iterations{0};
  bool stopped{false};
};

lbfgsfloatval_t evaluateCallback(void* instance, const lbfgsfloatval_t* x, lbfgsfloatval_t* g,
                                 const int /*n*/, const lbfgsfloatval_t /*step*/) {
  return (*static_cast<Callbacks*>(instance)->cost)(x, g);
}

int progressCallback(void* instance, const lbfgsfloatval_t*, const lbfgsfloatval_t*,
                     const lbfgsfloatval_t, const lbfgsfloatval_t, const lbfgsfloatval_t,
                     const lbfgsfloatval_t, int, int k, int) {
  auto* c = static_cast<Callbacks*>(instance);
  c->iterations = k;
  c->stopped = *c->stop && (*c->stop)(k);
  return c->stopped ? 1 : 0;
}

}  // namespace

bool LbfgsResult::canceled() const { return status == LBFGSERR_CANCELED; }

bool LbfgsResult::usable() const {
  return status >= 0 || status == LBFGSERR_ROUNDING_ERROR || status == LBFGSERR_MINIMUMSTEP ||
         status == LBFGSERR_MAXIMUMSTEP || status == LBFGSERR_MAXIMUMLINESEARCH ||
         status == LBFGSERR_MAXIMUMITERATION || status == LBFGSERR_WIDTHTOOSMALL ||
         status == LBFGSERR_INCREASEGRADIENT;
}

LbfgsResult minimizeLbfgs(std::vector<double>* x, const LbfgsCost& cost, const LbfgsParams& params,
                          const LbfgsStop& stop) {
  const int n = static_cast<int>(x->size());
  LbfgsResult r;
  if (n <= 0) {  // as liblbfgs answers it, without asking it for an empty vector
    r.status = LBFGSERR_INVALID_N;
    return r;
  }
  lbfgsfloatval_t* v = lbfgs_malloc(n);
  if (v == nullptr) throw std::bad_alloc();
  std::copy(x->begin(), x->end(), v);
  lbfgs_parameter_t param;
  lbfgs_parameter_init(&param);
  std::tie(param.m, param.epsilon, param.past, param.delta, param.max_iterations,
           param.max_linesearch) =
      std::tie(params.memory, params.epsilon, params.past, params.delta, params.max_iterations,
               params.max_linesearch);
  Callbacks callbacks{&cost, &stop, 0, false};
  lbfgsfloatval_t fx = 0.0;
  r.status = lbfgs(n, v, &fx, evaluateCallback, progressCallback, &callbacks, &param);
  r.iterations = callbacks.iterations;
  r.stopped = callbacks.stopped;
  r.cost = fx;
  std::copy(v, v + n, x->begin());
  lbfgs_free(v);
  return r;
}

}  // namespace vigo
