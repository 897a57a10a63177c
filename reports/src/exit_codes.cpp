#include <ccm/core/errors.hpp>
#include <ccm/reports/exit_codes.hpp>
#include <ccm/reports/interrupt.hpp>
#include <ccm/reports/report_json.hpp>
#include <ccm/reports/scenario.hpp>

namespace ccm::reports {

int exit_code_for(const std::exception& error) {
  if (const auto* interrupted = dynamic_cast<const Interrupted*>(&error))
    return kExitInterrupted + interrupted->signal;
  // Most specific first: ScenarioError and ReportError are InputErrors too.
  if (dynamic_cast<const ScenarioError*>(&error)) return kExitBadScenario;
  if (dynamic_cast<const ReportError*>(&error)) return kExitBadReport;
  if (dynamic_cast<const UsageError*>(&error)) return kExitUsage;
  if (dynamic_cast<const InputError*>(&error)) return kExitBadInput;
  return kExitInternal;
}

}  // namespace ccm::reports
