#include "tentacles/step_result.hpp"

namespace tentacles {

std::string_view to_string(StepStatus status) {
  switch (status) {
    case StepStatus::chosen:
      return "chosen";
    case StepStatus::all_eliminated:
      return "all_eliminated";
    case StepStatus::all_passed_over:
      return "all_passed_over";
  }
  return "unknown";
}

}  // namespace tentacles
