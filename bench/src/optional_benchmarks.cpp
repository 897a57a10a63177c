#include "optional_benchmarks.hpp"

#ifdef CCM_BENCH_HAVE_VALIDATORS
#include "validator_benchmarks.hpp"
#endif
#ifdef CCM_BENCH_HAVE_RENDERERS
#include "renderer_benchmarks.hpp"
#endif

namespace ccm::bench {

void register_optional_benchmarks() {
#ifdef CCM_BENCH_HAVE_VALIDATORS
  register_validator_benchmarks();
#endif
#ifdef CCM_BENCH_HAVE_RENDERERS
  register_renderer_benchmarks();
#endif
}

}  // namespace ccm::bench
