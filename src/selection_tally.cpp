#include "tentacles/selection_tally.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "tentacles/error.hpp"

namespace tentacles {

std::string_view to_string(SelectionStage stage) {
  switch (stage) {
    case SelectionStage::prerequisite:
      return "prerequisite";
    case SelectionStage::look_ahead:
      return "look_ahead";
  }
  return "unknown";
}

void validate(const EliminationReason& reason, std::string_view field) {
  const bool well_formed =
      !reason.name.empty() &&
      reason.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos;
  if (!well_formed)
    throw InvalidArgument(fmt::format(
        "{}.name = \"{}\": must be lower-case letters, digits and '_', at least one", field, reason.name));
  if (reason.phrase.empty())
    throw InvalidArgument(
        fmt::format("{}.phrase = \"\": must not be empty (reason \"{}\")", field, reason.name));
}

int SelectionTally::count(std::string_view name) const {
  for (const ReasonCount& r : reasons)
    if (r.reason.name == name) return r.count;
  return 0;
}

int SelectionTally::eliminated(SelectionStage stage) const {
  int total = 0;
  for (const ReasonCount& r : reasons)
    if (r.stage == stage) total += r.count;
  return total;
}

void SelectionTally::add(std::string_view name) {
  for (ReasonCount& r : reasons)
    if (r.reason.name == name) {
      ++r.count;
      return;
    }
  throw std::logic_error(
      fmt::format("SelectionTally: no reason \"{}\": a prerequisite gave a reason it does not "
                  "declare",
                  name));
}

std::string SelectionTally::describe(SelectionStage stage) const {
  std::string text;
  for (const ReasonCount& r : reasons) {
    if (r.stage != stage) continue;
    if (!text.empty()) text += ", ";
    text += fmt::format("{} {}", r.count, r.reason.phrase);
  }
  return text;
}

std::string SelectionTally::blocked_message(std::optional<int> step) const {
  const std::string at = step ? fmt::format(" at step {}", *step) : std::string();
  if (feasible == 0)
    return fmt::format("every one of the {} tentacles is blocked{} ({}): stopping", candidates, at,
                       describe());
  // Every feasible one was passed over: in the words of its one reason when there is one.
  std::string passed_over;
  int reasons_given = 0;
  for (const ReasonCount& r : reasons)
    if (r.stage == SelectionStage::look_ahead && r.count > 0) {
      ++reasons_given;
      passed_over = r.reason.phrase;
    }
  if (reasons_given != 1) passed_over = "are passed over (" + describe(SelectionStage::look_ahead) + ")";
  return fmt::format("all {} feasible tentacles{} {}, the other {} are blocked ({}): stopping", feasible, at,
                     passed_over, candidates - feasible, describe());
}

}  // namespace tentacles
